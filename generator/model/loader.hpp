// The model loader's parts (internal to generator/model/): a YAML document checked as a model
// file, value by value, collecting every problem of the file before it fails (docs/guide.md,
// Model files). model_loader.cpp reads the document's structure (top level, rows),
// loader_values.cpp the values, yaml_document.cpp the YAML itself (syntax, tags, keys, lists)
// and model_physics.cpp checks masses and inertias.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "model.hpp"
#include "text.hpp"

namespace dhgen {
namespace loader {
using dhgen::join;

std::string quote(const std::string& text);
std::string number_text(double value);
/// "a mapping", "a list", "the scalar '…'" or "nothing", for "expected …, got …" messages.
std::string kind_of(const YAML::Node& node);

/// Masses >= 0, inertias of rigid bodies, actuation that takes no energy (model_physics.cpp),
/// at Parameter::value, for every row but those in `skip` (rows with problems of their own,
/// 0-based). Each problem goes to `problem(path, message)`; warnings (accepted nonphysical
/// inertias) to `warnings`. `listed` holds the rows whose inertia the file gives as a 6-list,
/// whose order a failure may well be about (a hint then says so).
void check_physics(const Model& model, const std::set<std::size_t>& skip,
                   const std::set<std::size_t>& listed,
                   const std::function<void(const std::string&, const std::string&)>& problem,
                   std::vector<std::string>* warnings);

/// A value in the document with the field path and line that messages report. Values found
/// in a mapping are located at their key: a null value's own mark points past it.
struct Field {
  YAML::Node node;
  std::string path;
  int line;
};

/// Thrown by Loader::fail after recording its problem: the value at hand is abandoned and the
/// loader goes on with the next one (Loader::attempt).
struct Abandoned {};

class Loader {
 public:
  /// `by_line`: the text is a file's, its problems located by line and field path; false for
  /// data (Arm.from_dict's JSON text), whose lines would mean nothing to its writer: every
  /// problem and warning is then located by field path alone, and the Model has no lines.
  Loader(const std::string& source, std::vector<std::string>* warnings, bool by_line = true)
      : source_(source), warnings_(warnings), by_line_(by_line) {}
  /// The validated model, or a ModelError with every problem found.
  Model load(const std::string& text);

 private:
  // model_loader.cpp: the document's structure.
  void top_level(const Field& root, Model& model);
  void units(const Field& f);
  std::vector<Link> links(const Field& f);
  Link link(const Field& f, std::size_t number);
  void geometry(const Field& f, Link& l);
  void mass_properties(const Field& f, Link& l);
  void actuation(const Field& f, Link& l);
  void coulomb(const Field& root, Model& model);
  std::array<Expr, 6> inertia(const Field& f);
  std::array<Expr, 6> inertia_map(const Field& f);
  void limits(const Field& f, Link& l);
  void warn_unused_parameters(const Model& model) const;
  void warn_millimetres(const Model& model) const;
  void physics(const Model& model);

  // loader_values.cpp: one value each.
  std::string scalar(const Field& f, const std::string& expected) const;
  std::string name(const Field& f) const;
  std::string description(const Field& f) const;
  Convention convention(const Field& f) const;
  bool angle_unit(const Field& f) const;
  Expr angle(const Field& f);
  Expr length(const Field& f);
  JointType joint(const Field& f) const;
  bool boolean(const Field& f) const;
  Expr parse_field(const Field& f, const std::string& text) const;
  double finite_value(const Field& f, const Expr& e) const;
  Expr expression(const Field& f);
  Expr expression(const Field& f, const std::string& text);
  double constant(const Field& f) const;
  std::array<Expr, 3> vector3(const Field& f, bool lengths);
  std::vector<int> task(const Field& f);
  std::vector<Parameter> parameters(const Field& f);
  void joint_variable_hint(const Field& f, const std::string& text) const;

  // yaml_document.cpp: the YAML document.
  YAML::Node parse_yaml(const std::string& text) const;
  void check_tags(const Field& f) const;
  void check_tags(const Field& f, std::size_t& budget, int depth) const;
  void check_keys(const Field& map, const std::vector<std::string>& allowed);
  std::optional<Field> member(const Field& map, const std::string& key) const;
  std::optional<Field> required(const Field& map, const std::string& key);
  std::vector<Field> list(const Field& f, const std::string& expected, std::size_t min,
                          std::size_t max) const;

 public:
  static std::string child_path(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }
  /// The 1-based line of `node` (else `fallback`); 0, no line, for data.
  int line_of(const YAML::Node& node, int fallback) const {
    if (!by_line_) return 0;
    return node.Mark().line >= 0 ? node.Mark().line + 1 : fallback;
  }

 private:
  /// Records a problem of `f` and abandons the value at hand.
  [[noreturn]] void fail(const Field& f, const std::string& message) const;
  /// Records a problem without abandoning anything.
  void problem(int line, const std::string& field, const std::string& message) const;
  void warn(const std::string& message) const {
    if (warnings_) warnings_->push_back(source_ + ": " + message);
  }
  /// Runs `read`; a problem it finds abandons only it. False when it found one.
  template <class Read>
  bool attempt(const Read& read) {
    try {
      read();
      return true;
    } catch (const Abandoned&) {
      return false;
    }
  }

  std::string source_;
  std::vector<std::string>* warnings_;
  bool by_line_;
  mutable std::vector<ModelProblem> problems_;
  bool degrees_ = false;                  // angles: degrees (or units: deg)
  bool millimetres_ = false;              // units: mm
  std::map<std::string, double> values_;  // parameter defaults, for evaluation
  std::set<std::string> broken_;          // parameters whose declaration has a problem
  std::vector<std::string> declared_;     // parameter names in file order, for messages
  std::set<std::string> used_;
  std::map<std::string, int> field_lines_;
  std::set<std::size_t> bad_rows_;     // rows (0-based) with a problem
  std::set<std::size_t> listed_rows_;  // rows whose inertia is a 6-list
  std::size_t row_ = 0;                // the row being read (0-based)
};

}  // namespace loader
}  // namespace dhgen
