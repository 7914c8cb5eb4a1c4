// A model file's value: a number, a parameter name or a small arithmetic expression.
//
// Model files are untrusted input (docs/design.md, Untrusted input): an expression accepts only
// decimal numbers, parameter names, `pi`, `+ - * / ^`, parentheses and the functions
// sqrt, sin and cos. Anything else is rejected by `parse_expr` before it can reach a
// generated source file. The generator evaluates expressions exactly (rationals, symbolic
// powers), so parse_expr also bounds that work: numbers have at most 40 digits and a decimal
// exponent within +-400, a constant exponent of `^` lies within +-64, and no sub-expression
// may expand to a polynomial of degree above 64, more than 64 terms or numbers of more
// than 65536 bits (the analogue of CPython's limit on integer digits, CVE-2020-10735). The
// derivation multiplies values together (a link's length squared in its inertia), so a value
// of 64 terms stays well within the budget of the derivation's own expressions (policy.hpp).
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace dhgen {

/// Thrown by parse_expr; `column` is 1-based within the expression text. `too_large`: the
/// expression is well formed but beyond the bounds below.
class ExprError : public std::runtime_error {
 public:
  ExprError(const std::string& what, int column, bool too_large = false)
      : std::runtime_error(what), column(column), too_large(too_large) {}
  int column;
  bool too_large;
};

/// Immutable expression tree. Leaves are numbers (kept as their decimal text so the
/// generator can make them exact rationals), parameter names and `pi`.
class Expr {
 public:
  enum class Kind { number, parameter, pi, neg, add, sub, mul, div, pow, sqrt, sin, cos };

  Expr() : Expr(Kind::number, "0", {}) {}
  static Expr number(const std::string& decimal_text);
  static Expr number(double value);
  static Expr parameter(const std::string& name);
  /// degrees * pi / 180: an angle a model file gives in degrees (`angles: degrees`), in radians.
  static Expr from_degrees(const Expr& degrees);
  /// millimetres / 1000: a length a model file gives in millimetres (`units: mm`), in metres.
  static Expr from_millimetres(const Expr& millimetres);

  Kind kind() const { return node_->kind; }
  /// Decimal text of a number, name of a parameter; empty otherwise.
  const std::string& text() const { return node_->text; }
  const std::vector<Expr>& args() const { return node_->args; }

  /// Value with the given parameter values; throws std::out_of_range on an unknown name.
  double evaluate(const std::map<std::string, double>& parameters) const;
  /// Names of the parameters the expression uses, each once, in first-use order.
  void collect_parameters(std::vector<std::string>& names) const;
  bool is_number() const { return kind() == Kind::number; }
  /// Text as it would be written in a model file (fully parenthesised operators).
  std::string str() const;
  /// Upper bound on the number of terms of the expression once the generator expands it.
  double expanded_terms() const { return node_->size.terms; }

 private:
  /// Upper bounds on the exact form of the expression once the generator expands it:
  /// bits of its rational numbers, polynomial degree in its atoms (parameters, pi, sqrt,
  /// sin, cos) and number of terms.
  struct Size {
    double bits, degree, terms;
  };
  struct Node {
    Kind kind;
    std::string text;
    std::vector<Expr> args;
    Size size;
  };
  static Size size_of(Kind kind, const std::string& text, const std::vector<Expr>& args);
  Expr(Kind kind, std::string text, std::vector<Expr> args);
  friend class ExprParser;
  std::shared_ptr<const Node> node_;
};

/// Parses `text` (grammar: sum := term (('+'|'-') term)*, term := unary (('*'|'/') unary)*,
/// unary := '-' unary | power, power := atom ('^' unary)?, atom := number | name | name '(' sum ')'
/// | '(' sum ')'). Names other than pi, sqrt, sin and cos are parameter names and must match
/// [A-Za-z_][A-Za-z0-9_]*. Throws ExprError naming the column.
Expr parse_expr(const std::string& text);

/// Terms of a sum of `t` terms raised to the power n >= 0, expanded: at most the multinomial
/// count C(n + t - 1, t - 1) (the monomials of degree n in t variables).
double power_terms(double t, double n);

/// True if `name` is a valid identifier for generated code: [A-Za-z_][A-Za-z0-9_]*, and not
/// one of the reserved words pi, sqrt, sin, cos.
bool is_identifier(const std::string& name);
/// The one rule of is_identifier that `name` breaks, as a sentence for a message; empty when it
/// is an identifier.
std::string identifier_problem(const std::string& name);

}  // namespace dhgen
