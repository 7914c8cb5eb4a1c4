// The closed forms of inverse kinematics for one branch: the planar 2R and the PUMA's first
// three joints (ik.hpp, docs/methods.md §3), reported and checked. The closed forms themselves
// are templates/abi/kernel_ik.h's, with the constants of generator/model/ik_subchain.hpp: what
// the generated inverse_kinematics kernel of such an arm computes, bit for bit.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "analysis/ik.hpp"
#include "analysis/ik_detail.hpp"
#include "analysis/names.hpp"

namespace dhgen {

namespace ik_detail {

/// `closed_form` names the arm in messages ("planar 2R").
void require_fit(const std::string& mismatch, const char* closed_form, const NumericModel& m) {
  if (!mismatch.empty())
    throw std::invalid_argument(std::string("the ") + closed_form +
                                " closed form does not fit model '" + m.name + "' (" + mismatch +
                                "); use the numeric branch");
}

/// The report of a closed-form solution, checked on the numeric reference model.
IkSolution closed_form_report(const NumericModel& model, VectorXd q, const VectorXd& target,
                              const char* branch, double boundary_distance,
                              const IkOptions& options) {
  ensure_finite(q, std::string("closed-form IK (") + branch + ") q");
  const NumericReference reference(model);
  IkSolution s;
  s.residual = (target - task_position(reference, model.task, q)).norm();
  s.min_singular_value = min_singular_value(reference.J(q));
  s.near_singular = s.min_singular_value < options.singular_threshold;
  s.converged = s.residual <= options.boundary_tolerance;
  s.on_boundary = boundary_distance <= options.boundary_tolerance;
  s.boundary_distance = boundary_distance;
  s.branch = branch;
  s.q = std::move(q);
  return s;
}

}  // namespace ik_detail

using namespace ik_detail;

namespace {

constexpr NameTable<Branch2R, 2> branch2r_names = {
    {{Branch2R::elbow_down, "elbow-down"}, {Branch2R::elbow_up, "elbow-up"}}};
constexpr NameTable<Puma3Branch, 4> puma3_branch_names = {
    {{Puma3Branch::left_up, "left-up"},
     {Puma3Branch::left_down, "left-down"},
     {Puma3Branch::right_up, "right-up"},
     {Puma3Branch::right_down, "right-down"}}};

}  // namespace

const char* to_string(Branch2R branch) { return name_in(branch2r_names, branch); }
const char* to_string(Puma3Branch branch) { return name_in(puma3_branch_names, branch); }

std::optional<Branch2R> parse_branch2r(const std::string& name) {
  return value_named(branch2r_names, name);
}

std::optional<Puma3Branch> parse_puma3_branch(const std::string& name) {
  return value_named(puma3_branch_names, name);
}

IkSolution ik_planar2r(const NumericModel& model, const Eigen::Vector2d& target, Branch2R branch,
                       const IkOptions& options) {
  require_fit(planar2r_mismatch(model), "planar 2R", model);
  validate(options);
  require_finite(target, "target");
  const double a1 = model.links[0].a, a2 = model.links[1].a;
  const double r = target.norm(), outer = a1 + a2, inner = std::abs(a1 - a2);
  const std::string where = "target " + vec(target) + " is ";
  if (r - outer > options.boundary_tolerance)
    throw UnreachableTarget(where + num(r - outer) + " m beyond the outer boundary r = " +
                                num(outer) + " m of planar 2R '" + model.name + "'",
                            r - outer);
  if (inner - r > options.boundary_tolerance)
    throw UnreachableTarget(where + num(inner - r) + " m inside the inner boundary r = " +
                                num(inner) + " m of planar 2R '" + model.name + "'",
                            inner - r);
  VectorXd q(2);
  ik::planar_2r_angles(a1, a2, target.x(), target.y(), branch == Branch2R::elbow_down, q.data());
  return closed_form_report(model, std::move(q), target, to_string(branch),
                            std::min(std::abs(r - outer), std::abs(r - inner)), options);
}

IkSolution ik_puma3(const NumericModel& model, const Eigen::Vector3d& target, Puma3Branch branch,
                    const IkOptions& options) {
  require_fit(puma3_mismatch(model), "PUMA first-three-joint", model);
  validate(options);
  require_finite(target, "target");
  const ik::SubChain p = subchain(model);
  const double h = p.h, g = p.g, k = p.k, L = p.L;
  const ik::Place place = ik::positional_3r_place(p, target.data());
  const double boundary = place.boundary, to_outer = place.to_outer, to_inner = place.to_inner;
  const double outer = std::hypot(g, k + L), inner = std::hypot(g, k - L), c = std::abs(g);
  if (!place.inside && boundary > options.boundary_tolerance) {
    const std::string sphere = " m about the shoulder (0, 0, " + num(h) + ")";
    std::string nearest;
    if (boundary == to_outer)
      nearest = "beyond the outer boundary (sphere of radius " + num(outer) + sphere +
                ", elbow stretched)";
    else if (boundary == to_inner)
      nearest =
          "inside the inner boundary (sphere of radius " + num(inner) + sphere + ", elbow folded)";
    else
      nearest = "inside the cylinder of radius |g| = " + num(c) +
                " m about the z0 axis, which the shoulder offset keeps the wrist centre out of";
    throw UnreachableTarget("target " + vec(target) + " is " + num(boundary) +
                                " m outside the workspace of '" + model.name + "': " + nearest,
                            boundary);
  }

  const bool right = branch == Puma3Branch::right_up || branch == Puma3Branch::right_down;
  const bool up = branch == Puma3Branch::left_up || branch == Puma3Branch::right_up;
  VectorXd q(3);
  ik::positional_3r_angles(p, target.data(), right, up, q.data());
  return closed_form_report(model, std::move(q), target, to_string(branch), boundary, options);
}

}  // namespace dhgen
