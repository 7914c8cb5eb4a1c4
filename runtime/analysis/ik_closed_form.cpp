// The closed forms of inverse kinematics: the planar 2R and the PUMA's first three joints
// (ik.hpp, docs/methods.md §3).
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "analysis/fast_atan2.hpp"
#include "analysis/ik.hpp"
#include "analysis/ik_detail.hpp"
#include "analysis/names.hpp"

namespace dhgen {

namespace ik_detail {

/// Why the planar 2R closed form does not fit `m`, or "" when it does.
std::string planar2r_mismatch(const NumericModel& m) {
  if (m.convention != Convention::standard) return "expected standard DH";
  if (m.links.size() != 2) return "expected 2 DH rows, got " + std::to_string(m.links.size());
  for (std::size_t i = 0; i < 2; ++i) {
    const NumericLink& l = m.links[i];
    const std::string row = "row " + std::to_string(i + 1) + ": expected ";
    if (l.joint != JointType::revolute) return row + "a revolute joint";
    if (!near(l.alpha, 0)) return row + "alpha = 0, got " + num(l.alpha);
    if (!near(l.theta, 0)) return row + "theta offset 0, got " + num(l.theta);
    if (!(l.a > 0)) return row + "a > 0, got " + num(l.a);
  }
  if (m.task != std::vector<int>{0, 1})
    return "expected task rows [x, y], got [" + task_names(m.task) + "]";
  return "";
}

/// Why the PUMA-3 closed form does not fit `m`, or "" when it does.
std::string puma3_mismatch(const NumericModel& m) {
  if (m.convention != Convention::standard) return "expected standard DH";
  if (m.links.size() != 4) return "expected 4 DH rows, got " + std::to_string(m.links.size());
  const JointType joints[4] = {JointType::revolute, JointType::revolute, JointType::revolute,
                               JointType::fixed};
  const double alphas[3] = {pi / 2, 0, -pi / 2};
  for (std::size_t i = 0; i < 4; ++i) {
    const NumericLink& l = m.links[i];
    const std::string row = "row " + std::to_string(i + 1) + ": expected ";
    if (l.joint != joints[i]) return row + "a " + to_string(joints[i]) + " joint";
    if (i < 3 && !near(l.alpha, alphas[i]))
      return row + "alpha = " + num(alphas[i]) + ", got " + num(l.alpha);
  }
  if (!near(m.links[0].a, 0)) return "row 1: expected a = 0, got " + num(m.links[0].a);
  if (!near(m.links[2].d, 0)) return "row 3: expected d = 0, got " + num(m.links[2].d);
  if (!near(m.links[3].a, 0)) return "row 4: expected a = 0, got " + num(m.links[3].a);
  if (!(m.links[1].a > 0)) return "row 2: expected a > 0, got " + num(m.links[1].a);
  if (std::hypot(m.links[2].a, m.links[3].d) == 0) return "rows 3-4: expected a3 or d4 nonzero";
  if (m.task != std::vector<int>{0, 1, 2})
    return "expected task rows [x, y, z], got [" + task_names(m.task) + "]";
  return "";
}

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

/// Distance from (r, w), r >= 0, to the arc of radius `radius` about the origin where r >= c
/// (0 <= c <= radius).
double arc_distance(double r, double w, double radius, double c) {
  const double half_angle = std::acos(std::min(1.0, c / radius));
  if (std::abs(std::atan2(w, r)) <= half_angle) return std::abs(std::hypot(r, w) - radius);
  return std::hypot(r - c, std::abs(w) - std::sqrt(std::max(0.0, radius * radius - c * c)));
}

/// The 2R closed form (ik_planar2r) for a target within reach (c2 is clamped), with
/// sin q2 = ±sqrt((1 − c2)(1 + c2)) and the difference of the two atan2 of ik.hpp taken as one
/// atan2 of the target rotated by −atan2(a2 sin q2, a1 + a2 cos q2): q1 in (−π, π].
/// With sin_q and cos_q, their sines and cosines too: (s2, c2) as computed, (s1, c1) the
/// rotated target (X, Y) over its length ((0, 1) at the origin, where atan2 gives q1 = 0).
Eigen::Vector2d planar2r_angles(double a1, double a2, const Eigen::Vector2d& target,
                                Branch2R branch, double* sin_q, double* cos_q) {
  const double sign = branch == Branch2R::elbow_down ? 1 : -1;
  const double c2 =
      std::clamp((target.squaredNorm() - a1 * a1 - a2 * a2) / (2 * a1 * a2), -1.0, 1.0);
  const double s2 = sign * std::sqrt((1 - c2) * (1 + c2)), q2 = fast_atan2(s2, c2);
  const double u = a1 + a2 * c2, v = a2 * s2;
  const double y = target.y() * u - target.x() * v, x = target.x() * u + target.y() * v;
  const double q1 = fast_atan2(y, x);
  if (sin_q) {
    const double length = std::sqrt(x * x + y * y), inverse = 1 / length;
    sin_q[0] = length > 0 ? y * inverse : 0.0;
    cos_q[0] = length > 0 ? x * inverse : 1.0;
    sin_q[1] = s2;
    cos_q[1] = c2;
  }
  return Eigen::Vector2d(q1 <= -pi ? q1 + 2 * pi : q1, q2);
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
  return closed_form_report(model, planar2r_angles(a1, a2, target, branch), target,
                            to_string(branch), std::min(std::abs(r - outer), std::abs(r - inner)),
                            options);
}

IkSolution ik_puma3(const NumericModel& model, const Eigen::Vector3d& target, Puma3Branch branch,
                    const IkOptions& options) {
  require_fit(puma3_mismatch(model), "PUMA first-three-joint", model);
  validate(options);
  require_finite(target, "target");
  const Puma3Geometry p(model);
  const double h = p.h, g = p.g, k = p.k, L = p.L;
  const Puma3Place place = p.place(target);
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

  return closed_form_report(model, p.angles(target, branch), target, to_string(branch), boundary,
                            options);
}

}  // namespace dhgen
