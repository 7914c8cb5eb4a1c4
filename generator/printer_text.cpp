// The printer's plain text (Syntax::text, printer.hpp): the base parameters' sums as
// `dhgen generate` writes them (base_grouping.cpp, written_sum).
#include <algorithm>
#include <sstream>
#include <tuple>

#include "printer.hpp"
#include "text.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

std::string printed(const ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

/// An exact rational as its decimal form when it has one (0.4318, as a model file writes
/// it), otherwise as p/q; a floating-point number to 6 significant digits.
std::string number_text(const GiNaC::numeric& x) {
  if (!x.is_rational()) return significant(x.to_double());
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

}  // namespace

bool is_negative(const ex& t) {
  if (GiNaC::is_a<GiNaC::numeric>(t)) return GiNaC::ex_to<GiNaC::numeric>(t).is_negative();
  if (GiNaC::is_a<GiNaC::mul>(t))
    for (std::size_t i = 0; i < t.nops(); ++i)
      if (GiNaC::is_a<GiNaC::numeric>(t.op(i)) && is_negative(t.op(i))) return true;
  return false;
}

Printer::Text Printer::text_node(const ex& e) {
  if (GiNaC::is_a<GiNaC::numeric>(e)) {
    const std::string s = number_text(GiNaC::ex_to<GiNaC::numeric>(e));
    return {s, s[0] == '-' ? sum : s.find('/') != std::string::npos ? product : atom};
  }
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    const auto found = names_.find(e);
    if (found == names_.end()) return {printed(e), atom};
    reads_.insert(e);
    return {found->second, atom};
  }
  if (e.is_equal(GiNaC::Pi)) return {"pi", atom};
  if (GiNaC::is_a<GiNaC::add>(e)) return text_add(e);
  if (GiNaC::is_a<GiNaC::mul>(e)) return text_mul(e);
  if (GiNaC::is_a<GiNaC::power>(e)) return text_power(e);
  if (GiNaC::is_a<GiNaC::function>(e)) {
    std::string s = GiNaC::ex_to<GiNaC::function>(e).get_name() + "(";
    for (std::size_t i = 0; i < e.nops(); ++i) s += (i ? ", " : "") + print(e.op(i));
    return {s + ")", atom};
  }
  return {printed(e), sum};
}

// Operands sorted by their text, as in code: GiNaC's order changes from run to run. A sum's
// terms come symbols first, then numbers; positive before negative.
Printer::Text Printer::text_add(const ex& e) {
  std::vector<std::tuple<bool, bool, std::string>> terms;  // (number, negative, magnitude)
  for (std::size_t i = 0; i < e.nops(); ++i) {
    const bool minus = is_negative(e.op(i));
    terms.emplace_back(GiNaC::is_a<GiNaC::numeric>(e.op(i)), minus,
                       print(minus ? -e.op(i) : e.op(i)));
  }
  std::sort(terms.begin(), terms.end());
  std::string s;
  for (const auto& [number, minus, term] : terms)
    s += s.empty() ? (minus ? "-" : "") + term : (minus ? " - " : " + ") + term;
  return {s, sum};
}

Printer::Text Printer::text_mul(const ex& e) {
  if (is_negative(e)) return {"-" + factor(-e), sum};
  std::string number;  // first: "2 l^2"
  std::vector<std::string> factors;
  for (std::size_t i = 0; i < e.nops(); ++i)
    (GiNaC::is_a<GiNaC::numeric>(e.op(i)) ? number : factors.emplace_back()) = factor(e.op(i));
  std::sort(factors.begin(), factors.end());
  for (const std::string& f : factors) number += (number.empty() ? "" : " ") + f;
  return {number, product};
}

Printer::Text Printer::text_power(const ex& e) {
  const ex& base = e.op(0);
  const ex& exponent = e.op(1);
  if (exponent.is_equal(GiNaC::numeric(1, 2))) return {"sqrt(" + print(base) + ")", atom};
  const Text b = node(base), power = node(exponent);
  const bool plain = GiNaC::is_a<GiNaC::numeric>(exponent) && power.precedence == atom;
  const std::string b_text = b.precedence == atom ? b.text : "(" + b.text + ")";
  return {b_text + "^" + (plain ? power.text : "(" + power.text + ")"), atom};
}

}  // namespace dhgen
