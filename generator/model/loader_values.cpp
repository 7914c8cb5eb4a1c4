// The values of a model file, one at a time: names, words, numbers and expressions, angles
// and lengths in the file's units (docs/guide.md, Model files). Each problem is recorded with
// its file, line and field (Loader::fail) and abandons only the value at hand.
#include <algorithm>
#include <cctype>
#include <cmath>

#include "loader.hpp"

namespace dhgen {
namespace loader {
namespace {

constexpr std::size_t max_parameters = 256;
constexpr std::size_t max_description = 500;
const std::string degree_sign = "\xc2\xb0";

/// YAML's spellings of infinity and NaN (.inf, -.Inf, .NAN, ...), which are numbers to a
/// YAML reader but never valid model values.
bool is_yaml_non_finite(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text == ".inf" || text == "+.inf" || text == "-.inf" || text == ".nan";
}

/// The rule a name breaks, as identifier_problem says it, or names the C++ standard reserves
/// for the implementation (`__x`, `_X`); empty for a valid name.
std::string name_problem(const std::string& name) {
  const std::string rule = identifier_problem(name);
  if (!rule.empty()) return rule;
  if (name.find("__") != std::string::npos) return "a name must not contain '__'";
  if (name.size() > 1 && name[0] == '_' && std::isupper(static_cast<unsigned char>(name[1])))
    return "a name must not start with '_' and a capital";
  return "";
}

/// True for q, q1, q12: the joint variables of textbook DH tables.
bool is_joint_variable(const std::string& word) {
  return !word.empty() && word[0] == 'q' &&
         word.find_first_not_of("0123456789", 1) == std::string::npos;
}

/// The last path component of a field ("theta" of "links[2].theta").
std::string key_of(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

}  // namespace

std::string Loader::scalar(const Field& f, const std::string& expected) const {
  if (!f.node.IsScalar()) fail(f, "expected " + expected + ", got " + kind_of(f.node));
  return f.node.Scalar();
}

std::string Loader::name(const Field& f) const {
  const std::string text = scalar(f, "a name");
  const std::string rule = name_problem(text);
  if (!rule.empty()) fail(f, quote(text) + " is not a valid name: " + rule);
  return text;
}

/// The description on one line: it may end up in comments of generated code, so the
/// characters that could end a comment (newline, backslash, `*/`) are kept out.
std::string Loader::description(const Field& f) const {
  const std::string text = scalar(f, "a one-line text");
  std::string out;
  for (char c : text) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else if (std::iscntrl(static_cast<unsigned char>(c)) || c == '\\') {
      fail(f, "the description must not contain control characters or '\\'");
    } else {
      out += c;
    }
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  if (out.find("*/") != std::string::npos) fail(f, "the description must not contain '*/'");
  if (out.size() > max_description)
    fail(f, "the description is longer than " + std::to_string(max_description) + " characters");
  return out;
}

Convention Loader::convention(const Field& f) const {
  const std::string text = scalar(f, "standard or modified");
  if (text == "standard") return Convention::standard;
  if (text == "modified") return Convention::modified;
  fail(f, "unknown convention " + quote(text) + "; expected standard or modified");
}

/// `angles: radians` (the default) or `degrees`: the unit of alpha, theta and revolute limits.
bool Loader::angle_unit(const Field& f) const {
  const std::string text = scalar(f, "radians or degrees");
  if (text != "radians" && text != "degrees")
    fail(f, "unknown angle unit " + quote(text) + "; expected radians or degrees");
  return text == "degrees";
}

/// A twist or offset: in degrees when the file says so or the value ends in a degree sign
/// (`90°`), else in radians, where a value beyond 2 pi in magnitude is most likely in degrees.
Expr Loader::angle(const Field& f) {
  std::string text = scalar(f, "an angle: a number or an expression such as pi/2");
  const bool marked =
      text.size() > degree_sign.size() &&
      text.compare(text.size() - degree_sign.size(), std::string::npos, degree_sign) == 0;
  if (marked) text.resize(text.size() - degree_sign.size());
  const Expr e = expression(f, text);
  if (degrees_ || marked) return Expr::from_degrees(e);
  const double value = e.evaluate(values_);
  if (std::abs(value) > 2 * M_PI)
    warn(f.path + line_note(f.line) + " is " + number_text(value) +
         " rad, more than 2 pi in magnitude: did you mean degrees? (set angles: degrees)");
  return e;
}

/// A length: in metres, or in millimetres when the file sets units: mm.
Expr Loader::length(const Field& f) {
  const Expr e = expression(f);
  return millimetres_ ? Expr::from_millimetres(e) : e;
}

JointType Loader::joint(const Field& f) const {
  const std::string text = scalar(f, "revolute, prismatic or fixed");
  if (text == "revolute") return JointType::revolute;
  if (text == "prismatic") return JointType::prismatic;
  if (text == "fixed") return JointType::fixed;
  fail(f, "unknown joint type " + quote(text) + "; expected one of revolute, prismatic, fixed");
}

bool Loader::boolean(const Field& f) const {
  const std::string text = scalar(f, "true or false");
  if (text != "true" && text != "false") fail(f, "expected true or false, got " + quote(text));
  return text == "true";
}

/// A textbook table's `theta: q1` (or `d: q3`): the joint variable is implicit in a model file.
void Loader::joint_variable_hint(const Field& f, const std::string& text) const {
  std::string word;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const char c = i < text.size() ? text[i] : ' ';
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
      word += c;
      continue;
    }
    if (is_joint_variable(word) && values_.count(word) == 0) {
      const std::string key = key_of(f.path);
      if (key == "theta" || key == "d")
        fail(f, quote(word) + " is a joint variable, which a model file never writes: " + key +
                    " is the joint's constant offset and q is implicit (a revolute joint turns "
                    "by q + theta, a prismatic one slides by q + d); write " +
                    key + ": 0 for no offset");
      fail(f, quote(word) +
                  " is a joint variable; a model file's values are constants and "
                  "parameters, and q is implicit in theta (revolute) or d (prismatic)");
    }
    word.clear();
  }
}

/// Parses `text` (the scalar of `f`, less a unit mark) as an expression; references to
/// parameters are not checked yet.
Expr Loader::parse_field(const Field& f, const std::string& text) const {
  if (is_yaml_non_finite(text))
    fail(f, "non-finite number " + quote(text) + "; expected a finite number");
  joint_variable_hint(f, text);
  try {
    return parse_expr(text);
  } catch (const ExprError& e) {
    fail(f, (e.too_large ? "expression " + quote(text) + " is too large: "
                         : "malformed expression " + quote(text) + ": ") +
                e.what() + " at column " + std::to_string(e.column));
  }
}

/// Value with the parameters' default values, which must be finite.
double Loader::finite_value(const Field& f, const Expr& e) const {
  const double value = e.evaluate(values_);
  if (!std::isfinite(value))
    fail(f, quote(f.node.Scalar()) + " evaluates to " + number_text(value) +
                " with the parameters' default values; expected a finite number");
  return value;
}

Expr Loader::expression(const Field& f) {
  return expression(f, scalar(f, "a number or an expression such as pi/2 or l1/2"));
}

/// An expression over the declared parameters, e.g. `m1*l1^2/12`. One over a parameter whose
/// own declaration has a problem is abandoned without a second report.
Expr Loader::expression(const Field& f, const std::string& text) {
  const Expr e = parse_field(f, text);
  std::vector<std::string> names;
  e.collect_parameters(names);
  for (const std::string& n : names) {
    if (broken_.count(n)) throw Abandoned{};
    if (values_.count(n) == 0)
      fail(f, "unknown parameter " + quote(n) + " in " + quote(text) +
                  (declared_.empty() ? "; the file declares no parameters"
                                     : "; declared parameters: " + join(declared_)));
  }
  finite_value(f, e);
  used_.insert(names.begin(), names.end());
  field_lines_[f.path] = f.line;
  return e;
}

/// A value fixed when the file is read (a parameter's value, a joint limit): numbers,
/// pi and functions, but no parameter.
double Loader::constant(const Field& f) const {
  const Expr e = parse_field(f, scalar(f, "a number or an expression such as pi/2"));
  std::vector<std::string> names;
  e.collect_parameters(names);
  if (!names.empty())
    fail(f, "expected a constant, found the name " + quote(names.front()) +
                "; parameters cannot be used here");
  return finite_value(f, e);
}

/// [x, y, z]: lengths (in the file's unit) or, for gravity, m/s^2.
std::array<Expr, 3> Loader::vector3(const Field& f, bool lengths) {
  const std::vector<Field> items = list(f, "a list of 3 values [x, y, z]", 3, 3);
  std::array<Expr, 3> out;
  bool complete = true;
  for (int i = 0; i < 3; ++i)
    complete &= attempt([&] { out[i] = lengths ? length(items[i]) : expression(items[i]); });
  if (!complete) throw Abandoned{};
  return out;
}

/// Task rows (docs/methods.md §3): the end point's position x, y, z (rows 0-2 of the geometric
/// Jacobian) and its angular velocity wx, wy, wz (rows 3-5), a subset in that order.
std::vector<int> Loader::task(const Field& f) {
  const std::string expected =
      "a non-empty subset of [x, y, z, wx, wy, wz] in that order, without repeats";
  std::vector<int> rows;
  for (const Field& item : list(f, expected, 1, 6)) {
    const std::string axis = scalar(item, "x, y, z, wx, wy or wz");
    int row = 0;
    while (row < 6 && axis != axis_name(row)) ++row;
    if (row == 6)
      fail(item, "unknown task coordinate " + quote(axis) + "; expected x, y, z, wx, wy or wz");
    if (!rows.empty() && row <= rows.back()) fail(f, "expected " + expected);
    rows.push_back(row);
  }
  return rows;
}

/// The named parameters. One with a problem is reported and remembered as broken, so that the
/// values using it are not reported again.
std::vector<Parameter> Loader::parameters(const Field& f) {
  if (!f.node.IsMap())
    fail(f, "expected a mapping of parameter names to numbers, got " + kind_of(f.node));
  if (f.node.size() > max_parameters)
    fail(f, "more than " + std::to_string(max_parameters) + " parameters");
  std::vector<Parameter> out;
  for (auto it = f.node.begin(); it != f.node.end(); ++it) {
    const int line = line_of(it->first, f.line);
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
    const Field key_field{it->first, child_path(f.path, key), line};
    const bool ok = attempt([&] {
      const std::string param = name(key_field);
      if (values_.count(param)) fail(key_field, "duplicate parameter " + quote(param));
      const double value = constant({it->second, key_field.path, line});
      values_[param] = value;
      declared_.push_back(param);
      out.push_back({param, value, value});
    });
    if (!ok && !key.empty() && values_.count(key) == 0) broken_.insert(key);
  }
  return out;
}

}  // namespace loader
}  // namespace dhgen
