#include "base_grouping.hpp"

#include <algorithm>
#include <map>

#include "algorithms.hpp"
#include "derive.hpp"
#include "printer.hpp"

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
  NameMap names;
  for (const GiNaC::symbol& s : standard) names[s] = s.get_name();
  for (const GiNaC::symbol& p : params) {
    const bool taken = std::any_of(standard.begin(), standard.end(), [&](const GiNaC::symbol& s) {
      return s.get_name() == p.get_name();
    });
    names[p] = (taken ? "params." : "") + p.get_name();
  }
  Printer writer(names, Syntax::text);
  const ex expanded = sum.expand();
  std::vector<ex> c;
  for (const GiNaC::symbol& s : standard) c.push_back(expanded.coeff(s, 1).expand());
  std::vector<bool> written(standard.size(), false);
  std::string out;
  for (std::size_t j = 0; j < standard.size(); ++j) {
    if (c[j].is_zero() || written[j]) continue;
    const bool minus = is_negative(c[j]);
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
      members = writer.print_factor(size) + " " + (count > 1 ? "(" + members + ")" : members);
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
