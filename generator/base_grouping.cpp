#include "base_grouping.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <sstream>
#include <tuple>

#include "algorithms.hpp"
#include "derive.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

/// The regressor's program and the base parameters the QR finds on it, with the named
/// parameters at the model file's values.
struct Sampled {
  Program Y;
  BaseParameters base;
};

Sampled sampled_base(const Chain& chain) {
  Policy policy = Policy::cse_trig();
  Derivation d(chain, policy);
  Sampled out{policy.program(regressor(d)), {}};
  const int n = d.n();
  SymbolValues values;
  for (std::size_t i = 0; i < chain.in.params.size(); ++i)
    values[chain.in.params[i]] = chain.in.param_values[i];
  const auto sampled = [&](const double* q, const double* qd, const double* qdd, double* Y) {
    for (int i = 0; i < n; ++i) {
      values[chain.in.q[i]] = q[i];
      values[chain.in.qd[i]] = qd[i];
      values[chain.in.qdd[i]] = qdd[i];
    }
    const std::vector<double> y = evaluate(out.Y, values);
    std::copy(y.begin(), y.end(), Y);
  };
  out.base = find_base_parameters(sampled, n);
  return out;
}

std::string printed(const ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

/// An exact rational as its decimal form when it has one (0.4318, as a model file writes
/// it), otherwise as p/q; a floating-point number to 6 significant digits.
std::string number_text(const GiNaC::numeric& x) {
  if (!x.is_rational()) return fmt::format("{:.6g}", x.to_double());
  GiNaC::numeric rest = x.denom();
  int twos = 0, fives = 0;
  for (; GiNaC::irem(rest, 2).is_zero(); ++twos) rest = rest / 2;
  for (; GiNaC::irem(rest, 5).is_zero(); ++fives) rest = rest / 5;
  if (!rest.is_equal(1)) return printed(x);
  const int k = std::max(twos, fives);
  std::string digits = printed(GiNaC::abs(x.numer()) * GiNaC::numeric(10).power(k) / x.denom());
  if (static_cast<int>(digits.size()) <= k) digits.insert(0, k + 1 - digits.size(), '0');
  if (k > 0) digits.insert(digits.size() - k, ".");
  return (x.is_negative() ? "-" : "") + digits;
}

bool negative(const ex& t) {
  if (GiNaC::is_a<GiNaC::numeric>(t)) return GiNaC::ex_to<GiNaC::numeric>(t).is_negative();
  if (GiNaC::is_a<GiNaC::mul>(t))
    for (std::size_t i = 0; i < t.nops(); ++i)
      if (GiNaC::is_a<GiNaC::numeric>(t.op(i)) && negative(t.op(i))) return true;
  return false;
}

/// Coefficients as text: products with spaces ("2 l1 l2"), powers with ^, sums in
/// parentheses where they are factors.
class Writer {
 public:
  explicit Writer(std::map<ex, std::string, GiNaC::ex_is_less> names) : names_(std::move(names)) {}

  // How tightly a text binds: 0 a sum or a negated term, 1 a product, 2 an atom.
  struct Text {
    std::string text;
    int binding;
  };

  Text write(const ex& e) const {
    if (GiNaC::is_a<GiNaC::numeric>(e)) {
      const std::string s = number_text(GiNaC::ex_to<GiNaC::numeric>(e));
      return {s, s[0] == '-' ? 0 : s.find('/') != std::string::npos ? 1 : 2};
    }
    if (GiNaC::is_a<GiNaC::symbol>(e)) {
      const auto found = names_.find(e);
      return {found != names_.end() ? found->second : printed(e), 2};
    }
    if (e.is_equal(GiNaC::Pi)) return {"pi", 2};
    // Operands sorted by their text: GiNaC's order changes from run to run (printer.hpp).
    if (GiNaC::is_a<GiNaC::add>(e)) {
      std::vector<std::tuple<bool, bool, std::string>> terms;  // (number, negative, magnitude)
      for (std::size_t i = 0; i < e.nops(); ++i) {
        const bool minus = negative(e.op(i));
        terms.emplace_back(GiNaC::is_a<GiNaC::numeric>(e.op(i)), minus,
                           write(minus ? -e.op(i) : e.op(i)).text);
      }
      std::sort(terms.begin(), terms.end());
      std::string s;
      for (const auto& [number, minus, term] : terms)
        s += s.empty() ? (minus ? "-" : "") + term : (minus ? " - " : " + ") + term;
      return {s, 0};
    }
    if (GiNaC::is_a<GiNaC::mul>(e)) {
      if (negative(e)) return {"-" + factor(-e), 0};
      std::string number;  // first: "2 l^2"
      std::vector<std::string> factors;
      for (std::size_t i = 0; i < e.nops(); ++i)
        (GiNaC::is_a<GiNaC::numeric>(e.op(i)) ? number : factors.emplace_back()) = factor(e.op(i));
      std::sort(factors.begin(), factors.end());
      for (const std::string& f : factors) number += (number.empty() ? "" : " ") + f;
      return {number, 1};
    }
    if (GiNaC::is_a<GiNaC::power>(e)) {
      const ex exponent = e.op(1);
      if (exponent.is_equal(GiNaC::numeric(1, 2))) return {"sqrt(" + write(e.op(0)).text + ")", 2};
      const Text power = write(exponent);
      const bool plain = GiNaC::is_a<GiNaC::numeric>(exponent) && power.binding == 2;
      return {atom(e.op(0)) + "^" + (plain ? power.text : "(" + power.text + ")"), 2};
    }
    if (GiNaC::is_a<GiNaC::function>(e)) {
      std::string s = GiNaC::ex_to<GiNaC::function>(e).get_name() + "(";
      for (std::size_t i = 0; i < e.nops(); ++i) s += (i ? ", " : "") + write(e.op(i)).text;
      return {s + ")", 2};
    }
    return {printed(e), 0};
  }

  /// `e` as a factor of a product (a sum in parentheses).
  std::string factor(const ex& e) const {
    const Text t = write(e);
    return t.binding == 0 ? "(" + t.text + ")" : t.text;
  }
  std::string atom(const ex& e) const {
    const Text t = write(e);
    return t.binding < 2 ? "(" + t.text + ")" : t.text;
  }

 private:
  std::map<ex, std::string, GiNaC::ex_is_less> names_;
};

/// Every grouped parameter the rules leave is its own standard parameter plus standard
/// parameters the rules grouped away (at 0 in `grouped`): the form the QR's map has.
bool rules_form(const std::vector<ex>& grouped, const std::vector<GiNaC::symbol>& standard) {
  for (std::size_t j = 0; j < grouped.size(); ++j) {
    if (grouped[j].is_zero()) continue;
    ex rest = grouped[j];
    for (std::size_t i = 0; i < standard.size(); ++i) {
      const ex c = grouped[j].coeff(standard[i], 1).expand();
      rest = (rest - c * standard[i]).expand();
      if (i == j ? !c.is_equal(1) : !c.is_zero() && !grouped[i].is_zero()) return false;
    }
    if (!rest.is_zero()) return false;
  }
  return true;
}

}  // namespace

BaseParameters chain_base_parameters(const Chain& chain) { return sampled_base(chain).base; }

std::vector<std::string> removed_names(const BaseGrouping& g, Removal why) {
  const std::vector<std::string> names =
      standard_parameter_names(static_cast<int>(g.removal.size()) / parameters_per_body);
  std::vector<std::string> out;
  for (std::size_t j = 0; j < g.removal.size(); ++j)
    if (g.removal[j] == why) out.push_back(names[j]);
  return out;
}

std::vector<ex> grouped_parameters(const Chain& chain, const std::vector<GiNaC::symbol>& standard) {
  Chain symbolic = chain;
  for (std::size_t k = 0; k < symbolic.bodies.size(); ++k) {
    const auto pi = [&](int p) -> ex { return standard.at(parameters_per_body * k + p); };
    BodyInertia& b = symbolic.bodies[k].inertia;
    b.mass = pi(0);
    b.h = {pi(1), pi(2), pi(3)};
    b.I = {Vec3{pi(4), pi(5), pi(6)}, Vec3{pi(5), pi(7), pi(8)}, Vec3{pi(6), pi(8), pi(9)}};
    symbolic.bodies[k].rotor = 0;  // the motors are not among the standard parameters
  }
  std::vector<ex> out;
  for (const Body& body : grouped_chain(symbolic).bodies) {
    const BodyInertia& b = body.inertia;
    for (const ex& e : {b.mass, b.h[0], b.h[1], b.h[2], b.I[0][0], b.I[0][1], b.I[0][2], b.I[1][1],
                        b.I[1][2], b.I[2][2]})
      out.push_back(e.expand());
  }
  return out;
}

std::string written_sum(const ex& sum, const std::vector<GiNaC::symbol>& standard,
                        const std::vector<GiNaC::symbol>& params) {
  std::map<ex, std::string, GiNaC::ex_is_less> names;
  for (const GiNaC::symbol& s : standard) names[s] = s.get_name();
  for (const GiNaC::symbol& p : params) {
    const bool taken = std::any_of(standard.begin(), standard.end(), [&](const GiNaC::symbol& s) {
      return s.get_name() == p.get_name();
    });
    names[p] = (taken ? "params." : "") + p.get_name();
  }
  const Writer writer(names);
  const ex expanded = sum.expand();
  std::vector<ex> c;
  for (const GiNaC::symbol& s : standard) c.push_back(expanded.coeff(s, 1).expand());
  std::vector<bool> written(standard.size(), false);
  std::string out;
  for (std::size_t j = 0; j < standard.size(); ++j) {
    if (c[j].is_zero() || written[j]) continue;
    const bool minus = negative(c[j]);
    const ex size = minus ? -c[j] : c[j];
    std::string members = standard[j].get_name();
    if (!size.is_equal(1)) {
      int count = 1;
      for (std::size_t i = j + 1; i < standard.size(); ++i)
        if (!written[i] && c[i].is_equal(c[j])) {
          members += " + " + standard[i].get_name();
          written[i] = true;
          ++count;
        }
      members = writer.factor(size) + " " + (count > 1 ? "(" + members + ")" : members);
    }
    out += out.empty() ? (minus ? "-" : "") : (minus ? " - " : " + ");
    out += members;
  }
  return out.empty() ? "0" : out;
}

BaseGrouping base_grouping(const Chain& chain) {
  const Sampled sampled = sampled_base(chain);
  const int n = static_cast<int>(chain.bodies.size()), p = parameters_per_body * n;
  BaseGrouping out;
  out.base = sampled.base;
  const std::vector<std::string> names = standard_parameter_names(n);
  for (const std::string& name : names) out.standard.emplace_back(name);
  const std::vector<ex> grouped = grouped_parameters(chain, out.standard);
  const int b = out.base.count();

  out.removal.assign(p, Removal::numeric);
  for (int j = 0; j < p; ++j)
    if (grouped[j].is_zero()) out.removal[j] = Removal::rules;
  out.rules_count =
      static_cast<int>(std::count(out.removal.begin(), out.removal.end(), Removal::numeric));
  for (int c : out.base.columns) {
    if (out.removal[c] == Removal::rules) out.rules_apply = false;
    out.removal[c] = Removal::none;
  }
  out.rules_apply = out.rules_apply && rules_form(grouped, out.standard);
  if (!out.rules_apply) {
    for (Removal& r : out.removal)
      if (r == Removal::rules) r = Removal::numeric;
    out.numeric = out.base.map;
    out.exact.assign(b, 0);
    for (int i = 0; i < b; ++i) out.sums.push_back("[QR: " + out.base.grouping(i, names) + "]");
    return out;
  }

  GiNaC::exmap at_values;
  for (std::size_t i = 0; i < chain.in.params.size(); ++i)
    at_values[chain.in.params[i]] = GiNaC::numeric(chain.in.param_values[i]);
  const auto values = [&](const ex& sum) {
    Eigen::RowVectorXd row(p);
    for (int j = 0; j < p; ++j) {
      const ex v = sum.coeff(out.standard[j], 1).subs(at_values).evalf();
      row[j] = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
    }
    return row;
  };
  // A grouped parameter the QR finds dependent on the base ones, pi_d = beta pi_b in its
  // effect on tau, adds beta times its grouping to theirs; none when its column of Y is
  // exactly zero.
  out.numeric = Eigen::MatrixXd::Zero(b, p);
  for (int j = 0; j < p; ++j) {
    if (out.removal[j] != Removal::numeric) continue;
    const auto first = sampled.Y.outputs.begin() + static_cast<std::ptrdiff_t>(j) * n;
    if (std::all_of(first, first + n, [](const ex& y) { return y.is_zero(); })) {
      out.removal[j] = Removal::no_effect;
      continue;
    }
    const Eigen::RowVectorXd row = values(grouped[j]);
    for (int i = 0; i < b; ++i)
      if (out.base.map(i, j) != 0) out.numeric.row(i) += out.base.map(i, j) * row;
  }
  for (int i = 0; i < b; ++i) {
    out.exact.push_back(grouped[out.base.columns[i]]);
    out.base.map.row(i) = values(out.exact[i]) + out.numeric.row(i);
    std::string sum = written_sum(out.exact[i], out.standard, chain.in.params);
    if (!out.numeric.row(i).isZero())
      sum += " + [QR: " + numeric_sum(out.numeric.row(i), names) + "]";
    out.sums.push_back(sum);
  }
  return out;
}

}  // namespace dhgen
