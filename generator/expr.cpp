#include "expr.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>

namespace dhgen {

Expr::Expr(Kind kind, std::string text, std::vector<Expr> args)
    : node_(std::make_shared<const Node>(Node{kind, std::move(text), std::move(args)})) {}

Expr Expr::number(const std::string& decimal_text) { return Expr(Kind::number, decimal_text, {}); }

Expr Expr::number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return number(std::string(buffer));
}

Expr Expr::parameter(const std::string& name) { return Expr(Kind::parameter, name, {}); }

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
  if (kind() == Kind::parameter &&
      std::find(names.begin(), names.end(), text()) == names.end())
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

namespace {

const std::set<std::string>& reserved_words() {
  // The expression language's own names, and C++ keywords and names the generated code
  // uses, none of which may become a parameter field or a file name.
  static const std::set<std::string> words = {
      "pi", "sqrt", "sin", "cos", "alignas", "alignof", "and", "and_eq", "asm", "auto",
      "bitand", "bitor", "bool", "break", "case", "catch", "char", "class", "compl",
      "concept", "const", "consteval", "constexpr", "constinit", "const_cast", "continue",
      "co_await", "co_return", "co_yield", "decltype", "default", "delete", "do", "double",
      "dynamic_cast", "else", "enum", "explicit", "export", "extern", "false", "float", "for",
      "friend", "goto", "if", "inline", "int", "long", "mutable", "namespace", "new",
      "noexcept", "not", "not_eq", "nullptr", "operator", "or", "or_eq", "private",
      "protected", "public", "register", "reinterpret_cast", "requires", "return", "short",
      "signed", "sizeof", "static", "static_assert", "static_cast", "struct", "switch",
      "template", "this", "thread_local", "throw", "true", "try", "typedef", "typeid",
      "typename", "union", "unsigned", "using", "virtual", "void", "volatile", "wchar_t",
      "while", "xor", "xor_eq", "std", "p", "q", "qd", "qdd", "out", "params"};
  return words;
}

}  // namespace

bool is_identifier(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  if (!(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return reserved_words().count(name) == 0;
}

/// Recursive-descent parser over the grammar documented in expr.hpp.
class ExprParser {
 public:
  explicit ExprParser(const std::string& text) : text_(text) {}

  Expr parse() {
    Expr e = sum();
    skip_space();
    if (pos_ != text_.size()) fail("unexpected '" + std::string(1, text_[pos_]) + "'");
    return e;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ExprError(what, static_cast<int>(pos_) + 1);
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
  Expr sum() {
    Expr e = term();
    for (;;) {
      if (accept('+')) e = Expr(Expr::Kind::add, "", {e, term()});
      else if (accept('-')) e = Expr(Expr::Kind::sub, "", {e, term()});
      else return e;
    }
  }
  Expr term() {
    Expr e = unary();
    for (;;) {
      if (accept('*')) e = Expr(Expr::Kind::mul, "", {e, unary()});
      else if (accept('/')) e = Expr(Expr::Kind::div, "", {e, unary()});
      else return e;
    }
  }
  Expr unary() {
    if (accept('-')) return Expr(Expr::Kind::neg, "", {unary()});
    if (accept('+')) return unary();
    return power();
  }
  Expr power() {
    Expr base = atom();
    if (accept('^')) return Expr(Expr::Kind::pow, "", {base, unary()});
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
    fail("unexpected '" + std::string(1, c) + "'");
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
      if (digits() == 0) fail("malformed exponent");
    }
    return Expr::number(text_.substr(start, pos_ - start));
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
      const Expr::Kind kind =
          id == "sqrt" ? Expr::Kind::sqrt : id == "sin" ? Expr::Kind::sin : Expr::Kind::cos;
      return Expr(kind, "", {arg});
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
