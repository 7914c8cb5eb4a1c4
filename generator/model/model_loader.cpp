// Model files: YAML text to a validated Model (docs/design.md, Untrusted input).
//
// A model file is untrusted input, so everything is checked here, at the boundary, before
// any of it can reach a generated source: the keys (unknown and duplicate keys are errors),
// the shape of every value, every expression (parsed by parse_expr, evaluated with the
// parameters' default values, finite), the names (identifiers, unique) and the physics
// (non-negative masses, inertias that a rigid body can have). Each problem names the file,
// the line and the field path, e.g. `links[2].inertia`; list indices in field paths are
// 1-based, like DH row numbers. Data that is no file (load_model_data: Arm.from_dict's) has no
// lines: its problems and warnings name the field path alone. The loader reads on past a problem
// and reports every one of the file in one ModelError; the Model is returned only when there is
// none.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "loader.hpp"
#include "sha256.hpp"
#include "text.hpp"

namespace dhgen {
namespace loader {
namespace {

constexpr std::size_t max_file_bytes = 1 << 20;
// The generated code grows as n^2 (the Coriolis matrix, the derivatives of tau, the
// regressor) and so do generating and compiling it: docs/benchmarks.md (Scaling) measures a
// 24-joint arm at a few seconds to generate, into kernels of up to ~90,000 operations (the
// derivatives of tau). Longer chains would still complete, but slowly and into ever larger
// kernels, and every arm in use has far fewer joints. The one joint cap (model.hpp).
constexpr std::size_t max_links = max_joints;
// A file with more problems than this is reported by its first ones.
constexpr std::size_t max_problems = 40;

const std::vector<std::string> top_level_keys = {"name",       "description",
                                                 "convention", "angles",
                                                 "units",      "gravity",
                                                 "task",       "parameters",
                                                 "links",      "allow_nonphysical_inertia",
                                                 "coulomb",    "coulomb_velocity"};
const std::vector<std::string> link_keys = {"name",  "joint", "a",   "alpha",   "d",
                                            "theta", "mass",  "com", "inertia", "limits",
                                            "Jm",    "G",     "B",   "Tc"};
const std::vector<std::string> inertia_keys = {"xx", "yy", "zz", "xy", "xz", "yz"};

/// Thrown when a file has max_problems problems: the rest are not looked for.
struct TooManyProblems {};

[[noreturn]] void throw_too_large(const std::string& source) {
  throw ModelError(source, 0, "", "file is larger than 1 MiB; a model file is a few kilobytes");
}

}  // namespace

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

// The loader's numbers in messages: the one formatter (text.hpp), printf's %g.
std::string number_text(double value) { return significant(value); }

void Loader::problem(int line, const std::string& field, const std::string& message) const {
  problems_.push_back({line, field, message});
  if (problems_.size() >= max_problems) throw TooManyProblems{};
}

void Loader::fail(const Field& f, const std::string& message) const {
  problem(f.line, f.path, message);
  throw Abandoned{};
}

Model Loader::load(const std::string& text) {
  Model model;
  try {
    attempt([&] {
      const Field root{parse_yaml(text), "", by_line_ ? 1 : 0};
      check_tags(root);
      if (!root.node.IsMap())
        fail(root,
             "expected a mapping of model keys (name, gravity, links, ...) at the top "
             "level, got " +
                 kind_of(root.node));
      model.source = source_;
      model.sha256 = sha256_hex(text);
      top_level(root, model);
    });
  } catch (const TooManyProblems&) {
    problems_.push_back(
        {problems_.back().line, "",
         "more problems may follow; the first " + std::to_string(max_problems) + " are listed"});
  }
  if (!problems_.empty()) {
    std::stable_sort(problems_.begin(), problems_.end(),
                     [](const ModelProblem& a, const ModelProblem& b) { return a.line < b.line; });
    throw ModelError(source_, problems_);
  }
  return model;
}

/// Every top-level key; the rows last, since their values use the parameters and units.
void Loader::top_level(const Field& root, Model& model) {
  check_keys(root, top_level_keys);
  if (const auto f = required(root, "name")) attempt([&] { model.name = name(*f); });
  if (const auto f = member(root, "description"))
    attempt([&] { model.description = description(*f); });
  if (const auto f = member(root, "convention"))
    attempt([&] { model.convention = convention(*f); });
  if (const auto f = member(root, "angles")) attempt([&] { degrees_ = angle_unit(*f); });
  if (const auto f = member(root, "units")) attempt([&] { units(*f); });
  if (const auto f = member(root, "parameters"))
    attempt([&] { model.parameters = parameters(*f); });
  model.gravity = {Expr::number("0"), Expr::number("0"), Expr::number("-9.81")};
  if (const auto f = member(root, "gravity"))
    attempt([&] { model.gravity = vector3(*f, false); });
  else
    warn("no gravity given: (0, 0, -9.81) m/s^2, along -z of the base frame");
  model.task = {0, 1, 2};
  if (const auto f = member(root, "task")) attempt([&] { model.task = task(*f); });
  if (const auto allow = member(root, "allow_nonphysical_inertia"))
    attempt([&] {
      model.allow_nonphysical_inertia = boolean(*allow);
      field_lines_[allow->path] = allow->line;
    });
  attempt([&] { coulomb(root, model); });
  const auto links_field = required(root, "links");
  if (!links_field) return;
  if (!attempt([&] { model.links = links(*links_field); })) return;
  if (bad_rows_.empty() && model.dof() == 0)
    problem(links_field->line, links_field->path,
            "the model has no joint: every row is fixed; expected at least one "
            "revolute or prismatic row");
  if (by_line_) model.lines = field_lines_;  // data has none (load_model_data)
  physics(model);
  warn_unused_parameters(model);
  if (!millimetres_) warn_millimetres(model);
}

/// `units: mm` (lengths in millimetres), `units: deg` (angles in degrees), or both as a list;
/// `m` and `rad` are the defaults. Masses stay kg, inertias kg m^2 and gravity m/s^2.
void Loader::units(const Field& f) {
  const std::vector<Field> items =
      f.node.IsSequence() ? list(f, "[a length unit, an angle unit]", 1, 2) : std::vector{f};
  std::string length, angle;  // the list's length unit and angle unit, once each
  for (const Field& item : items) {
    const std::string unit = scalar(item, "mm, m, deg or rad");
    const bool is_length = unit == "mm" || unit == "m";
    std::string& seen = is_length ? length : angle;
    if ((is_length || unit == "deg" || unit == "rad") && !seen.empty())
      fail(item, "a second " + std::string(is_length ? "length" : "angle") + " unit (" +
                     quote(unit) + " after " + quote(seen) +
                     "); give one length unit and one angle unit, e.g. [mm, deg]");
    seen = unit;
    if (is_length)
      millimetres_ = unit == "mm";
    else if (unit == "deg" || unit == "rad")
      degrees_ = degrees_ || unit == "deg";
    else
      fail(item, "unknown unit " + quote(unit) +
                     "; expected mm or m (lengths), deg or rad (angles); masses are in kg, "
                     "inertias in kg m^2");
  }
}

std::vector<Link> Loader::links(const Field& f) {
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
    const std::size_t before = problems_.size();
    row_ = i;
    out.push_back(Link{});
    attempt([&] { out[i] = link(rows[i], i + 1); });
    if (problems_.size() != before) bad_rows_.insert(i);
    for (std::size_t j = 0; j < i; ++j)
      if (!out[i].name.empty() && out[j].name == out[i].name)
        problem(rows[i].line, rows[i].path,
                "duplicate link name " + quote(out[i].name) + " (also links[" +
                    std::to_string(j + 1) + "]" +
                    (out[j].line > 0 ? ", line " + std::to_string(out[j].line) : "") + ")");
  }
  return out;
}

/// A row: its joint and DH values (a, alpha, d, theta default to 0), its body (massless
/// without `mass`), limits and actuation. Each value's problem is reported on its own.
Link Loader::link(const Field& f, std::size_t number) {
  if (!f.node.IsMap())
    fail(f, "expected a mapping (joint, a, alpha, d, theta, ...), got " + kind_of(f.node));
  check_keys(f, link_keys);
  Link l;
  l.line = f.line;
  l.name = "link" + std::to_string(number);
  if (const auto name_field = member(f, "name")) attempt([&] { l.name = name(*name_field); });
  if (const auto joint_field = required(f, "joint"))
    attempt([&] { l.joint = joint(*joint_field); });
  geometry(f, l);
  mass_properties(f, l);
  if (const auto lim = member(f, "limits")) attempt([&] { limits(*lim, l); });
  actuation(f, l);
  return l;
}

void Loader::geometry(const Field& f, Link& l) {
  const struct {
    const char* key;
    Expr* value;
    bool is_angle;
  } values[] = {
      {"a", &l.a, false}, {"alpha", &l.alpha, true}, {"d", &l.d, false}, {"theta", &l.theta, true}};
  for (const auto& v : values)
    if (const auto field = member(f, v.key))
      attempt([&] { *v.value = v.is_angle ? angle(*field) : length(*field); });
}

/// Mass, centre of mass and inertia. A row without `mass` is massless; one that gives a centre
/// of mass or an inertia without a mass has most likely lost its mass line, and one with a mass
/// but no centre of mass or inertia a line of those: both are errors.
void Loader::mass_properties(const Field& f, Link& l) {
  const auto mass = member(f, "mass"), com = member(f, "com"), in = member(f, "inertia");
  if (!mass) {
    for (const auto& given : {com, in})
      if (given)
        problem(given->line, given->path,
                "a row with a centre of mass or an inertia needs its mass (a row without mass, "
                "com and inertia is massless)");
    return;
  }
  attempt([&] { l.mass = expression(*mass); });
  for (const auto& [given, key] : {std::pair{com, "com"}, {in, "inertia"}})
    if (!given)
      problem(f.line, child_path(f.path, key),
              std::string("missing required key '") + key +
                  "': a row with a mass needs its centre of mass and its inertia (a point mass at "
                  "the origin says com: [0, 0, 0] and inertia: [0, 0, 0])");
  if (com) attempt([&] { l.com = vector3(*com, true); });
  if (in) attempt([&] { l.inertia = inertia(*in); });
}

/// Jm, G, B and Tc of a joint row; a fixed row has no motor.
void Loader::actuation(const Field& f, Link& l) {
  for (const char* key : {"Jm", "G", "B", "Tc"}) {
    const auto field = member(f, key);
    if (!field) continue;
    attempt([&] {
      if (l.joint == JointType::fixed) fail(*field, "a fixed row has no joint to actuate");
      if (std::string(key) == "Tc") {
        const std::vector<Field> items = list(*field, "[Tc+, Tc-] (for qd > 0 and qd < 0)", 2, 2);
        l.Tc = {expression(items[0]), expression(items[1])};
        field_lines_[field->path] = field->line;
      } else {
        (key[0] == 'J' ? l.Jm : key[0] == 'G' ? l.G : l.B) = expression(*field);
      }
    });
  }
}

/// `coulomb: sign` (the default) or `coulomb: tanh` with `coulomb_velocity: v` (> 0).
void Loader::coulomb(const Field& root, Model& model) {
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

/// [Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or {xx, yy, zz, xy, xz, yz}, in kg m^2.
std::array<Expr, 6> Loader::inertia(const Field& f) {
  if (f.node.IsMap()) return inertia_map(f);
  const std::string expected =
      "[Ixx, Iyy, Izz], [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] or {xx: , yy: , zz: , xy: , xz: , yz: }";
  const std::vector<Field> items = list(f, expected, 3, 6);
  if (items.size() != 3 && items.size() != 6)
    fail(f, "expected " + expected + ", got a list of " + std::to_string(items.size()) + " items");
  std::array<Expr, 6> out;
  bool complete = true;
  for (std::size_t i = 0; i < items.size(); ++i)
    complete &= attempt([&] { out[i] = expression(items[i]); });
  if (!complete) throw Abandoned{};
  field_lines_[f.path] = f.line;
  if (items.size() == 6) listed_rows_.insert(row_);
  return out;
}

/// {xx, yy, zz} and, optionally, the products xy, xz, yz (0 when omitted).
std::array<Expr, 6> Loader::inertia_map(const Field& f) {
  const std::size_t before = problems_.size();
  check_keys(f, inertia_keys);
  std::array<Expr, 6> out;
  const int slot[6] = {0, 1, 2, 3, 5, 4};  // Link::inertia holds Ixy, Iyz, Ixz
  for (std::size_t k = 0; k < inertia_keys.size(); ++k) {
    const auto item = k < 3 ? required(f, inertia_keys[k]) : member(f, inertia_keys[k]);
    if (!item) continue;
    attempt([&] { out[slot[k]] = expression(*item); });
    field_lines_[f.path + "[" + std::to_string(slot[k] + 1) + "]"] = item->line;
  }
  if (problems_.size() != before) throw Abandoned{};
  field_lines_[f.path] = f.line;
  return out;
}

void Loader::limits(const Field& f, Link& l) {
  if (l.joint == JointType::fixed) fail(f, "a fixed row has no joint variable to limit");
  const std::vector<Field> items = list(f, "[min, max]", 2, 2);
  const double unit =
      l.joint == JointType::revolute ? (degrees_ ? M_PI / 180 : 1) : (millimetres_ ? 1e-3 : 1);
  l.q_min = unit * constant(items[0]);
  l.q_max = unit * constant(items[1]);
  if (!(*l.q_min < *l.q_max))
    fail(f,
         "expected min < max, got [" + number_text(*l.q_min) + ", " + number_text(*l.q_max) + "]");
}

/// The physics of every row that has no problem of its own.
void Loader::physics(const Model& model) {
  check_physics(
      model, bad_rows_, listed_rows_,
      [&](const std::string& path, const std::string& message) {
        const auto line = model.lines.find(path);
        problem(line == model.lines.end() ? 0 : line->second, path, message);
      },
      warnings_);
}

void Loader::warn_unused_parameters(const Model& model) const {
  for (const Parameter& p : model.parameters)
    if (used_.count(p.name) == 0) warn("parameter " + quote(p.name) + " is never used");
}

/// A length of 10 m or more in an arm whose other lengths are below 1 m, or an arm whose every
/// length is 10 m or more: most likely millimetres, as an angle beyond 2 pi is most likely in
/// degrees.
void Loader::warn_millimetres(const Model& model) const {
  const NumericModel numeric = evaluate_model(model);
  std::vector<std::pair<std::string, double>> lengths;
  for (std::size_t i = 0; i < numeric.links.size(); ++i) {
    const std::string row = "links[" + std::to_string(i + 1) + "].";
    for (const auto& [key, value] : {std::pair{"a", numeric.links[i].a}, {"d", numeric.links[i].d}})
      if (value != 0) lengths.push_back({row + key, std::abs(value)});
  }
  const auto big = [](const auto& l) { return l.second >= 10; };
  const auto n_big = std::count_if(lengths.begin(), lengths.end(), big);
  if (n_big == 0) return;
  const auto line = [&](const std::string& path) {
    return line_note(model.lines.count(path) ? model.lines.at(path) : 0);
  };
  if (static_cast<std::size_t>(n_big) == lengths.size()) {
    warn("every length of the arm is 10 m or more: did you mean millimetres? (set units: mm)");
    return;
  }
  if (std::any_of(lengths.begin(), lengths.end(),
                  [](const auto& l) { return l.second >= 1 && l.second < 10; }))
    return;
  for (const auto& l : lengths)
    if (big(l))
      warn(l.first + line(l.first) + " is " + number_text(l.second) +
           " m while the arm's other lengths are below 1 m: did you mean millimetres? (set "
           "units: mm)");
}

}  // namespace loader

std::string quote_for_message(const std::string& text) { return loader::quote(text); }

Model load_model_text(const std::string& text, const std::string& source,
                      std::vector<std::string>* warnings) {
  if (text.size() > loader::max_file_bytes) loader::throw_too_large(source);
  return loader::Loader(source, warnings).load(text);
}

Model load_model_data(const std::string& text, const std::string& source,
                      std::vector<std::string>* warnings) {
  if (text.size() > loader::max_file_bytes) loader::throw_too_large(source);
  return loader::Loader(source, warnings, false).load(text);
}

std::string line_note(int line) { return line > 0 ? " (line " + std::to_string(line) + ")" : ""; }

Model load_model(const std::string& path, std::vector<std::string>* warnings) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path, 0, "", "cannot read file");
  std::string bytes;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    bytes.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > loader::max_file_bytes) loader::throw_too_large(path);
  }
  if (in.bad()) throw ModelError(path, 0, "", "cannot read file");
  return load_model_text(bytes, path, warnings);
}

}  // namespace dhgen
