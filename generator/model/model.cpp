#include "model.hpp"

#include <algorithm>
#include <map>

namespace dhgen {

const char* to_string(Convention c) { return c == Convention::standard ? "standard" : "modified"; }

const char* to_string(JointType j) {
  switch (j) {
    case JointType::revolute: return "revolute";
    case JointType::prismatic: return "prismatic";
    case JointType::fixed: return "fixed";
  }
  return "?";
}

const char* to_string(Coulomb c) { return c == Coulomb::sign ? "sign" : "tanh"; }

int Model::dof() const {
  return static_cast<int>(std::count_if(links.begin(), links.end(),
                                        [](const Link& l) { return l.joint != JointType::fixed; }));
}

std::vector<double> Model::default_parameters() const {
  std::vector<double> values;
  for (const Parameter& p : parameters) values.push_back(p.value);
  return values;
}

void for_each_value(const Model& model,
                    const std::function<void(const std::string&, const Expr&)>& f) {
  const auto item = [](const std::string& field, int i) {
    return field + "[" + std::to_string(i + 1) + "]";
  };
  for (int i = 0; i < 3; ++i) f(item("gravity", i), model.gravity[i]);
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    const Link& l = model.links[i];
    const std::string row = item("links", static_cast<int>(i)) + ".";
    for (const auto& [key, e] : {std::pair{"a", &l.a},
                                 {"alpha", &l.alpha},
                                 {"d", &l.d},
                                 {"theta", &l.theta},
                                 {"mass", &l.mass},
                                 {"Jm", &l.Jm},
                                 {"G", &l.G},
                                 {"B", &l.B}})
      f(row + key, *e);
    for (int k = 0; k < 2; ++k) f(item(row + "Tc", k), l.Tc[k]);
    for (int k = 0; k < 3; ++k) f(item(row + "com", k), l.com[k]);
    for (int k = 0; k < 6; ++k) f(item(row + "inertia", k), l.inertia[k]);
  }
}

static std::string locate(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

/// "field 'links[2].mass' (lists count from 1): ", or nothing for the file as a whole.
static std::string describe_field(const std::string& field) {
  if (field.empty()) return "";
  return "field '" + field + "'" +
         (field.find('[') != std::string::npos ? " (lists count from 1)" : "") + ": ";
}

ModelError::ModelError(const std::string& file, int line, const std::string& field,
                       const std::string& message)
    : ModelError(file, std::vector<ModelProblem>{{line, field, message}}) {}

static std::string describe_all(const std::string& file, const std::vector<ModelProblem>& all) {
  std::string out;
  for (const ModelProblem& p : all)
    out += (out.empty() ? "" : "\n") + locate(file, p.line) + ": " + describe_field(p.field) +
           p.message;
  if (all.size() > 1) out += "\n" + std::to_string(all.size()) + " problems in " + file;
  return out;
}

ModelError::ModelError(const std::string& file, const std::vector<ModelProblem>& problems)
    : std::runtime_error(describe_all(file, problems)),
      file(file),
      line(problems.at(0).line),
      field(problems.at(0).field),
      message(problems.at(0).message),
      problems(problems) {}

NumericModel evaluate_model(const Model& model, const std::vector<double>& parameters) {
  const std::vector<double> values = parameters.empty() ? model.default_parameters() : parameters;
  if (values.size() != model.parameters.size())
    throw std::invalid_argument("model '" + model.name + "' has " +
                                std::to_string(model.parameters.size()) + " parameters, got " +
                                std::to_string(values.size()));
  std::map<std::string, double> env;
  for (std::size_t i = 0; i < values.size(); ++i) env[model.parameters[i].name] = values[i];
  const auto ev = [&](const Expr& e) { return e.evaluate(env); };

  NumericModel out;
  out.name = model.name;
  out.convention = model.convention;
  out.gravity = {ev(model.gravity[0]), ev(model.gravity[1]), ev(model.gravity[2])};
  out.task = model.task;
  out.dof = model.dof();
  out.coulomb = model.coulomb;
  out.coulomb_velocity = model.coulomb_velocity;
  for (const Link& l : model.links) {
    NumericLink n;
    n.joint = l.joint;
    n.a = ev(l.a);
    n.alpha = ev(l.alpha);
    n.d = ev(l.d);
    n.theta = ev(l.theta);
    n.mass = ev(l.mass);
    n.com = {ev(l.com[0]), ev(l.com[1]), ev(l.com[2])};
    const double ixx = ev(l.inertia[0]), iyy = ev(l.inertia[1]), izz = ev(l.inertia[2]);
    const double ixy = ev(l.inertia[3]), iyz = ev(l.inertia[4]), ixz = ev(l.inertia[5]);
    n.inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
    n.Jm = ev(l.Jm);
    n.G = ev(l.G);
    n.B = ev(l.B);
    n.Tc = {ev(l.Tc[0]), ev(l.Tc[1])};
    out.links.push_back(n);
  }
  return out;
}

}  // namespace dhgen
