// Model files: YAML text to a validated Model (docs/design.md, Untrusted input).
//
// A model file is untrusted input, so everything is checked here, at the boundary, before
// any of it can reach a generated source: the keys (unknown and duplicate keys are errors),
// the shape of every value, every expression (parsed by parse_expr, evaluated with the
// parameters' default values, finite), the names (identifiers, unique) and the physics
// (non-negative masses, inertias that a rigid body can have). Each error is a ModelError
// naming the file, the line and the field path, e.g. `links[2].inertia`; list indices in
// field paths are 1-based, like DH row numbers. The Model is built locally and returned
// only when every check has passed.
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "model.hpp"
#include "sha256.hpp"
#include "text.hpp"

namespace dhgen {
namespace {

constexpr std::size_t max_file_bytes = 1 << 20;
// The generated code grows as n^2 (the Coriolis matrix, the derivatives of tau, the
// regressor) and so do generating and compiling it: docs/benchmarks.md (Scaling) measures a
// 24-joint arm at a few seconds to generate, into kernels of up to ~90,000 operations (the
// derivatives of tau). Longer chains would still complete, but slowly and into ever larger
// kernels, and every arm in use has far fewer joints. The one joint cap (model.hpp).
constexpr std::size_t max_links = max_joints;
constexpr std::size_t max_parameters = 256;
constexpr std::size_t max_description = 500;
// Relative tolerance of the inertia checks: published tables are rounded, and a thin rod's
// [0, I, I] sits exactly on the triangle inequality's boundary.
constexpr double inertia_rtol = 1e-9;

const std::vector<std::string> top_level_keys = {
    "name",       "description",     "convention",
    "angles",     "gravity",         "task",
    "parameters", "links",           "allow_nonphysical_inertia",
    "coulomb",    "coulomb_velocity"};
const std::vector<std::string> link_keys = {"name",  "joint", "a",   "alpha",   "d",
                                            "theta", "mass",  "com", "inertia", "limits",
                                            "Jm",    "G",     "B",   "Tc"};

/// `text` quoted for a message: control characters escaped (the message reaches a
/// terminal) and long input cut short.
std::string quote(const std::string& text) {
  constexpr std::size_t max_shown = 60;
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < max_shown; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (std::iscntrl(c)) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += text[i];
    }
  }
  return out + (text.size() > max_shown ? "...'" : "'");
}

std::string number_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", value);
  return buffer;
}

std::string kind_of(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar: return "the scalar " + quote(node.Scalar());
    default: return "nothing";
  }
}

/// YAML's spellings of infinity and NaN (.inf, -.Inf, .NAN, ...), which are numbers to a
/// YAML reader but never valid model values.
bool is_yaml_non_finite(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text == ".inf" || text == "+.inf" || text == "-.inf" || text == ".nan";
}

/// A name that becomes a C++ identifier or a file name. Beyond is_identifier, names the
/// C++ standard reserves for the implementation (`__x`, `_X`) are refused.
bool is_valid_name(const std::string& name) {
  const bool reserved =
      name.find("__") != std::string::npos ||
      (name.size() > 1 && name[0] == '_' && std::isupper(static_cast<unsigned char>(name[1])));
  return is_identifier(name) && !reserved;
}

/// Actuation as Corke's toolbox states it (docs/methods.md §4): a gear ratio G != 0, a motor
/// inertia Jm >= 0 and viscous friction B >= 0, and Coulomb friction that opposes the motion
/// (Tc[1] >= 0 for qd > 0, Tc[2] <= 0 for qd < 0), so that friction never supplies energy.
template <class Fail>
void check_actuation(const NumericLink& n, const std::string& prefix, const Fail& fail) {
  if (n.G == 0)
    fail(prefix + "G", "gear ratio 0; expected a non-zero ratio (motor/joint velocity)");
  if (n.Jm < 0)
    fail(prefix + "Jm", "negative motor inertia " + number_text(n.Jm) + " kg m^2; expected >= 0");
  if (n.B < 0)
    fail(prefix + "B",
         "negative viscous friction " + number_text(n.B) + " N m s/rad; expected >= 0");
  if (n.Tc[0] < 0 || n.Tc[1] > 0)
    fail(prefix + "Tc", "Coulomb friction [" + number_text(n.Tc[0]) + ", " + number_text(n.Tc[1]) +
                            "] would drive the joint; expected [Tc+ >= 0, Tc- <= 0] (the values "
                            "for positive and negative joint velocity)");
}

/// Masses must be non-negative and inertias about the COM those of a rigid body: positive
/// semidefinite, with principal moments obeying the triangle inequality I1 + I2 >= I3
/// (each moment is a sum of two second moments of the mass distribution). Published tables
/// that break the triangle inequality, e.g. an inertia only meaningful about the joint
/// axis, are accepted with a warning when the file sets allow_nonphysical_inertia.
/// Checked at Parameter::value; model.lines locates the fields.
void check_physics(const Model& model, std::vector<std::string>* warnings) {
  const NumericModel numeric = evaluate_model(model);
  const auto fail = [&](const std::string& path, const std::string& message) {
    const auto line = model.lines.find(path);
    throw ModelError(model.source, line == model.lines.end() ? 0 : line->second, path, message);
  };
  bool any_nonphysical = false;
  for (std::size_t i = 0; i < numeric.links.size(); ++i) {
    const NumericLink& n = numeric.links[i];
    const std::string prefix = "links[" + std::to_string(i + 1) + "].";
    if (n.mass < 0)
      fail(prefix + "mass", "negative mass " + number_text(n.mass) + " kg; expected a mass >= 0");
    check_actuation(n, prefix, fail);
    const Eigen::Vector3d moments =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(n.inertia, Eigen::EigenvaluesOnly)
            .eigenvalues();  // ascending
    const double tol = inertia_rtol * moments.cwiseAbs().maxCoeff();
    const std::string shown = "principal moments (" + number_text(moments[0]) + ", " +
                              number_text(moments[1]) + ", " + number_text(moments[2]) + ")";
    if (moments[0] < -tol)
      fail(prefix + "inertia", "inertia is not positive semidefinite: " + shown);
    if (moments[0] + moments[1] >= moments[2] - tol) continue;
    const std::string broken = shown + " break the triangle inequality I1 + I2 >= I3";
    if (!model.allow_nonphysical_inertia)
      fail(prefix + "inertia",
           broken +
               " that every rigid body satisfies (set "
               "allow_nonphysical_inertia: true to accept published data that does not)");
    if (warnings)
      warnings->push_back(model.source + ": " + prefix + "inertia: " + broken +
                          "; accepted because allow_nonphysical_inertia is set");
    any_nonphysical = true;
  }
  if (model.allow_nonphysical_inertia && !any_nonphysical && warnings)
    warnings->push_back(model.source + ": allow_nonphysical_inertia is set (line " +
                        std::to_string(model.lines.at("allow_nonphysical_inertia")) +
                        ") but every inertia is physical");
}

[[noreturn]] void throw_too_large(const std::string& source) {
  throw ModelError(source, 0, "", "file is larger than 1 MiB; a model file is a few kilobytes");
}

/// A value in the document with the field path and line that messages report. Values found
/// in a mapping are located at their key: a null value's own mark points past it.
struct Field {
  YAML::Node node;
  std::string path;
  int line;
};

class Loader {
 public:
  Loader(const std::string& source, std::vector<std::string>* warnings)
      : source_(source), warnings_(warnings) {}

  Model load(const std::string& text) {
    const Field root{parse_yaml(text), "", 1};
    check_tags(root);
    if (!root.node.IsMap())
      fail(root,
           "expected a mapping of model keys (name, gravity, links, ...) at the top "
           "level, got " +
               kind_of(root.node));
    check_keys(root, top_level_keys);

    Model model;
    model.source = source_;
    model.sha256 = sha256_hex(text);
    model.name = name(required(root, "name"));
    if (const auto f = member(root, "description")) model.description = description(*f);
    if (const auto f = member(root, "convention")) model.convention = convention(*f);
    if (const auto f = member(root, "angles")) degrees_ = angle_unit(*f);
    if (const auto f = member(root, "parameters")) model.parameters = parameters(*f);
    model.gravity = vector3(required(root, "gravity"));
    model.task = {0, 1, 2};
    if (const auto f = member(root, "task")) model.task = task(*f);
    if (const auto allow = member(root, "allow_nonphysical_inertia")) {
      model.allow_nonphysical_inertia = boolean(*allow);
      field_lines_[allow->path] = allow->line;
    }

    coulomb(root, model);

    const Field links_field = required(root, "links");
    model.links = links(links_field);
    if (model.dof() == 0)
      fail(links_field,
           "the model has no joint: every row is fixed; expected at least one "
           "revolute or prismatic row");
    model.lines = field_lines_;
    check_physics(model, warnings_);
    warn_unused_parameters(model);
    return model;
  }

 private:
  [[noreturn]] void fail(const Field& f, const std::string& message) const {
    throw ModelError(source_, f.line, f.path, message);
  }

  void warn(const std::string& message) const {
    if (warnings_) warnings_->push_back(source_ + ": " + message);
  }

  /// The file's one YAML document. A second one is an error, as in PyYAML's safe_load,
  /// rather than silently ignored. (YAML::LoadAll is not used: it never returns on some
  /// inputs, such as a lone ",". The parser is asked for two documents at most.)
  YAML::Node parse_yaml(const std::string& text) const {
    try {
      const YAML::Node root = YAML::Load(text);
      std::istringstream in(text);
      YAML::Parser parser(in);
      DocumentStarts starts;
      if (parser.HandleNextDocument(starts) && parser.HandleNextDocument(starts))
        fail({{}, "", starts.line}, "a second YAML document; a model file holds exactly one");
      return root;
    } catch (const YAML::Exception& e) {
      // yaml-cpp's messages about tabs do not always say so, nor point at the tab's line.
      std::istringstream lines(text);
      std::string line;
      for (int number = 1; std::getline(lines, line); ++number)
        if (line.substr(0, line.find_first_not_of(" \t")).find('\t') != std::string::npos)
          throw ModelError(source_, number, "",
                           "a tab in the indentation; YAML indents with spaces only");
      throw ModelError(source_, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                       "YAML syntax error: " + e.msg);
    }
  }

  /// Remembers the line of the last document start and ignores every other parser event.
  struct DocumentStarts : YAML::EventHandler {
    int line = 1;
    void OnDocumentStart(const YAML::Mark& mark) override { line = mark.line + 1; }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  };

  /// Rejects every explicit tag (`!!python/object:...`, `!!str`, `!x`): a model file's values
  /// are plain scalars, lists and mappings. Aliases are followed, within a budget of nodes,
  /// so that nested aliases cannot make the walk exponential, and within a depth, so that an
  /// alias inside its own anchor (`&a [*a]`, a cycle) cannot overflow the stack.
  void check_tags(const Field& f) const {
    std::size_t budget = 100000;
    check_tags(f, budget, 0);
  }
  void check_tags(const Field& f, std::size_t& budget, int depth) const {
    if (budget-- == 0) fail(f, "the document's aliases expand to more than 100000 nodes");
    if (depth > 64)
      fail(f, "the document nests more than 64 levels deep (an alias inside its own anchor?)");
    const std::string& tag = f.node.Tag();
    if (!tag.empty() && tag != "?" && tag != "!")
      fail(f, "unsupported YAML tag " + quote(tag) + "; a model file uses no tags");
    if (f.node.IsSequence())
      for (std::size_t i = 0; i < f.node.size(); ++i)
        check_tags(
            {f.node[i], f.path + "[" + std::to_string(i + 1) + "]", line_of(f.node[i], f.line)},
            budget, depth + 1);
    if (f.node.IsMap())
      for (auto it = f.node.begin(); it != f.node.end(); ++it) {
        const int line = line_of(it->first, f.line);
        const std::string key = it->first.IsScalar() ? it->first.Scalar() : "?";
        check_tags({it->first, f.path, line}, budget, depth + 1);
        check_tags({it->second, child_path(f.path, key), line}, budget, depth + 1);
      }
  }

  static std::string child_path(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  static int line_of(const YAML::Node& node, int fallback) {
    return node.Mark().line >= 0 ? node.Mark().line + 1 : fallback;
  }

  /// Rejects keys that are not plain scalars, keys not in `allowed`, and repeated keys
  /// (YAML readers disagree on which of two values wins).
  void check_keys(const Field& map, const std::vector<std::string>& allowed) const {
    std::map<std::string, int> seen;
    for (auto it = map.node.begin(); it != map.node.end(); ++it) {
      const int line = line_of(it->first, map.line);
      if (!it->first.IsScalar())
        fail({it->first, map.path, line}, "expected a plain key, got " + kind_of(it->first));
      const std::string key = it->first.Scalar();
      const Field f{it->second, child_path(map.path, key), line};
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        fail(f, "unknown key " + quote(key) + "; expected one of " + join(allowed));
      if (!seen.emplace(key, line).second)
        fail(f, "duplicate key " + quote(key) + " (first given on line " +
                    std::to_string(seen[key]) + ")");
    }
  }

  /// The value of `key` in a mapping whose keys check_keys has accepted.
  std::optional<Field> member(const Field& map, const std::string& key) const {
    for (auto it = map.node.begin(); it != map.node.end(); ++it)
      if (it->first.Scalar() == key)
        return Field{it->second, child_path(map.path, key), line_of(it->first, map.line)};
    return std::nullopt;
  }

  Field required(const Field& map, const std::string& key) const {
    if (auto f = member(map, key)) return *f;
    fail({map.node, child_path(map.path, key), map.line}, "missing required key " + quote(key));
  }

  /// The items of a list of `min`..`max` items; `expected` describes the list in messages.
  std::vector<Field> list(const Field& f, const std::string& expected, std::size_t min,
                          std::size_t max) const {
    if (!f.node.IsSequence()) fail(f, "expected " + expected + ", got " + kind_of(f.node));
    if (f.node.size() < min || f.node.size() > max)
      fail(f, "expected " + expected + ", got a list of " + std::to_string(f.node.size()) +
                  " item(s)");
    std::vector<Field> items;
    for (std::size_t i = 0; i < f.node.size(); ++i)
      items.push_back(
          {f.node[i], f.path + "[" + std::to_string(i + 1) + "]", line_of(f.node[i], f.line)});
    return items;
  }

  std::string scalar(const Field& f, const std::string& expected) const {
    if (!f.node.IsScalar()) fail(f, "expected " + expected + ", got " + kind_of(f.node));
    return f.node.Scalar();
  }

  std::string name(const Field& f) const {
    const std::string text = scalar(f, "a name");
    if (!is_valid_name(text))
      fail(f, quote(text) +
                  " is not a valid name: expected [A-Za-z_][A-Za-z0-9_]*, at most 64 "
                  "characters, without '__', not '_' followed by a capital, and not a "
                  "C++ keyword, a macro of the headers generated code includes (errno, "
                  "M_PI, EIGEN_...) or a name the generated code uses (q, p, out, t0, "
                  "s1, c12, Params, Eigen, ...)");
    return text;
  }

  /// The description on one line: it may end up in comments of generated code, so the
  /// characters that could end a comment (newline, backslash, `*/`) are kept out.
  std::string description(const Field& f) const {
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

  Convention convention(const Field& f) const {
    const std::string text = scalar(f, "standard or modified");
    if (text == "standard") return Convention::standard;
    if (text == "modified") return Convention::modified;
    fail(f, "unknown convention " + quote(text) + "; expected standard or modified");
  }

  /// `angles: radians` (the default) or `degrees`: the unit of alpha, theta and revolute limits.
  bool angle_unit(const Field& f) const {
    const std::string text = scalar(f, "radians or degrees");
    if (text != "radians" && text != "degrees")
      fail(f, "unknown angle unit " + quote(text) + "; expected radians or degrees");
    return text == "degrees";
  }

  /// A twist or offset: in degrees when the file says so, else in radians, where a value beyond
  /// 2 pi in magnitude is most likely in degrees.
  Expr angle(const Field& f) {
    const Expr e = expression(f);
    if (degrees_) return Expr::from_degrees(e);
    const double value = e.evaluate(values_);
    if (std::abs(value) > 2 * M_PI)
      warn(f.path + " (line " + std::to_string(f.line) + ") is " + number_text(value) +
           " rad, more than 2 pi in magnitude: did you mean degrees? (set angles: degrees)");
    return e;
  }

  JointType joint(const Field& f) const {
    const std::string text = scalar(f, "revolute, prismatic or fixed");
    if (text == "revolute") return JointType::revolute;
    if (text == "prismatic") return JointType::prismatic;
    if (text == "fixed") return JointType::fixed;
    fail(f, "unknown joint type " + quote(text) + "; expected one of revolute, prismatic, fixed");
  }

  bool boolean(const Field& f) const {
    const std::string text = scalar(f, "true or false");
    if (text != "true" && text != "false") fail(f, "expected true or false, got " + quote(text));
    return text == "true";
  }

  /// Parses a scalar as an expression; references to parameters are not checked yet.
  Expr parse_field(const Field& f) const {
    const std::string text = scalar(f, "a number or an expression such as pi/2 or l1/2");
    if (is_yaml_non_finite(text))
      fail(f, "non-finite number " + quote(text) + "; expected a finite number");
    try {
      return parse_expr(text);
    } catch (const ExprError& e) {
      fail(f, (e.too_large ? "expression " + quote(text) + " is too large: "
                           : "malformed expression " + quote(text) + ": ") +
                  e.what() + " at column " + std::to_string(e.column));
    }
  }

  /// Value with the parameters' default values, which must be finite.
  double finite_value(const Field& f, const Expr& e) const {
    const double value = e.evaluate(values_);
    if (!std::isfinite(value))
      fail(f, quote(f.node.Scalar()) + " evaluates to " + number_text(value) +
                  " with the parameters' default values; expected a finite number");
    return value;
  }

  /// An expression over the declared parameters, e.g. `m1*l1^2/12`.
  Expr expression(const Field& f) {
    const Expr e = parse_field(f);
    std::vector<std::string> names;
    e.collect_parameters(names);
    for (const std::string& n : names)
      if (values_.count(n) == 0)
        fail(f, "unknown parameter " + quote(n) + " in " + quote(f.node.Scalar()) +
                    (declared_.empty() ? "; the file declares no parameters"
                                       : "; declared parameters: " + join(declared_)));
    finite_value(f, e);
    used_.insert(names.begin(), names.end());
    field_lines_[f.path] = f.line;
    return e;
  }

  /// A value fixed when the file is read (a parameter's value, a joint limit): numbers,
  /// pi and functions, but no parameter.
  double constant(const Field& f) const {
    const Expr e = parse_field(f);
    std::vector<std::string> names;
    e.collect_parameters(names);
    if (!names.empty())
      fail(f, "expected a constant, found the name " + quote(names.front()) +
                  "; parameters cannot be used here");
    return finite_value(f, e);
  }

  std::array<Expr, 3> vector3(const Field& f) {
    const std::vector<Field> items = list(f, "a list of 3 values [x, y, z]", 3, 3);
    return {expression(items[0]), expression(items[1]), expression(items[2])};
  }

  /// Task rows (docs/methods.md §3): the end point's position x, y, z (rows 0-2 of the geometric
  /// Jacobian) and its angular velocity wx, wy, wz (rows 3-5), a subset in that order.
  std::vector<int> task(const Field& f) const {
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

  std::vector<Parameter> parameters(const Field& f) {
    if (!f.node.IsMap())
      fail(f, "expected a mapping of parameter names to numbers, got " + kind_of(f.node));
    if (f.node.size() > max_parameters)
      fail(f, "more than " + std::to_string(max_parameters) + " parameters");
    std::vector<Parameter> out;
    for (auto it = f.node.begin(); it != f.node.end(); ++it) {
      const int line = line_of(it->first, f.line);
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
      const Field key_field{it->first, child_path(f.path, key), line};
      const std::string param = name(key_field);
      if (values_.count(param)) fail(key_field, "duplicate parameter " + quote(param));
      const double value = constant({it->second, key_field.path, line});
      values_[param] = value;
      declared_.push_back(param);
      out.push_back({param, value, value});
    }
    return out;
  }

  std::vector<Link> links(const Field& f) {
    if (f.node.IsSequence() && f.node.size() > max_links)
      fail(f, "a list of " + std::to_string(f.node.size()) + " DH rows; dhgen takes at most " +
                  std::to_string(max_links) +
                  ", because the size of its kernels, and the time to generate and compile them, "
                  "grow as the square of the number of joints (24 joints: kernels of up to about "
                  "90,000 operations)");
    const std::vector<Field> rows =
        list(f, "a list of 1 to " + std::to_string(max_links) + " DH rows", 1, max_links);
    std::vector<Link> out;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      out.push_back(link(rows[i], i + 1));
      for (std::size_t j = 0; j < i; ++j)
        if (out[j].name == out[i].name)
          fail(rows[i], "duplicate link name " + quote(out[i].name) + " (also links[" +
                            std::to_string(j + 1) + "], line " + std::to_string(out[j].line) + ")");
    }
    return out;
  }

  Link link(const Field& f, std::size_t number) {
    if (!f.node.IsMap())
      fail(f, "expected a mapping (joint, a, alpha, d, theta, ...), got " + kind_of(f.node));
    check_keys(f, link_keys);
    Link l;
    l.line = f.line;
    const auto name_field = member(f, "name");
    l.name = name_field ? name(*name_field) : "link" + std::to_string(number);
    l.joint = joint(required(f, "joint"));
    l.a = expression(required(f, "a"));
    l.alpha = angle(required(f, "alpha"));
    l.d = expression(required(f, "d"));
    l.theta = angle(required(f, "theta"));
    // Mass, centre of mass and inertia are required on every row (a massless row says so
    // with mass: 0): a forgotten line must not load as a massless link.
    const Field mass = required(f, "mass"), com = required(f, "com"), in = required(f, "inertia");
    l.mass = expression(mass);
    l.com = vector3(com);
    l.inertia = inertia(in);
    if (const auto lim = member(f, "limits")) limits(*lim, l);
    actuation(f, l);
    return l;
  }

  /// Jm, G, B and Tc of a joint row; a fixed row has no motor.
  void actuation(const Field& f, Link& l) {
    for (const char* key : {"Jm", "G", "B", "Tc"}) {
      const auto field = member(f, key);
      if (!field) continue;
      if (l.joint == JointType::fixed) fail(*field, "a fixed row has no joint to actuate");
      if (std::string(key) == "Tc") {
        const std::vector<Field> items = list(*field, "[Tc+, Tc-] (for qd > 0 and qd < 0)", 2, 2);
        l.Tc = {expression(items[0]), expression(items[1])};
        field_lines_[field->path] = field->line;
      } else {
        (key[0] == 'J' ? l.Jm : key[0] == 'G' ? l.G : l.B) = expression(*field);
      }
    }
  }

  /// `coulomb: sign` (the default) or `coulomb: tanh` with `coulomb_velocity: v` (> 0).
  void coulomb(const Field& root, Model& model) const {
    const auto kind = member(root, "coulomb");
    const auto velocity = member(root, "coulomb_velocity");
    const std::string text = kind ? scalar(*kind, "sign or tanh") : "sign";
    if (text != "sign" && text != "tanh")
      fail(*kind, "unknown Coulomb model " + quote(text) + "; expected sign or tanh");
    model.coulomb = text == "sign" ? Coulomb::sign : Coulomb::tanh;
    if (model.coulomb == Coulomb::sign) {
      if (velocity) fail(*velocity, "coulomb_velocity is the scale of coulomb: tanh only");
      return;
    }
    if (!velocity)
      fail(*kind, "coulomb: tanh needs coulomb_velocity, the velocity scale v of tanh(qd / v)");
    model.coulomb_velocity = constant(*velocity);
    if (!(model.coulomb_velocity > 0))
      fail(*velocity, "expected a velocity scale > 0, got " + number_text(model.coulomb_velocity));
  }

  std::array<Expr, 6> inertia(const Field& f) {
    const std::string expected = "[Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]";
    const std::vector<Field> items = list(f, expected, 3, 6);
    if (items.size() != 3 && items.size() != 6)
      fail(f,
           "expected " + expected + ", got a list of " + std::to_string(items.size()) + " items");
    std::array<Expr, 6> out;
    for (std::size_t i = 0; i < items.size(); ++i) out[i] = expression(items[i]);
    field_lines_[f.path] = f.line;
    return out;
  }

  void limits(const Field& f, Link& l) const {
    if (l.joint == JointType::fixed) fail(f, "a fixed row has no joint variable to limit");
    const std::vector<Field> items = list(f, "[min, max]", 2, 2);
    const double unit = degrees_ && l.joint == JointType::revolute ? M_PI / 180 : 1;
    l.q_min = unit * constant(items[0]);
    l.q_max = unit * constant(items[1]);
    if (!(*l.q_min < *l.q_max))
      fail(f, "expected min < max, got [" + number_text(*l.q_min) + ", " + number_text(*l.q_max) +
                  "]");
  }

  void warn_unused_parameters(const Model& model) const {
    for (const Parameter& p : model.parameters)
      if (used_.count(p.name) == 0) warn("parameter " + quote(p.name) + " is never used");
  }

  std::string source_;
  std::vector<std::string>* warnings_;
  bool degrees_ = false;                  // angles: degrees
  std::map<std::string, double> values_;  // parameter defaults, for evaluation
  std::vector<std::string> declared_;     // parameter names in file order, for messages
  std::set<std::string> used_;
  std::map<std::string, int> field_lines_;
};

}  // namespace

Model load_model_text(const std::string& text, const std::string& source,
                      std::vector<std::string>* warnings) {
  if (text.size() > max_file_bytes) throw_too_large(source);
  return Loader(source, warnings).load(text);
}

Model with_parameters(Model model, const std::vector<std::pair<std::string, double>>& values) {
  if (values.empty()) return model;
  std::map<std::string, double> env;
  std::string changed, names;
  for (const Parameter& p : model.parameters) names += (names.empty() ? "" : ", ") + p.name;
  for (const auto& [name, value] : values) {
    const auto p = std::find_if(model.parameters.begin(), model.parameters.end(),
                                [&n = name](const Parameter& q) { return q.name == n; });
    if (p == model.parameters.end())
      throw std::invalid_argument("unknown parameter " + quote(name) + "; " + model.name + " has " +
                                  (names.empty() ? std::string("no named parameters") : names));
    if (!std::isfinite(value) || std::fpclassify(value) == FP_SUBNORMAL ||
        std::abs(value) > kMaxConstant)
      throw std::invalid_argument(
          "parameter " + quote(name) + " = " + number_text(value) + ": expected a finite number, " +
          "not subnormal (below 2.2e-308), at most 1e15 in magnitude (as constants of a model " +
          "file are)");
    p->value = value;
    changed += (changed.empty() ? "" : ", ") + name + " = " + number_text(value);
  }
  for (const Parameter& p : model.parameters) env[p.name] = p.value;
  try {
    const auto finite = [&](const std::string& path, const Expr& e) {
      const double v = e.evaluate(env);
      if (!std::isfinite(v))
        throw ModelError(
            model.source, model.lines.count(path) ? model.lines.at(path) : 0, path,
            quote(e.str()) + " evaluates to " + number_text(v) + "; expected a finite number");
    };
    for_each_value(model, finite);
    check_physics(model, nullptr);
  } catch (const ModelError& e) {
    throw ModelError(e.file, e.line, e.field, e.message + " (with " + changed + ")");
  }
  return model;
}

Model load_model(const std::string& path, std::vector<std::string>* warnings) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, 0, "", "cannot read file");
  std::string bytes;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    bytes.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > max_file_bytes) throw_too_large(path);
  }
  if (in.bad()) throw ModelError(path, 0, "", "cannot read file");
  return load_model_text(bytes, path, warnings);
}

std::string quote_for_message(const std::string& text) { return quote(text); }

}  // namespace dhgen
