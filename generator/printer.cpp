#include "printer.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "printer_detail.hpp"
#include "text.hpp"

namespace dhgen {

using GiNaC::ex;

OpCount& OpCount::operator+=(const OpCount& o) {
  mul += o.mul;
  add += o.add;
  calls += o.calls;
  return *this;
}

std::string double_literal(double value) {
  // Never an inf or nan token in C++: build_chain bounds the model's constants, so this is
  // an internal error.
  if (!std::isfinite(value))
    throw std::domain_error("a constant of the generated code is not finite");
  std::string text = round_trip(value);
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

namespace {

using printing::is_constant;
using printing::is_trig;
using printing::to_double;

/// The functions of the Coulomb friction term (docs/methods.md §4): sign, tanh, and |G| of a
/// named gear ratio.
bool is_friction_call(const ex& e) {
  return GiNaC::is_the_function<GiNaC::csgn_SERIAL>(e) ||
         GiNaC::is_the_function<GiNaC::tanh_SERIAL>(e) ||
         GiNaC::is_the_function<GiNaC::abs_SERIAL>(e);
}

bool is_negative_number(const ex& e) { return GiNaC::is_a<GiNaC::numeric>(e) && to_double(e) < 0; }

/// A product's constant coefficient (exact, and as the product of its factors' doubles) and
/// its other factors.
struct Product {
  ex exact = 1;
  double coeff = 1.0;
  std::vector<ex> factors;
};
Product split_product(const ex& e) {
  if (!GiNaC::is_a<GiNaC::mul>(e)) return {1, 1.0, {e}};
  Product out;
  for (std::size_t i = 0; i < e.nops(); ++i) {
    if (is_constant(e.op(i))) {
      out.exact *= e.op(i);
      out.coeff *= to_double(e.op(i));
    } else {
      out.factors.push_back(e.op(i));
    }
  }
  return out;
}

/// Whether the exact rational `r` has a finite decimal expansion (its denominator is 2^a 5^b).
bool is_decimal(const GiNaC::numeric& r) {
  GiNaC::numeric d = r.denom();
  for (const int p : {2, 5})
    while (GiNaC::irem(d, p).is_zero()) d = d / p;
  return d.is_equal(1);
}

}  // namespace

Printer::Text Printer::node(const ex& e) {
  if (syntax_ == Syntax::text) return text_node(e);
  if (is_pivot_inverse(e)) return print_pivot_inverse(e);
  if (is_constant(e)) {
    const std::string text = number(e);
    return {text, text[0] == '-' ? sum : atom};
  }
  if (auto it = names_.find(e); it != names_.end()) {
    reads_.insert(e);
    return {it->second, atom};
  }
  if (GiNaC::is_a<GiNaC::add>(e)) return print_add(e);
  if (GiNaC::is_a<GiNaC::mul>(e)) return print_mul(e);
  if (GiNaC::is_a<GiNaC::power>(e)) return print_power(e);
  // In C++, sin/cos of an angle are named (print_kernel); a call left is inside an angle, as
  // in cos(sin(l1)) of `alpha: sin(l1)`, and is computed where the angle's sine is.
  if (is_trig(e) || is_friction_call(e)) return print_call(e);
  throw std::logic_error(std::string("cannot print ") + GiNaC::ex_to<GiNaC::basic>(e).class_name() +
                         " in generated code");
}

std::string Printer::number(const ex& value) const {
  const std::string text = double_literal(to_double(value));
  if (code()) return text;
  // In LaTeX: a rational exactly where it has no finite decimal or is a half (1/3 as
  // \frac{1}{3}, 1/2 as \frac{1}{2}: the mechanics' ½), other constants as decimals without a
  // trailing .0 and with a power of ten (0.25, 2.5e-05 as 2.5 \cdot 10^{-5}).
  const auto fraction = [](const GiNaC::numeric& r) {
    return r.is_rational() && !r.is_integer() && (!is_decimal(r) || r.denom() == 2);
  };
  if (GiNaC::is_a<GiNaC::numeric>(value) && fraction(GiNaC::ex_to<GiNaC::numeric>(value))) {
    const GiNaC::numeric r = GiNaC::ex_to<GiNaC::numeric>(value);
    const std::string sign = r.is_negative() ? "-" : "";
    std::ostringstream os;
    os << sign << "\\frac{" << GiNaC::abs(r.numer()) << "}{" << r.denom() << "}";
    return os.str();
  }
  const std::size_t e = text.find('e');
  const std::string mantissa = text.substr(0, e);
  const std::string digits =
      mantissa.size() > 2 && mantissa.compare(mantissa.size() - 2, 2, ".0") == 0
          ? mantissa.substr(0, mantissa.size() - 2)
          : mantissa;
  if (e == std::string::npos) return digits;
  return digits + " \\cdot 10^{" + std::to_string(std::stoi(text.substr(e + 1))) + "}";
}

std::vector<Printer::Term> Printer::print_terms(const ex& e) {
  if (!GiNaC::is_a<GiNaC::add>(e) || is_constant(e)) {
    const Text t = node(e);
    if (t.precedence == sum && t.text[0] == '-' && !GiNaC::is_a<GiNaC::add>(e))
      return {{t.text.substr(1), true}};
    return {{t.text, false}};
  }
  // Each term as (sort key, text of its magnitude, negative?), positive terms first, then by
  // key: the text, with a grouped product in its parentheses (as it reads inside a product);
  // in LaTeX a number after the other terms of its sign (2 \cos^{2} q_{3} - 1).
  struct Keyed {
    std::string key;
    Term term;
    bool number = false;
  };
  std::vector<Keyed> terms;
  for (std::size_t i = 0; i < e.nops(); ++i) {
    const ex& t = e.op(i);
    // (A negative number counts as positive in C++, where it leads as "-1.0 + ...".)
    const bool number = syntax_ == Syntax::latex && is_constant(t);
    const bool negative = split_product(t).coeff < 0 || (number && to_double(t) < 0);
    const Text magnitude = node(negative ? ex(-t) : t);
    const bool wrap = magnitude.precedence == grouped;
    terms.push_back(
        {wrap ? "(" + magnitude.text + ")" : magnitude.text, {magnitude.text, negative}, number});
  }
  std::sort(terms.begin(), terms.end(), [](const Keyed& a, const Keyed& b) {
    if (a.term.negative != b.term.negative) return !a.term.negative;
    if (a.number != b.number) return !a.number;
    return a.key < b.key;
  });
  ops_.add += static_cast<int>(terms.size()) - 1;
  std::vector<Term> out;
  for (const Keyed& k : terms) out.push_back(k.term);
  return out;
}

Printer::Text Printer::print_add(const ex& e) {
  const std::vector<Term> terms = print_terms(e);
  std::string out = terms[0].negative ? "-" + terms[0].text : terms[0].text;
  for (std::size_t i = 1; i < terms.size(); ++i)
    out += (terms[i].negative ? " - " : " + ") + terms[i].text;
  return {out, sum};
}

Printer::Text Printer::print_mul(const ex& e) {
  const Product split = split_product(e);
  const double coeff = split.coeff;
  std::vector<std::pair<int, std::string>> ranked;  // (latex_rank, text)
  std::vector<std::string> numerators, denominators;
  for (const ex& f : split.factors) {
    if (GiNaC::is_a<GiNaC::power>(f) && is_negative_number(f.op(1))) {
      const ex inverse = GiNaC::pow(f.op(0), -f.op(1));
      denominators.push_back(code() ? factor(inverse) : print(inverse));
    } else {
      const std::string text = factor(f);
      ranked.emplace_back(code() ? 0 : latex_rank(f, text), text);
    }
  }
  std::sort(ranked.begin(), ranked.end());
  for (auto& [rank, text] : ranked) numerators.push_back(std::move(text));
  std::sort(denominators.begin(), denominators.end());
  const double magnitude = std::abs(coeff);
  if (magnitude != 1.0 || numerators.empty())
    numerators.insert(numerators.begin(),
                      code() ? double_literal(magnitude) : number(GiNaC::abs(split.exact)));
  ops_.mul += static_cast<int>(numerators.size() + denominators.size()) - 1;
  const char* times = code() ? "*" : " ";
  std::string out;
  for (std::size_t i = 0; i < numerators.size(); ++i) out += (i ? times : "") + numerators[i];
  if (code()) {
    for (const std::string& d : denominators) out += "/" + d;
  } else if (!denominators.empty()) {
    std::string below;
    for (std::size_t i = 0; i < denominators.size(); ++i) below += (i ? " " : "") + denominators[i];
    out = "\\frac{" + out + "}{" + below + "}";
  }
  return coeff < 0 ? Text{"-" + out, sum} : Text{out, product};
}

Printer::Text Printer::print_power(const ex& e) {
  const ex& base = e.op(0);
  const ex& exponent = e.op(1);
  const bool cpp = code();
  if (exponent.is_equal(GiNaC::numeric(1, 2))) {
    ops_.calls += 1;
    return {cpp ? lane_call("sqrt") + print(base) + ")" : "\\sqrt{" + print(base) + "}", atom};
  }
  if (GiNaC::is_a<GiNaC::numeric>(exponent) &&
      GiNaC::ex_to<GiNaC::numeric>(exponent).is_integer()) {
    const int n = GiNaC::ex_to<GiNaC::numeric>(exponent).to_int();
    if (n > 0) {
      if (!cpp && is_trig(base)) {  // \sin^{2} q_{1}
        ops_.mul += n - 1;
        const std::string call = print_call(base).text;
        const std::size_t name_end = call.find_first_of(" (");
        return {call.substr(0, name_end) + "^{" + std::to_string(n) + "}" + call.substr(name_end),
                atom};
      }
      const std::string b = factor(base);
      ops_.mul += n - 1;
      if (!cpp) return {b + "^{" + std::to_string(n) + "}", atom};
      std::string out = b;
      for (int i = 1; i < n; ++i) out += "*" + b;
      return {out, grouped};
    }
    ops_.mul += 1;
    if (!cpp) return {"\\frac{1}{" + print(GiNaC::pow(base, -n)) + "}", atom};
    return {"1.0/" + factor(GiNaC::pow(base, -n)), grouped};
  }
  ops_.calls += 1;
  if (!cpp) return {"{" + factor(base) + "}^{" + print(exponent) + "}", atom};
  return {lane_call("pow") + print(base) + ", " + print(exponent) + ")", atom};
}

Printer::Text Printer::print_call(const ex& e) {
  const std::string x = print(e.op(0));
  const bool cpp = code();
  ops_.calls += cpp ? 1 : 0;
  if (GiNaC::is_the_function<GiNaC::csgn_SERIAL>(e)) {
    // sign(x), 0 at x = 0 (GiNaC's csgn of a real x).
    if (!cpp) return {"\\operatorname{sgn}(" + x + ")", atom};
    return {lane_call("sign") + x + ")", atom};  // JavaScript's Math.sign(0) is 0 too
  }
  if (GiNaC::is_the_function<GiNaC::tanh_SERIAL>(e))
    return {(cpp ? lane_call("tanh") : "\\tanh(") + x + ")", atom};
  if (GiNaC::is_the_function<GiNaC::abs_SERIAL>(e))
    return {cpp ? lane_call("abs") + x + ")" : "\\left|" + x + "\\right|", atom};
  // \sin q_{1} of a joint variable, \sin(q_{1} + q_{2}) of anything else.
  const bool sine = GiNaC::is_the_function<GiNaC::sin_SERIAL>(e);
  if (cpp) return {call(sine ? "sin" : "cos") + x + ")", atom};
  const bool bare = GiNaC::is_a<GiNaC::symbol>(e.op(0));
  return {std::string(sine ? "\\sin" : "\\cos") + (bare ? " " + x : "(" + x + ")"), atom};
}

Printer::Text Printer::print_pivot_inverse(const ex& e) {
  ops_.mul += 2;  // the division and the tolerance's product
  if (syntax_ == Syntax::latex) return {"\\frac{1}{" + print(e.op(0)) + "}", atom};
  return {"dhgen::lanes::pivot_inverse(" + print(e.op(0)) + ", " + print(e.op(1)) + ")", atom};
}

int Printer::latex_rank(const ex& f, const std::string& text) {
  const ex base = GiNaC::is_a<GiNaC::power>(f) ? f.op(0) : f;
  if (is_trig(base)) return 3;
  if (text[0] == '(') return 2;
  const bool variable =
      text.rfind("q_", 0) == 0 || text.rfind("\\dot", 0) == 0 || text.rfind("\\ddot", 0) == 0;
  return variable ? 1 : 0;
}

std::string Printer::factor(const ex& e) {
  const Text t = node(e);
  // In text a product is a factor as it is ("2 l1 l2"); in code it groups its evaluation.
  const bool bare = t.precedence == atom || (syntax_ == Syntax::text && t.precedence == product);
  return bare ? t.text : "(" + t.text + ")";
}

}  // namespace dhgen
