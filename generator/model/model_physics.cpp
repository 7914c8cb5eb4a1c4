// The physics a model file's numbers must obey (docs/methods.md §4): masses >= 0, inertias
// that a rigid body can have, actuation that never supplies energy; and with_parameters, which
// checks new parameter values the same way.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "loader.hpp"
#include "text.hpp"

namespace dhgen {
namespace loader {
namespace {

// Relative tolerance of the inertia checks: published tables are rounded, and a thin rod's
// [0, I, I] sits exactly on the triangle inequality's boundary.
constexpr double inertia_rtol = 1e-9;

using Report = std::function<void(const std::string&, const std::string&)>;

/// Actuation as Corke's toolbox states it (docs/methods.md §4): a gear ratio G != 0, a motor
/// inertia Jm >= 0 and viscous friction B >= 0, and Coulomb friction that opposes the motion
/// (Tc[1] >= 0 for qd > 0, Tc[2] <= 0 for qd < 0), so that friction never supplies energy.
void check_actuation(const NumericLink& n, const std::string& prefix, const Report& fail) {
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

/// Principal moments, ascending.
Eigen::Vector3d principal_moments(const Eigen::Matrix3d& inertia) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia, Eigen::EigenvaluesOnly)
      .eigenvalues();
}

/// Positive semidefinite with I1 + I2 >= I3 (each moment is a sum of two second moments of the
/// mass distribution), within inertia_rtol.
bool is_semidefinite(const Eigen::Vector3d& moments) {
  return moments[0] >= -inertia_rtol * moments.cwiseAbs().maxCoeff();
}
bool meets_triangle(const Eigen::Vector3d& moments) {
  return moments[0] + moments[1] >= moments[2] - inertia_rtol * moments.cwiseAbs().maxCoeff();
}

/// For a 6-list that fails in dhgen's order (Ixx, Iyy, Izz, Ixy, Iyz, Ixz): the same six
/// numbers read in URDF's order (ixx, ixy, ixz, iyy, iyz, izz) or with Iyz and Ixz swapped.
std::string order_hint(const Eigen::Matrix3d& in) {
  const double v[6] = {in(0, 0), in(1, 1), in(2, 2), in(0, 1), in(1, 2), in(0, 2)};
  Eigen::Matrix3d urdf;
  urdf << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
  const Eigen::Vector3d moments = principal_moments(urdf);
  if (!is_semidefinite(moments) || !meets_triangle(moments)) return "";
  return "; read in URDF's order (ixx, ixy, ixz, iyy, iyz, izz) the same list is a physical "
         "inertia: dhgen's list order is [Ixx, Iyy, Izz, Ixy, Iyz, Ixz], and a mapping "
         "{xx: , yy: , zz: , xy: , xz: , yz: } cannot be misread";
}

}  // namespace

/// Masses must be non-negative and inertias about the COM those of a rigid body: positive
/// semidefinite, with principal moments obeying the triangle inequality. Published tables
/// that break the triangle inequality, e.g. an inertia only meaningful about the joint
/// axis, are accepted with a warning when the file sets allow_nonphysical_inertia.
void check_physics(const Model& model, const std::set<std::size_t>& skip,
                   const std::set<std::size_t>& listed, const Report& fail,
                   std::vector<std::string>* warnings) {
  const NumericModel numeric = evaluate_model(model);
  bool any_nonphysical = false;
  for (std::size_t i = 0; i < numeric.links.size(); ++i) {
    if (skip.count(i)) continue;
    const NumericLink& n = numeric.links[i];
    const std::string prefix = "links[" + std::to_string(i + 1) + "].";
    if (n.mass < 0)
      fail(prefix + "mass", "negative mass " + number_text(n.mass) + " kg; expected a mass >= 0");
    check_actuation(n, prefix, fail);
    const Eigen::Vector3d moments = principal_moments(n.inertia);
    const std::string hint = listed.count(i) ? order_hint(n.inertia) : "";
    const std::string shown = "principal moments (" + number_text(moments[0]) + ", " +
                              number_text(moments[1]) + ", " + number_text(moments[2]) + ")";
    if (!is_semidefinite(moments)) {
      fail(prefix + "inertia", "inertia is not positive semidefinite: " + shown + hint);
      continue;
    }
    if (meets_triangle(moments)) continue;
    const std::string broken = shown + " break the triangle inequality I1 + I2 >= I3";
    if (!model.allow_nonphysical_inertia)
      fail(prefix + "inertia",
           broken +
               " that every rigid body satisfies (set "
               "allow_nonphysical_inertia: true to accept published data that does not)" +
               hint);
    else if (warnings)
      warnings->push_back(model.source + ": " + prefix + "inertia: " + broken +
                          "; accepted because allow_nonphysical_inertia is set" + hint);
    any_nonphysical = true;
  }
  if (model.allow_nonphysical_inertia && !any_nonphysical && skip.empty() && warnings)
    warnings->push_back(model.source + ": allow_nonphysical_inertia is set" +
                        line_note(model.lines.count("allow_nonphysical_inertia")
                                      ? model.lines.at("allow_nonphysical_inertia")
                                      : 0) +
                        " but every inertia is physical");
}

}  // namespace loader

Model with_parameters(Model model, const std::vector<std::pair<std::string, double>>& values) {
  using loader::number_text;
  using loader::quote;
  if (values.empty()) return model;
  std::map<std::string, double> env;
  std::string changed;
  std::vector<std::string> parameter_names;
  for (const Parameter& p : model.parameters) parameter_names.push_back(p.name);
  const std::string names = join(parameter_names);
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
  std::vector<ModelProblem> problems;
  const auto report = [&](const std::string& path, const std::string& message) {
    const auto line = model.lines.find(path);
    problems.push_back(
        {line == model.lines.end() ? 0 : line->second, path, message + " (with " + changed + ")"});
  };
  for_each_value(model, [&](const std::string& path, const Expr& e) {
    const double v = e.evaluate(env);
    if (!std::isfinite(v))
      report(path,
             quote(e.str()) + " evaluates to " + number_text(v) + "; expected a finite number");
  });
  if (problems.empty()) loader::check_physics(model, {}, {}, report, nullptr);
  if (!problems.empty()) throw ModelError(model.source, problems);
  return model;
}

}  // namespace dhgen
