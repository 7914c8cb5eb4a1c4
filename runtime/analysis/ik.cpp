#include "analysis/ik.hpp"
#include "text.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "analysis/fast_atan2.hpp"
#include "kernel_sincos.h"
#include "kernels/numeric_reference.hpp"

namespace dhgen {

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double structure_tol = 1e-12;  // exact-zero and exact-twist checks on model values
constexpr double inf = std::numeric_limits<double>::infinity();

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::VectorXd;

/// Six significant digits, as in every message.
std::string num(double x) { return significant(x); }

std::string vec(const VectorXd& v) { return "(" + join_numbers(v) + ")"; }

/// Angle in (-pi, pi].
double wrap(double angle) {
  const double w = std::remainder(angle, 2 * pi);
  return w <= -pi ? w + 2 * pi : w;
}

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
  std::string s;
  for (int row : task) s += (s.empty() ? "" : ", ") + std::string(axis_name(row));
  return s;
}

/// IkGoal as the descents use it: `task_rows` when its rows are the kernels' task rows (all of
/// them, positions only), so that the task Jacobian kernel serves; else rows of the geometric
/// Jacobian.
struct Goal {
  const IkGoal& goal;
  bool task_rows = false;

  int size() const { return static_cast<int>(goal.rows.size()) + (goal.rotation ? 3 : 0); }

  VectorXd error(const Kernels& kernels, const VectorXd& q) const {
    double out[12];
    kernels.fk(q.data(), out);
    VectorXd e(size());
    const int m = static_cast<int>(goal.rows.size());
    for (int i = 0; i < m; ++i) e[i] = goal.position[i] - out[goal.rows[i]];
    if (goal.rotation) e.tail<3>() = rotation_vector(*goal.rotation * Eigen::Map<const Matrix3d>(out + 3).transpose());
    return e;
  }

  /// de/dq up to sign (de = -J dq): position rows of J, then the angular rows (the rotation
  /// vector's derivative is the angular velocity to first order in the error).
  MatrixXd jacobian(const Kernels& kernels, const VectorXd& q) const {
    if (task_rows) return kernels.J(q);
    const MatrixXd G = kernels.Jgeo(q);
    MatrixXd J(size(), G.cols());
    const int m = static_cast<int>(goal.rows.size());
    for (int i = 0; i < m; ++i) J.row(i) = G.row(goal.rows[i]);
    if (goal.rotation) J.bottomRows<3>() = G.bottomRows<3>();
    return J;
  }
};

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
                                Branch2R branch, double* sin_q = nullptr,
                                double* cos_q = nullptr) {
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

/// Where a wrist-centre target lies relative to the PUMA-3 workspace (ik_puma3).
struct Puma3Place {
  bool inside = false;
  double to_outer = 0, to_inner = 0, boundary = 0;  // distances (m); boundary: the least
};

/// The PUMA-3 closed form's lengths (ik.hpp: h, g, k, l, f, L, beta) and offsets.
struct Puma3Geometry {
  double h, g, k, l, f, L, beta, offset[3];
  explicit Puma3Geometry(const NumericModel& model)
      : h(model.links[0].d),
        g(model.links[1].d),
        k(model.links[1].a),
        l(model.links[2].a),
        f(model.links[3].d),
        L(std::hypot(l, f)),
        beta(std::atan2(f, l)),
        offset{model.links[0].theta, model.links[1].theta, model.links[2].theta} {}

  // Workspace in the meridian half-plane (r, w) = (|p_xy|, z − h): the shell
  // inner <= |(r, w)| <= outer with r >= |g|, minus the cylinder r < |g|.
  Puma3Place place(const Eigen::Vector3d& target) const {
    const double r = std::hypot(target.x(), target.y()), w = target.z() - h, c = std::abs(g);
    const double outer = std::hypot(g, k + L), inner = std::hypot(g, k - L);
    Puma3Place p;
    p.to_outer = arc_distance(r, w, outer, c);
    p.to_inner = arc_distance(r, w, inner, c);
    const double to_cylinder =
        std::hypot(r - c, std::abs(w) - std::clamp(std::abs(w), std::abs(k - L), k + L));
    p.boundary = std::min({p.to_outer, p.to_inner, to_cylinder});
    const double radius = std::hypot(r, w);
    p.inside = r >= c && radius >= inner && radius <= outer;
    return p;
  }

  Eigen::Vector3d angles(const Eigen::Vector3d& target, Puma3Branch branch) const {
    const bool right = branch == Puma3Branch::right_up || branch == Puma3Branch::right_down;
    const bool up = branch == Puma3Branch::left_up || branch == Puma3Branch::right_up;
    const double arm = right ? 1.0 : -1.0;
    const double r = std::hypot(target.x(), target.y()), w = target.z() - h;
    const double rho2 = std::max(0.0, r * r - g * g), rho = arm * std::sqrt(rho2);
    const double th1 =
        std::atan2(g * target.x() + rho * target.y(), rho * target.x() - g * target.y());
    // Planar 2R (k, L) in the arm plane; elbow-up <=> rho sin(phi) < 0 (see ik.hpp).
    const double cos_phi = std::clamp((rho2 + w * w - k * k - L * L) / (2 * k * L), -1.0, 1.0);
    const double sin_phi = (up ? -arm : arm) * std::sqrt(1 - cos_phi * cos_phi);
    const double th2 = std::atan2(w, rho) - std::atan2(L * sin_phi, k + L * cos_phi);
    const double th3 = std::atan2(sin_phi, cos_phi) - beta;
    return Eigen::Vector3d(wrap(th1 - offset[0]), wrap(th2 - offset[1]), wrap(th3 - offset[2]));
  }
};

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

/// Where ik_numeric's descents stop: q (within the limits the descent kept), its residual
/// |target - u(q)| (m) and the Jacobian evaluations it took.
struct Descent {
  VectorXd q;
  double error = inf;
  int iterations = 0;
};

constexpr double ik_max_step = 0.5;  // trust region: |dq| (rad or m) of one step at most
constexpr int ik_restarts = 8;       // restarts after q0 before ik_numeric gives up: the
constexpr int ik_samples = 256;      // nearest to the target of this many random samples
constexpr int ik_stall_window = 10;  // a descent whose residual falls by less than 10 % in
                                     // this many iterations is abandoned (a saddle or a limit
                                     // holds it, or it converges only linearly)

/// Levenberg–Marquardt from `start` (projected into `limits`; empty: none), mu in m² (the task
/// Jacobian's J Jᵀ is O(reach²)). Each step is capped at ik_max_step and accepted only when
/// the residual of the projected point decreases; otherwise mu rises (the step shrinks and
/// turns towards steepest descent) and the step is retried. Stops when converged, after
/// options.max_iterations Jacobian evaluations, when no step decreases the residual, or when
/// the residual falls by less than 10 % in ik_stall_window iterations (`patient`: by nothing).
Descent descend(const Kernels& kernels, const Goal& goal, const VectorXd& start,
                const JointLimits& limits, const IkOptions& options, bool patient = false) {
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
  VectorXd gain(s.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const double denominator = s[i] * s[i] + out.damping * out.damping;
    gain[i] = denominator > 0 ? s[i] / denominator : 0.0;
  }
  out.rates = svd.matrixV() * gain.asDiagonal() * (svd.matrixU().transpose() * rhs);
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

}  // namespace

UnreachableTarget::UnreachableTarget(const std::string& message, double distance)
    : std::runtime_error(message), distance(distance) {}

const char* to_string(Branch2R branch) {
  return branch == Branch2R::elbow_down ? "elbow-down" : "elbow-up";
}

const char* to_string(Puma3Branch branch) {
  switch (branch) {
    case Puma3Branch::left_up: return "left-up";
    case Puma3Branch::left_down: return "left-down";
    case Puma3Branch::right_up: return "right-up";
    case Puma3Branch::right_down: return "right-down";
  }
  return "";
}

std::optional<Branch2R> parse_branch2r(const std::string& name) {
  for (Branch2R b : {Branch2R::elbow_down, Branch2R::elbow_up})
    if (name == to_string(b)) return b;
  return std::nullopt;
}

std::optional<Puma3Branch> parse_puma3_branch(const std::string& name) {
  for (Puma3Branch b : {Puma3Branch::left_up, Puma3Branch::left_down, Puma3Branch::right_up,
                        Puma3Branch::right_down})
    if (name == to_string(b)) return b;
  return std::nullopt;
}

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

namespace {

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
      throw std::invalid_argument("IK goal: position rows expected ascending among 0 (x), 1 (y), "
                                  "2 (z), got [" + vec(Eigen::Map<const Eigen::VectorXi>(
                                      goal.rows.data(), static_cast<Eigen::Index>(goal.rows.size()))
                                                         .cast<double>()) + "]");
  if (goal.rows.empty() && !goal.rotation)
    throw std::invalid_argument("IK goal: expected position rows or an orientation");
  require_size(goal.position, static_cast<Eigen::Index>(goal.rows.size()), "target",
               "task rows " + task_names(goal.rows));
  require_finite(goal.position, "target");
  if (goal.rotation) {
    const Matrix3d& R = *goal.rotation;
    if (!R.allFinite() || (R.transpose() * R - Matrix3d::Identity()).norm() > 1e-9 ||
        R.determinant() < 0)
      throw std::invalid_argument("target orientation: expected a rotation matrix (orthonormal, "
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
    const double d = joints[i] == JointType::revolute ? std::remainder(a[i] - b[i], 2 * pi)
                                                      : a[i] - b[i];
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
          "--point) needs position rows only; use `dhgen ik --pose` for a full pose");
}

}  // namespace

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
  if (seeds < 1) throw std::invalid_argument("IK seeds: expected 1 or more, got " +
                                             std::to_string(seeds));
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
  std::optional<Branch2R> planar;  // closed forms: the branch and the model's lengths
  std::optional<Puma3Branch> puma;
  double a1 = 0, a2 = 0;
  std::optional<Puma3Geometry> geometry;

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
  impl_.reset(new Impl{kernels, model.task, options, q0, {}, {}, 0, 0, {}});
  const NumericModel numeric = evaluate_model(model);
  if (branch == "numeric") {
    if (q0.size() != 0) {
      require_state(kernels, q0, "q0");
      return;
    }
    impl_->q0 = middle_start(model.dof(), options.limits);  // as ik_solve
  } else if ((impl_->planar = parse_branch2r(branch))) {
    require_fit(planar2r_mismatch(numeric), "planar 2R", numeric);
    impl_->a1 = numeric.links[0].a;
    impl_->a2 = numeric.links[1].a;
  } else if ((impl_->puma = parse_puma3_branch(branch))) {
    require_fit(puma3_mismatch(numeric), "PUMA first-three-joint", numeric);
    impl_->geometry.emplace(numeric);
  } else {
    throw std::invalid_argument("unknown IK branch '" + branch + "' for model '" + model.name +
                                "'; expected one of: " + join(ik_branch_names(model)));
  }
}

IkSolver::~IkSolver() = default;
IkSolver::IkSolver(IkSolver&&) noexcept = default;

bool IkSolver::solve(const double* target, double* q) const {
  return solve(target, q, nullptr, nullptr);
}

bool IkSolver::solve(const double* target, double* q, double* sin_q, double* cos_q) const {
  const Impl& s = *impl_;
  const double tolerance = s.options.boundary_tolerance;
  if (s.planar) {
    const Eigen::Vector2d t(target[0], target[1]);
    const double r = t.norm();
    if (r - (s.a1 + s.a2) > tolerance || std::abs(s.a1 - s.a2) - r > tolerance) return false;
    Eigen::Map<Eigen::Vector2d>{q} = planar2r_angles(s.a1, s.a2, t, *s.planar, sin_q, cos_q);
    return s.within_limits(q);
  }
  if (sin_q) {
    const bool reached = solve(target, q, nullptr, nullptr);
    trig::sincos(s.kernels.dof(), q, sin_q, cos_q);
    return reached;
  }
  if (s.puma) {
    const Eigen::Vector3d t(target[0], target[1], target[2]);
    const Puma3Place place = s.geometry->place(t);
    if (!place.inside && place.boundary > tolerance) return false;
    Eigen::Map<Eigen::Vector3d>{q} = s.geometry->angles(t, *s.puma);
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
