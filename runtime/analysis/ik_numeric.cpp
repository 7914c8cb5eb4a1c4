// Numeric inverse kinematics: damped descents from a start and from restarts, poses and their
// rotation vectors, every branch of a goal (ik.hpp, docs/methods.md §3).
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "analysis/ik.hpp"
#include "analysis/ik_detail.hpp"

namespace dhgen {

namespace ik_detail {

/// Levenberg–Marquardt from `start` (projected into `limits`; empty: none), mu in m² (the task
/// Jacobian's J Jᵀ is O(reach²)). Each step is capped at ik_max_step and accepted only when
/// the residual of the projected point decreases; otherwise mu rises (the step shrinks and
/// turns towards steepest descent) and the step is retried. Stops when converged, after
/// options.max_iterations Jacobian evaluations, when no step decreases the residual, or when
/// the residual falls by less than 10 % in ik_stall_window iterations (`patient`: by nothing).
Descent descend(const Kernels& kernels, const Goal& goal, const VectorXd& start,
                const JointLimits& limits, const IkOptions& options, bool patient) {
  constexpr double mu_start = 1e-3, mu_min = 1e-12, mu_max = 1e8;
  const int n = kernels.dof();
  const bool limited = limits.lower.size() != 0;
  double mu = mu_start;
  Descent d;
  d.q = project(start, limits);
  VectorXd e = goal.error(kernels, d.q);
  d.error = e.norm();
  if (!std::isfinite(d.error)) {
    d.error = inf;
    return d;
  }
  bool stalled = false;
  double checkpoint = d.error;
  while (d.error > options.tolerance && d.iterations < options.max_iterations && !stalled) {
    if (d.iterations % ik_stall_window == 0 && d.iterations > 0) {
      if (patient ? d.error >= checkpoint : d.error > 0.9 * checkpoint) break;
      checkpoint = d.error;
    }
    MatrixXd J = goal.jacobian(kernels, d.q);
    ++d.iterations;
    if (limited) {  // a joint at a limit that the descent direction Jᵀe pushes past is held
      const VectorXd descent = J.transpose() * e;
      for (int i = 0; i < n; ++i)
        if ((d.q[i] <= limits.lower[i] && descent[i] < 0) ||
            (d.q[i] >= limits.upper[i] && descent[i] > 0))
          J.col(i).setZero();
    }
    const MatrixXd JJt = J * J.transpose();
    for (;;) {
      MatrixXd A = JJt;
      A.diagonal().array() += mu;
      VectorXd dq = J.transpose() * A.ldlt().solve(e);
      const double length = dq.norm();
      if (length > ik_max_step) dq *= ik_max_step / length;
      const VectorXd q_next = project(d.q + dq, limits);
      const VectorXd e_next = goal.error(kernels, q_next);
      const double error_next = e_next.norm();
      if (error_next < d.error) {
        d.q = q_next;
        e = e_next;
        d.error = error_next;
        mu = std::max(mu * 0.1, mu_min);
        break;
      }
      mu *= 10;
      if (mu > mu_max) {
        stalled = true;
        break;
      }
    }
  }
  return d;
}

/// q with every entry outside its limits shifted by the whole number of turns (2 pi) that
/// brings it inside, where one does; the other entries unchanged. (Meant for revolute joints;
/// the caller checks the residual afterwards, which a shifted prismatic joint would spoil.)
VectorXd by_turns_into(VectorXd q, const JointLimits& limits) {
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    double turns = 0;
    if (q[i] < limits.lower[i])
      turns = std::ceil((limits.lower[i] - q[i]) / (2 * pi));
    else if (q[i] > limits.upper[i])
      turns = -std::ceil((q[i] - limits.upper[i]) / (2 * pi));
    const double shifted = q[i] + 2 * pi * turns;
    if (turns != 0 && shifted >= limits.lower[i] - 1e-12 && shifted <= limits.upper[i] + 1e-12)
      q[i] = shifted;
  }
  return q;
}

/// `count` fixed-seed random configurations, uniform within the limits (a joint with an
/// infinite limit draws from a 2 pi interval at its finite limit, or from [-pi, pi] when both
/// are infinite). mt19937_64 and the conversion to [0, 1) are fully specified
/// (std::uniform_real_distribution is not), so the samples are the same everywhere.
std::vector<VectorXd> random_configurations(int n, const JointLimits& limits, int count) {
  std::mt19937_64 engine(0x5eed1c0ffee5eedULL);
  std::vector<VectorXd> out;
  out.reserve(count);
  for (int k = 0; k < count; ++k) {
    VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      const double u = static_cast<double>(engine() >> 11) * 0x1.0p-53;
      double lo = -pi, hi = pi;
      if (limits.lower.size() != 0) {
        const double l = limits.lower[i], h = limits.upper[i];
        if (std::isfinite(l) && std::isfinite(h))
          lo = l, hi = h;
        else if (std::isfinite(l))
          lo = l, hi = l + 2 * pi;
        else if (std::isfinite(h))
          lo = h - 2 * pi, hi = h;
      }
      q[i] = lo + u * (hi - lo);
    }
    out.push_back(std::move(q));
  }
  return out;
}

/// Starts for ik_numeric after q0: of ik_samples random_configurations, the ik_restarts whose
/// end points lie nearest the goal, nearest first.
std::vector<VectorXd> restart_points(const Kernels& kernels, const Goal& goal,
                                     const JointLimits& limits) {
  std::vector<std::pair<double, VectorXd>> samples;
  for (VectorXd& q : random_configurations(kernels.dof(), limits, ik_samples)) {
    const double error = goal.error(kernels, q).norm();
    samples.emplace_back(std::isfinite(error) ? error : inf, std::move(q));
  }
  std::stable_sort(samples.begin(), samples.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<VectorXd> starts;
  for (int k = 0; k < ik_restarts && k < ik_samples; ++k)
    starts.push_back(std::move(samples[k].second));
  return starts;
}

bool has_limits(const JointLimits& limits) {
  return limits.lower.size() != 0 &&
         (limits.lower.array().isFinite().any() || limits.upper.array().isFinite().any());
}

/// The descents of ik_numeric from one start `s`: within the limits; when that stalls and the
/// joints are limited, an unconstrained descent from the same start, whose solution is accepted
/// if it lies within the limits (joints shifted by whole turns where that brings them in, the
/// error re-checked), else projected into them and descended from once more. Returns the best
/// point within the limits; `iterations` grows by every descent's.
Descent descend_from(const Kernels& kernels, const Goal& goal, const VectorXd& s,
                     const JointLimits& limits, const IkOptions& options, int& iterations) {
  Descent best = descend(kernels, goal, s, limits, options);
  iterations += best.iterations;
  if (best.error <= options.tolerance || !has_limits(limits)) return best;
  const Descent free = descend(kernels, goal, s, JointLimits{}, options);
  iterations += free.iterations;
  if (free.error > options.tolerance) return best;
  Descent turned;
  turned.q = project(by_turns_into(free.q, limits), limits);
  turned.error = goal.error(kernels, turned.q).norm();
  if (turned.error < best.error) best = turned;
  if (best.error <= options.tolerance) return best;
  Descent again = descend(kernels, goal, turned.q, limits, options);
  iterations += again.iterations;
  return again.error < best.error ? again : best;
}

/// The report of a numeric solution at q: residual and rotation error split (IkSolution).
IkSolution numeric_report(const Kernels& kernels, const Goal& goal, VectorXd q, int iterations,
                          bool converged, const IkOptions& options) {
  ensure_finite(q, "ik_numeric q");
  const VectorXd e = goal.error(kernels, q);
  const auto m = static_cast<Eigen::Index>(goal.goal.rows.size());
  IkSolution s;
  s.iterations = iterations;
  s.residual = e.head(m).stableNorm();  // finite for a target whose squared distance overflows
  if (goal.goal.rotation) s.rotation_error = e.tail<3>().norm();
  s.converged = converged;
  s.min_singular_value = min_singular_value(goal.jacobian(kernels, q));
  s.near_singular = s.min_singular_value < options.singular_threshold;
  s.branch = "numeric";
  s.q = std::move(q);
  return s;
}

void validate(const Kernels& kernels, const IkGoal& goal, const VectorXd& q0,
              const IkOptions& options) {
  validate(options);
  for (std::size_t i = 0; i < goal.rows.size(); ++i)
    if (goal.rows[i] < 0 || goal.rows[i] > 2 || (i > 0 && goal.rows[i] <= goal.rows[i - 1]))
      throw std::invalid_argument(
          "IK goal: position rows expected ascending among 0 (x), 1 (y), "
          "2 (z), got [" +
          vec(Eigen::Map<const Eigen::VectorXi>(goal.rows.data(),
                                                static_cast<Eigen::Index>(goal.rows.size()))
                  .cast<double>()) +
          "]");
  if (goal.rows.empty() && !goal.rotation)
    throw std::invalid_argument("IK goal: expected position rows or an orientation");
  require_size(goal.position, static_cast<Eigen::Index>(goal.rows.size()), "target",
               "task rows " + task_names(goal.rows));
  require_finite(goal.position, "target");
  if (goal.rotation) {
    const Matrix3d& R = *goal.rotation;
    if (!R.allFinite() || (R.transpose() * R - Matrix3d::Identity()).norm() > 1e-9 ||
        R.determinant() < 0)
      throw std::invalid_argument(
          "target orientation: expected a rotation matrix (orthonormal, "
          "det +1)");
  }
  require_state(kernels, q0, "q0");
  validate(options.limits, kernels.dof());
}

/// ik_numeric for any goal (see ik.hpp): q0, the restarts, a last patient descent.
IkSolution solve_goal(const Kernels& kernels, const Goal& goal, const VectorXd& q0,
                      const IkOptions& options) {
  const JointLimits& limits = options.limits;
  const VectorXd start = project(q0, limits);
  if (!std::isfinite(goal.error(kernels, start).norm()))
    throw std::runtime_error("inverse kinematics: the end point is not finite at the start q0 = " +
                             vec(start));
  Descent best;
  int iterations = 0, starts = 0;
  const auto consider = [&](Descent d) {
    if (d.error < best.error) best = std::move(d);
    return best.error <= options.tolerance;
  };
  const auto attempt = [&](const VectorXd& s) {
    ++starts;
    return consider(descend_from(kernels, goal, s, limits, options, iterations));
  };
  bool converged = attempt(start);
  if (!converged)
    for (const VectorXd& s : restart_points(kernels, goal, limits))
      if ((converged = attempt(s))) break;
  if (!converged) {  // the best descent may converge, if only linearly (near a singularity)
    Descent last = descend(kernels, goal, best.q, limits, options, true);
    iterations += last.iterations;
    converged = consider(std::move(last));
  }
  const double error = best.error;
  IkSolution s = numeric_report(kernels, goal, std::move(best.q), iterations, converged, options);
  if (!s.converged && options.require_convergence) {
    const bool limited = has_limits(limits);
    throw UnreachableTarget(
        std::string(goal.goal.rotation ? "pose" : "target") + " " + vec(goal.goal.position) +
            (goal.goal.rotation ? " (with its orientation)" : "") +
            " not reached by damped least squares from " + std::to_string(starts) +
            " starts (q0 = " + vec(q0) + ", then " + std::to_string(starts - 1) +
            " fixed-seed random configurations" + (limited ? " within the joint limits" : "") +
            "); best residual " + num(s.residual) + " m" +
            (goal.goal.rotation ? ", orientation error " + num(s.rotation_error) + " rad" : "") +
            " after " + std::to_string(iterations) +
            " iterations in all (the target may be outside the workspace" +
            (limited ? " or beyond the joint limits)" : ")"),
        error);
  }
  return s;
}

}  // namespace ik_detail

using namespace ik_detail;

Eigen::Vector3d rotation_vector(const Matrix3d& R) {
  const Eigen::AngleAxisd a(R);
  return a.angle() * a.axis();
}

Matrix3d rpy_rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rpy_angles(const Matrix3d& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  if (std::hypot(R(0, 0), R(1, 0)) < 1e-12)  // gimbal lock: roll and yaw share one axis
    return {0.0, pitch, std::atan2(-R(0, 1), R(1, 1))};
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

IkGoal pose_goal(const Eigen::Vector3d& position, const Matrix3d& rotation) {
  return {{0, 1, 2}, position, rotation};
}

IkGoal point_goal(const Model& model, const VectorXd& point) {
  require_position_task(model);
  return {model.task, point, std::nullopt};
}

IkSolution ik_numeric(const Kernels& kernels, const std::vector<int>& task, const VectorXd& target,
                      const VectorXd& q0, const IkOptions& options) {
  const int m = kernels.task_rows();
  if (static_cast<int>(task.size()) != m)
    throw std::invalid_argument("task has " + std::to_string(task.size()) +
                                " rows, expected the kernels' " + std::to_string(m));
  for (int row : task)
    if (row < 0 || row > 2)
      throw std::invalid_argument("task row " + std::to_string(row) + ": expected 0, 1 or 2");
  const IkGoal goal{task, target, std::nullopt};
  validate(kernels, goal, q0, options);
  return solve_goal(kernels, Goal{goal, true}, q0, options);
}

IkSolution ik_goal(const Kernels& kernels, const IkGoal& goal, const VectorXd& q0,
                   const IkOptions& options) {
  validate(kernels, goal, q0, options);
  return solve_goal(kernels, Goal{goal, false}, q0, options);
}

IkBranches ik_branches(const Model& model, const Kernels& kernels, const IkGoal& goal, int seeds,
                       IkOptions options) {
  if (kernels.dof() != model.dof())
    throw std::invalid_argument("inverse kinematics: the kernels (" + kernels.backend() +
                                ") do not match model '" + model.name + "'");
  if (seeds < 1)
    throw std::invalid_argument("IK seeds: expected 1 or more, got " + std::to_string(seeds));
  if (options.limits.lower.size() == 0 && options.limits.upper.size() == 0)
    options.limits = joint_limits(model);
  const int n = model.dof();
  validate(kernels, goal, VectorXd::Zero(n), options);
  const Goal g{goal, false};
  const std::vector<JointType> joints = joint_types(model);
  std::vector<VectorXd> starts = {middle_start(n, options.limits)};
  for (VectorXd& q : random_configurations(n, options.limits, seeds - 1))
    starts.push_back(std::move(q));
  IkBranches out;
  out.seeds = seeds;
  Descent best;
  for (const VectorXd& s : starts) {
    int iterations = 0;
    Descent d = descend_from(kernels, g, s, options.limits, options, iterations);
    d.q = wrapped(d.q, joints, options.limits);
    d.iterations = iterations;
    if (!(d.error <= options.tolerance)) {
      // The first descent is kept even when its error is not finite (a target so far away that
      // its distance overflows): "no solution" is reported from it.
      if (best.q.size() == 0 || d.error < best.error) best = std::move(d);
      continue;
    }
    const bool known = std::any_of(out.solutions.begin(), out.solutions.end(), [&](const auto& x) {
      return same_configuration(x.q, d.q, joints, options.same_tolerance);
    });
    if (!known)
      out.solutions.push_back(numeric_report(kernels, g, d.q, d.iterations, true, options));
  }
  std::sort(out.solutions.begin(), out.solutions.end(), [](const auto& a, const auto& b) {
    return std::lexicographical_compare(a.q.begin(), a.q.end(), b.q.begin(), b.q.end());
  });
  if (out.solutions.empty())
    out.best = numeric_report(kernels, g, best.q, best.iterations, false, options);
  return out;
}

}  // namespace dhgen
