#include "analysis/ik.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "analysis/fast_atan2.hpp"
#include "analysis/ik_detail.hpp"
#include "analysis/pseudo_inverse.hpp"
#include "kernel_sincos.h"
#include "kernels/numeric_reference.hpp"
#include "text.hpp"

namespace dhgen {

namespace ik_detail {

/// Six significant digits, as in every message.
std::string num(double x) { return significant(x); }

std::string vec(const VectorXd& v) { return "(" + join_numbers(v) + ")"; }

void require_size(const VectorXd& v, Eigen::Index n, const std::string& what,
                  const std::string& expected) {
  if (v.size() != n)
    throw std::invalid_argument(what + " has " + std::to_string(v.size()) + " entries, expected " +
                                std::to_string(n) + " (" + expected + ")");
}

void require_finite(const VectorXd& v, const std::string& what) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw std::invalid_argument(what + "[" + std::to_string(i) + "] is " + num(v[i]) +
                                  ", expected a finite number");
}

/// Guards the promise that nothing returns NaN: a non-finite result is a bug or a kernel fault.
void ensure_finite(const VectorXd& v, const std::string& what) {
  if (!v.allFinite()) throw std::runtime_error(what + " is not finite: " + vec(v));
}

bool near(double value, double expected) { return std::abs(value - expected) <= structure_tol; }

std::string task_names(const std::vector<int>& task) {
  std::vector<std::string> names;
  for (int row : task) names.push_back(axis_name(row));
  return join(names);
}

double min_singular_value(const MatrixXd& J) {
  return Eigen::JacobiSVD<MatrixXd>(J).singularValues().minCoeff();
}

/// End-point position on the task rows.
VectorXd task_position(const Kernels& kernels, const std::vector<int>& task, const VectorXd& q) {
  double out[12];
  kernels.fk(q.data(), out);
  VectorXd u(task.size());
  for (std::size_t i = 0; i < task.size(); ++i) u[i] = out[task[i]];
  return u;
}

void validate(const IkOptions& o) {
  if (!(o.tolerance > 0) || !(o.boundary_tolerance >= 0) || !(o.singular_threshold >= 0) ||
      o.max_iterations < 1)
    throw std::invalid_argument(
        "IkOptions: expected tolerance > 0, boundary_tolerance >= 0, singular_threshold >= 0, "
        "max_iterations >= 1");
}

/// Checks limits against n joints; empty limits mean none.
void validate(const JointLimits& limits, int n) {
  if (limits.lower.size() == 0 && limits.upper.size() == 0) return;
  require_size(limits.lower, n, "joint limits (lower)", "one per joint");
  require_size(limits.upper, n, "joint limits (upper)", "one per joint");
  for (int i = 0; i < n; ++i)
    if (std::isnan(limits.lower[i]) || std::isnan(limits.upper[i]) ||
        limits.lower[i] > limits.upper[i])
      throw std::invalid_argument("joint limits of joint " + std::to_string(i + 1) + ": expected " +
                                  "lower <= upper, got [" + num(limits.lower[i]) + ", " +
                                  num(limits.upper[i]) + "]");
}

VectorXd project(const VectorXd& q, const JointLimits& limits) {
  if (limits.lower.size() == 0) return q;
  return q.cwiseMax(limits.lower).cwiseMin(limits.upper);
}

/// J⁺ rhs through the SVD, damped below the singular threshold (see inverse_velocity).
JointRates damped_solve(const MatrixXd& J, const VectorXd& rhs, const RateOptions& options) {
  if (!(options.singular_threshold >= 0) || !(options.max_damping >= 0))
    throw std::invalid_argument("RateOptions: expected singular_threshold >= 0, max_damping >= 0");
  const Eigen::JacobiSVD<MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const VectorXd& s = svd.singularValues();
  JointRates out;
  out.pseudo_inverse = J.rows() != J.cols();
  out.min_singular_value = s.minCoeff();
  out.near_singular = out.min_singular_value < options.singular_threshold;
  if (out.near_singular) {
    const double ratio = out.min_singular_value / options.singular_threshold;
    out.damping = options.max_damping * std::sqrt(1 - ratio * ratio);
  }
  out.rates = damped_pseudo_inverse(svd, rhs, out.damping);
  ensure_finite(out.rates, "joint rates");
  return out;
}

void require_state(const Kernels& kernels, const VectorXd& q, const char* name) {
  require_size(q, kernels.dof(), name, "one per joint");
  require_finite(q, name);
}

void require_task_vector(const Kernels& kernels, const VectorXd& u, const char* name) {
  require_size(u, kernels.task_rows(), name, "one per task row");
  require_finite(u, name);
}

}  // namespace ik_detail

using namespace ik_detail;

UnreachableTarget::UnreachableTarget(const std::string& message, double distance)
    : std::runtime_error(message), distance(distance) {}

JointLimits joint_limits(const Model& model) {
  JointLimits limits{VectorXd::Constant(model.dof(), -inf), VectorXd::Constant(model.dof(), inf)};
  int j = 0;
  for (const Link& link : model.links) {
    if (link.joint == JointType::fixed) continue;
    if (link.q_min) limits.lower[j] = *link.q_min;
    if (link.q_max) limits.upper[j] = *link.q_max;
    ++j;
  }
  return limits;
}

namespace ik_detail {

/// Revolute joints wrapped into (-pi, pi] where that stays within the limits.
VectorXd wrapped(VectorXd q, const std::vector<JointType>& joints, const JointLimits& limits) {
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (joints[i] != JointType::revolute) continue;
    const double w = wrap(q[i]);
    if (limits.lower.size() == 0 || (w >= limits.lower[i] && w <= limits.upper[i])) q[i] = w;
  }
  return q;
}

/// Whether a and b are the same configuration: revolute joints modulo 2 pi.
bool same_configuration(const VectorXd& a, const VectorXd& b, const std::vector<JointType>& joints,
                        double tolerance) {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double d =
        joints[i] == JointType::revolute ? std::remainder(a[i] - b[i], 2 * pi) : a[i] - b[i];
    if (std::abs(d) > tolerance) return false;
  }
  return true;
}

std::vector<JointType> joint_types(const Model& model) {
  std::vector<JointType> out;
  for (const Link& l : model.links)
    if (l.joint != JointType::fixed) out.push_back(l.joint);
  return out;
}

/// The default start of the numeric branch: mid-range where both limits are finite, 0 elsewhere.
VectorXd middle_start(int n, const JointLimits& limits) {
  VectorXd start = VectorXd::Zero(n);
  for (int i = 0; i < n; ++i)
    if (std::isfinite(limits.lower[i]) && std::isfinite(limits.upper[i]))
      start[i] = (limits.lower[i] + limits.upper[i]) / 2;
  return project(start, limits);
}

/// The model's position task rows, or std::invalid_argument when it has angular ones (the
/// target of ik_solve and IkSolver is a point on the task rows).
void require_position_task(const Model& model) {
  for (int row : model.task)
    if (is_angular_row(row))
      throw std::invalid_argument(
          "model '" + model.name + "' has the angular task row " + axis_name(row) +
          ": inverse kinematics to a point on the task rows (and so maps, paths and "
          "point targets) needs position rows only; solve for a full pose instead (docs/guide.md)");
}

}  // namespace ik_detail

std::vector<std::string> ik_branch_names(const Model& model) {
  const NumericModel numeric = evaluate_model(model);
  std::vector<std::string> names;
  if (planar2r_mismatch(numeric).empty())
    for (Branch2R b : {Branch2R::elbow_down, Branch2R::elbow_up}) names.push_back(to_string(b));
  if (puma3_mismatch(numeric).empty())
    for (Puma3Branch b : {Puma3Branch::left_up, Puma3Branch::left_down, Puma3Branch::right_up,
                          Puma3Branch::right_down})
      names.push_back(to_string(b));
  names.push_back("numeric");
  return names;
}

IkSolution ik_solve(const Model& model, const Kernels& kernels, const VectorXd& target,
                    const std::string& branch, const VectorXd& q0, IkOptions options) {
  if (kernels.dof() != model.dof() || kernels.task_rows() != static_cast<int>(model.task.size()))
    throw std::invalid_argument("inverse kinematics: the kernels (" + kernels.backend() +
                                ") do not match model '" + model.name + "'");
  require_position_task(model);
  if (options.limits.lower.size() == 0 && options.limits.upper.size() == 0)
    options.limits = joint_limits(model);
  require_size(target, static_cast<Eigen::Index>(model.task.size()), "target",
               "task rows " + task_names(model.task) + " of '" + model.name + "'");

  if (branch == "numeric") {
    return ik_numeric(kernels, model.task, target,
                      q0.size() != 0 ? q0 : middle_start(model.dof(), options.limits), options);
  }
  IkSolution solution;
  if (const auto b = parse_branch2r(branch))
    solution = ik_planar2r(evaluate_model(model), target, *b, options);
  else if (const auto b = parse_puma3_branch(branch))
    solution = ik_puma3(evaluate_model(model), target, *b, options);
  else {
    throw std::invalid_argument("unknown IK branch '" + branch + "' for model '" + model.name +
                                "'; expected one of: " + join(ik_branch_names(model)));
  }
  validate(options.limits, model.dof());
  for (int i = 0; i < model.dof(); ++i)
    if (solution.q[i] < options.limits.lower[i] || solution.q[i] > options.limits.upper[i])
      throw std::out_of_range("branch '" + branch + "' gives q" + std::to_string(i + 1) + " = " +
                              num(solution.q[i]) + ", outside its joint limits [" +
                              num(options.limits.lower[i]) + ", " + num(options.limits.upper[i]) +
                              "]; use branch \"numeric\" from a start within the limits");
  return solution;
}

struct IkSolver::Impl {
  const Kernels& kernels;
  std::vector<int> task;
  IkOptions options;
  VectorXd q0;                     // numeric branch: the start of every solve
  std::optional<Branch2R> planar;  // closed forms: the branch and the model's constants
  std::optional<Puma3Branch> puma;
  ik::SubChain sub{};

  bool within_limits(const double* q) const {
    for (int i = 0, n = kernels.dof(); i < n; ++i)
      if (q[i] < options.limits.lower[i] || q[i] > options.limits.upper[i]) return false;
    return true;
  }
};

IkSolver::IkSolver(const Model& model, const Kernels& kernels, const std::string& branch,
                   const VectorXd& q0, IkOptions options)
    : branch_(branch) {
  if (kernels.dof() != model.dof() || kernels.task_rows() != static_cast<int>(model.task.size()))
    throw std::invalid_argument("inverse kinematics: the kernels (" + kernels.backend() +
                                ") do not match model '" + model.name + "'");
  require_position_task(model);
  validate(options);
  if (options.limits.lower.size() == 0 && options.limits.upper.size() == 0)
    options.limits = joint_limits(model);
  validate(options.limits, model.dof());
  impl_.reset(new Impl{kernels, model.task, options, q0, {}, {}, {}});
  const NumericModel numeric = evaluate_model(model);
  if (branch == "numeric") {
    if (q0.size() != 0) {
      require_state(kernels, q0, "q0");
      return;
    }
    impl_->q0 = middle_start(model.dof(), options.limits);  // as ik_solve
  } else if ((impl_->planar = parse_branch2r(branch))) {
    require_fit(planar2r_mismatch(numeric), "planar 2R", numeric);
    impl_->sub = subchain(numeric);
  } else if ((impl_->puma = parse_puma3_branch(branch))) {
    require_fit(puma3_mismatch(numeric), "PUMA first-three-joint", numeric);
    impl_->sub = subchain(numeric);
  } else {
    throw std::invalid_argument("unknown IK branch '" + branch + "' for model '" + model.name +
                                "'; expected one of: " + join(ik_branch_names(model)));
  }
}

IkSolver::~IkSolver() = default;
IkSolver::IkSolver(IkSolver&&) noexcept = default;

std::optional<IkSolver::Planar2R> IkSolver::planar_2r() const {
  const Impl& s = *impl_;
  if (!s.planar) return std::nullopt;
  const auto& limits = s.options.limits;
  return Planar2R{s.sub.a1,           s.sub.a2,           s.options.boundary_tolerance,
                  *s.planar == Branch2R::elbow_down,
                  {limits.lower[0], limits.lower[1]}, {limits.upper[0], limits.upper[1]}};
}

bool IkSolver::solve(const double* target, double* q) const {
  return solve(target, q, nullptr, nullptr);
}

bool IkSolver::solve(const double* target, double* q, double* sin_q, double* cos_q) const {
  const Impl& s = *impl_;
  const double tolerance = s.options.boundary_tolerance;
  if (s.planar) {
    const double r = Eigen::Vector2d(target[0], target[1]).norm(), a1 = s.sub.a1, a2 = s.sub.a2;
    if (r - (a1 + a2) > tolerance || std::abs(a1 - a2) - r > tolerance) return false;
    ik::planar_2r_angles(a1, a2, target[0], target[1], *s.planar == Branch2R::elbow_down, q,
                         sin_q, cos_q);
    return s.within_limits(q);
  }
  if (sin_q) {
    const bool reached = solve(target, q, nullptr, nullptr);
    trig::sincos(s.kernels.dof(), q, sin_q, cos_q);
    return reached;
  }
  if (s.puma) {
    const ik::Place place = ik::positional_3r_place(s.sub, target);
    if (!place.inside && place.boundary > tolerance) return false;
    const Puma3Branch b = *s.puma;
    ik::positional_3r_angles(s.sub, target, b == Puma3Branch::right_up || b == Puma3Branch::right_down,
                             b == Puma3Branch::left_up || b == Puma3Branch::right_up, q);
    return s.within_limits(q);
  }
  IkOptions options = s.options;
  options.require_convergence = false;
  const int n = s.kernels.dof();
  const IkSolution solution = ik_numeric(
      s.kernels, s.task,
      Eigen::Map<const VectorXd>(target, static_cast<Eigen::Index>(s.task.size())), s.q0, options);
  Eigen::Map<VectorXd>{q, n} = solution.q;
  return solution.converged;
}

JointRates inverse_velocity(const Kernels& kernels, const VectorXd& q, const VectorXd& ud,
                            const RateOptions& options) {
  require_state(kernels, q, "q");
  require_task_vector(kernels, ud, "ud");
  return damped_solve(kernels.J(q), ud, options);
}

JointRates inverse_acceleration(const Kernels& kernels, const VectorXd& q, const VectorXd& qd,
                                const VectorXd& udd, const RateOptions& options) {
  require_state(kernels, q, "q");
  require_state(kernels, qd, "qd");
  require_task_vector(kernels, udd, "udd");
  return damped_solve(kernels.J(q), udd - kernels.Jdot(q, qd) * qd, options);
}

}  // namespace dhgen
