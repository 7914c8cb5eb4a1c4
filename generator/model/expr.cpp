#include "expr.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <vector>

namespace dhgen {

namespace {

// The bounds of expr.hpp: generous for a robot (a double has 17 digits and exponents within
// +-308; link lengths and inertias are polynomials of degree 2 or 3 in a few parameters, of a
// few terms), small enough that exact evaluation of any accepted expression takes
// milliseconds, and (the terms) that the products the derivation forms of them stay small.
constexpr int max_digits = 40;
constexpr int max_decimal_exponent = 400;
constexpr double max_power = 64;
constexpr double max_degree = 64;
constexpr double max_terms = 64;
constexpr double max_bits = 65536;
constexpr double bits_per_digit = 3.3219280948873623;  // log2(10)

/// Significant digits and decimal exponent of a literal the parser accepted.
std::pair<int, long> digits_and_exponent(const std::string& text) {
  int digits = 0;
  long exponent = 0;
  bool leading = true;
  std::size_t i = 0;
  for (; i < text.size() && text[i] != 'e' && text[i] != 'E'; ++i) {
    if (text[i] == '.') continue;
    leading = leading && text[i] == '0';
    if (!leading) ++digits;
  }
  if (i < text.size()) exponent = std::strtol(text.c_str() + i + 1, nullptr, 10);
  return {digits, exponent};
}

std::string shown(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

}  // namespace

double power_terms(double t, double n) {
  if (t <= 1) return 1;
  return std::round(std::exp(std::lgamma(n + t) - std::lgamma(n + 1) - std::lgamma(t)));
}

Expr::Size Expr::size_of(Kind kind, const std::string& text, const std::vector<Expr>& args) {
  const auto arg = [&](std::size_t i) { return args[i].node_->size; };
  switch (kind) {
    case Kind::number: {
      const auto [digits, exponent] = digits_and_exponent(text);
      return {(digits + std::labs(exponent)) * bits_per_digit, 0, 1};
    }
    case Kind::parameter:
    case Kind::pi: return {0, 1, 1};
    case Kind::neg: return arg(0);
    case Kind::add:
    case Kind::sub: {
      const Size a = arg(0), b = arg(1);
      return {a.bits + b.bits, std::max(a.degree, b.degree), a.terms + b.terms};
    }
    case Kind::mul:
    case Kind::div: {
      const Size a = arg(0), b = arg(1);
      return {a.bits + b.bits, a.degree + b.degree, a.terms * b.terms};
    }
    case Kind::pow: {
      const Size a = arg(0), b = arg(1);
      std::vector<std::string> names;
      args[1].collect_parameters(names);
      if (!names.empty()) return {a.bits + b.bits, 1, 1};
      const double n = std::ceil(std::abs(args[1].evaluate({})));
      if (!(n <= max_power)) return {HUGE_VAL, HUGE_VAL, HUGE_VAL};
      return {a.bits * std::max(n, 1.0) + b.bits, a.degree * n, power_terms(a.terms, n)};
    }
    case Kind::sqrt:
    case Kind::sin:
    case Kind::cos: return {arg(0).bits, 1, 1};
  }
  return {0, 0, 1};
}

Expr::Expr(Kind kind, std::string text, std::vector<Expr> args)
    : node_(std::make_shared<const Node>(Node{kind, text, args, size_of(kind, text, args)})) {}

Expr Expr::number(const std::string& decimal_text) { return Expr(Kind::number, decimal_text, {}); }

Expr Expr::number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return number(std::string(buffer));
}

Expr Expr::parameter(const std::string& name) { return Expr(Kind::parameter, name, {}); }

Expr Expr::from_degrees(const Expr& degrees) {
  return Expr(Kind::div, "",
              {Expr(Kind::mul, "", {degrees, Expr(Kind::pi, "", {})}), number("180")});
}

Expr Expr::from_millimetres(const Expr& millimetres) {
  return Expr(Kind::div, "", {millimetres, number("1000")});
}

double Expr::evaluate(const std::map<std::string, double>& parameters) const {
  const auto arg = [&](std::size_t i) { return args()[i].evaluate(parameters); };
  switch (kind()) {
    case Kind::number: return std::strtod(text().c_str(), nullptr);
    case Kind::parameter: return parameters.at(text());
    case Kind::pi: return M_PI;
    case Kind::neg: return -arg(0);
    case Kind::add: return arg(0) + arg(1);
    case Kind::sub: return arg(0) - arg(1);
    case Kind::mul: return arg(0) * arg(1);
    case Kind::div: return arg(0) / arg(1);
    case Kind::pow: return std::pow(arg(0), arg(1));
    case Kind::sqrt: return std::sqrt(arg(0));
    case Kind::sin: return std::sin(arg(0));
    case Kind::cos: return std::cos(arg(0));
  }
  return 0.0;
}

void Expr::collect_parameters(std::vector<std::string>& names) const {
  if (kind() == Kind::parameter && std::find(names.begin(), names.end(), text()) == names.end())
    names.push_back(text());
  for (const Expr& a : args()) a.collect_parameters(names);
}

std::string Expr::str() const {
  const auto binary = [&](const char* op) {
    return "(" + args()[0].str() + " " + op + " " + args()[1].str() + ")";
  };
  switch (kind()) {
    case Kind::number:
    case Kind::parameter: return text();
    case Kind::pi: return "pi";
    case Kind::neg: return "(-" + args()[0].str() + ")";
    case Kind::add: return binary("+");
    case Kind::sub: return binary("-");
    case Kind::mul: return binary("*");
    case Kind::div: return binary("/");
    case Kind::pow: return binary("^");
    case Kind::sqrt: return "sqrt(" + args()[0].str() + ")";
    case Kind::sin: return "sin(" + args()[0].str() + ")";
    case Kind::cos: return "cos(" + args()[0].str() + ")";
  }
  return "?";
}

/// Recursive-descent parser over the grammar documented in expr.hpp.
class ExprParser {
 public:
  explicit ExprParser(const std::string& text) : text_(text) {}

  Expr parse() {
    Expr e = sum();
    skip_space();
    if (pos_ != text_.size()) fail(unexpected());
    return e;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ExprError(what, static_cast<int>(pos_) + 1);
  }
  /// "unexpected 'X'" for the character at pos_: a whole UTF-8 character, or a byte that is not
  /// one as \xNN (a terminal would show half a character as a replacement mark).
  std::string unexpected() const {
    const unsigned char lead = static_cast<unsigned char>(text_[pos_]);
    const std::size_t length = lead >= 0xf0 ? 4 : lead >= 0xe0 ? 3 : lead >= 0xc2 ? 2 : 1;
    bool whole = lead < 0x80 || (length > 1 && pos_ + length <= text_.size());
    for (std::size_t i = 1; whole && i < length; ++i)
      whole = (static_cast<unsigned char>(text_[pos_ + i]) & 0xc0) == 0x80;
    if (text_.compare(pos_, 2, "\xc2\xb0") == 0)
      return "unexpected '\xc2\xb0': a degree sign follows a whole angle (alpha: 90\xc2\xb0), or "
             "the file sets angles: degrees";
    if (whole && std::isprint(lead) == 0 && lead < 0x80) whole = false;
    if (whole) return "unexpected '" + text_.substr(pos_, length) + "'";
    char hex[8];
    std::snprintf(hex, sizeof hex, "\\x%02x", lead);
    return std::string("unexpected byte ") + hex + " (not a character of UTF-8 text)";
  }
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  bool accept(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  /// A node for the operator at `column`, within the bounds of expr.hpp.
  Expr make(Expr::Kind kind, std::vector<Expr> args, std::size_t column) const {
    if (kind == Expr::Kind::pow) check_exponent(args[1], column);
    Expr e(kind, "", std::move(args));
    const Expr::Size& size = e.node_->size;
    const auto at = [&](const std::string& what) {
      throw ExprError("expanding this exactly gives " + what, static_cast<int>(column) + 1, true);
    };
    if (size.degree > max_degree) at("a polynomial of degree above 64");
    if (size.terms > max_terms)
      at("up to " + shown(size.terms) + " terms, more than the " + shown(max_terms) +
         " a model value may have");
    if (size.bits > max_bits) at("numbers of more than 65536 bits");
    return e;
  }
  void check_exponent(const Expr& exponent, std::size_t column) const {
    std::vector<std::string> names;
    exponent.collect_parameters(names);
    if (!names.empty()) return;
    const double n = exponent.evaluate({});
    if (!(std::abs(n) <= max_power))
      throw ExprError("the exponent of '^' is " + shown(n) + "; expected a value within +-64",
                      static_cast<int>(column) + 1, true);
  }
  Expr sum() {
    Expr e = term();
    for (;;) {
      const std::size_t at = pos_;
      if (accept('+'))
        e = make(Expr::Kind::add, {e, term()}, at);
      else if (accept('-'))
        e = make(Expr::Kind::sub, {e, term()}, at);
      else
        return e;
    }
  }
  Expr term() {
    Expr e = unary();
    for (;;) {
      const std::size_t at = pos_;
      if (accept('*'))
        e = make(Expr::Kind::mul, {e, unary()}, at);
      else if (accept('/'))
        e = make(Expr::Kind::div, {e, unary()}, at);
      else
        return e;
    }
  }
  Expr unary() {
    if (accept('-')) return Expr(Expr::Kind::neg, "", {unary()});
    if (accept('+')) return unary();
    return power();
  }
  Expr power() {
    Expr base = atom();
    skip_space();
    const std::size_t at = pos_;
    if (accept('^')) return make(Expr::Kind::pow, {base, unary()}, at);
    return base;
  }
  Expr atom() {
    skip_space();
    if (++depth_ > 64) fail("expression nested too deeply");
    Expr e = atom_inner();
    --depth_;
    return e;
  }
  Expr atom_inner() {
    if (pos_ >= text_.size()) fail("expected a number, a name or '('");
    const char c = text_[pos_];
    if (accept('(')) {
      Expr e = sum();
      if (!accept(')')) fail("expected ')'");
      return e;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name();
    fail(unexpected());
  }
  Expr number() {
    const std::size_t start = pos_;
    const auto digits = [&] {
      std::size_t n = 0;
      while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_]))) {
        ++pos_;
        ++n;
      }
      return n;
    };
    std::size_t n = digits();
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      n += digits();
    }
    if (n == 0) fail("malformed number");
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      const std::size_t exponent_start = pos_;
      if (digits() == 0) fail("malformed exponent");
      const std::string exponent = text_.substr(exponent_start, pos_ - exponent_start);
      const std::size_t first = std::min(exponent.find_first_not_of('0'), exponent.size());
      if (exponent.size() - first > 3 ||
          std::stoi("0" + exponent.substr(first)) > max_decimal_exponent) {
        pos_ = start;
        fail(
            "the decimal exponent of a number must lie within +-400 (a double's range is "
            "about 1e-324 to 1e308)");
      }
    }
    const Expr e = Expr::number(text_.substr(start, pos_ - start));
    if (digits_and_exponent(e.text()).first > max_digits) {
      pos_ = start;
      fail("a number has at most 40 significant digits (a double holds 17)");
    }
    return e;
  }
  Expr name() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
      ++pos_;
    const std::string id = text_.substr(start, pos_ - start);
    if (id == "pi") return Expr(Expr::Kind::pi, "", {});
    if (id == "sqrt" || id == "sin" || id == "cos") {
      if (!accept('(')) fail("expected '(' after " + id);
      Expr arg = sum();
      if (!accept(')')) fail("expected ')'");
      const Expr::Kind kind = id == "sqrt"  ? Expr::Kind::sqrt
                              : id == "sin" ? Expr::Kind::sin
                                            : Expr::Kind::cos;
      return Expr(kind, "", {arg});
    }
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == '(') {
      pos_ = start;
      fail("unknown function '" + id +
           "'; the functions an expression may use are sqrt, sin and cos");
    }
    if (!is_identifier(id)) {
      pos_ = start;
      fail("'" + id + "' is a reserved word, not a parameter name");
    }
    return Expr::parameter(id);
  }

  const std::string& text_;
  std::size_t pos_ = 0;
  int depth_ = 0;
};

Expr parse_expr(const std::string& text) {
  if (text.size() > 1000) throw ExprError("expression longer than 1000 characters", 1);
  return ExprParser(text).parse();
}

}  // namespace dhgen
