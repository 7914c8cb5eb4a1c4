// A Model written back as a model file (docs/guide.md, Model files): the text that load_model
// reads into the same Model, value for value (`arm.to_yaml()` of the Python module).
//
// Every value is written as its expression's text (Expr::str), in metres and radians (a file's
// `units: mm` or `angles: degrees` are already folded into the expressions), the parameters
// at the values in use (Parameter::value) and the limits, which the Model holds as numbers,
// in the shortest text that reads back to the same double.
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>

#include "model.hpp"
#include "text.hpp"

namespace dhgen {
namespace {

/// A value as model-file text: the shortest that reads back, zero without a sign.
std::string value_text(double x) { return round_trip(x + 0.0); }

bool is_zero(const Expr& e) { return e.is_number() && std::strtod(e.text().c_str(), nullptr) == 0; }

void expressions(YAML::Emitter& out, const Expr* values, int count) {
  out << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < count; ++i) out << values[i].str();
  out << YAML::EndSeq;
}

/// A row's body: nothing for a massless row without centre of mass or inertia.
void body(YAML::Emitter& out, const Link& l) {
  bool massless = is_zero(l.mass);
  for (const Expr& e : l.com) massless = massless && is_zero(e);
  for (const Expr& e : l.inertia) massless = massless && is_zero(e);
  if (massless) return;
  out << YAML::Key << "mass" << YAML::Value << l.mass.str();
  out << YAML::Key << "com" << YAML::Value;
  expressions(out, l.com.data(), 3);
  // Link::inertia holds Ixx Iyy Izz Ixy Iyz Ixz; the mapping names each.
  const char* keys[6] = {"xx", "yy", "zz", "xy", "yz", "xz"};
  out << YAML::Key << "inertia" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (int k = 0; k < 6; ++k) out << YAML::Key << keys[k] << YAML::Value << l.inertia[k].str();
  out << YAML::EndMap;
}

void row(YAML::Emitter& out, const Link& l) {
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << l.name;
  out << YAML::Key << "joint" << YAML::Value << to_string(l.joint);
  out << YAML::Key << "a" << YAML::Value << l.a.str();
  out << YAML::Key << "alpha" << YAML::Value << l.alpha.str();
  out << YAML::Key << "d" << YAML::Value << l.d.str();
  out << YAML::Key << "theta" << YAML::Value << l.theta.str();
  body(out, l);
  if (l.q_min && l.q_max)
    out << YAML::Key << "limits" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << value_text(*l.q_min) << value_text(*l.q_max) << YAML::EndSeq;
  if (l.joint != JointType::fixed) {
    if (!is_zero(l.Jm)) out << YAML::Key << "Jm" << YAML::Value << l.Jm.str();
    if (l.G.str() != "1") out << YAML::Key << "G" << YAML::Value << l.G.str();
    if (!is_zero(l.B)) out << YAML::Key << "B" << YAML::Value << l.B.str();
    if (!is_zero(l.Tc[0]) || !is_zero(l.Tc[1])) {
      out << YAML::Key << "Tc" << YAML::Value;
      expressions(out, l.Tc.data(), 2);
    }
  }
  out << YAML::EndMap;
}

}  // namespace

std::string model_yaml(const Model& model) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << model.name;
  if (!model.description.empty())
    out << YAML::Key << "description" << YAML::Value << model.description;
  out << YAML::Key << "convention" << YAML::Value << to_string(model.convention);
  out << YAML::Key << "gravity" << YAML::Value;
  expressions(out, model.gravity.data(), 3);
  out << YAML::Key << "task" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int axis : model.task) out << axis_name(axis);
  out << YAML::EndSeq;
  if (!model.parameters.empty()) {
    out << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
    for (const Parameter& p : model.parameters)
      out << YAML::Key << p.name << YAML::Value << value_text(p.value);
    out << YAML::EndMap;
  }
  if (model.allow_nonphysical_inertia)
    out << YAML::Key << "allow_nonphysical_inertia" << YAML::Value << true;
  if (model.coulomb == Coulomb::tanh)
    out << YAML::Key << "coulomb" << YAML::Value << "tanh" << YAML::Key << "coulomb_velocity"
        << YAML::Value << value_text(model.coulomb_velocity);
  out << YAML::Key << "links" << YAML::Value << YAML::BeginSeq;
  for (const Link& l : model.links) row(out, l);
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace dhgen
