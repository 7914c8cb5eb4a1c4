// What the files of inverse kinematics share (ik.cpp: checks, rates and the solver;
// ik_closed_form.cpp: the planar 2R and PUMA-3 closed forms; ik_numeric.cpp: the numeric
// descents). Internal to the runtime.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "analysis/ik.hpp"
#include "ik_subchain.hpp"
#include "kernels/numeric_reference.hpp"

namespace dhgen::ik_detail {

constexpr double pi = 3.14159265358979323846;
constexpr double structure_tol = 1e-12;  // exact-zero and exact-twist checks on model values
constexpr double inf = std::numeric_limits<double>::infinity();

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::VectorXd;

/// Six significant digits, as in every message.
std::string num(double x);
std::string vec(const VectorXd& v);
/// Angle in (-pi, pi] (kernel_ik.h's).
inline double wrap(double angle) { return ik::wrap(angle); }
void require_size(const VectorXd& v, Eigen::Index n, const std::string& what,
                  const std::string& expected);
void require_finite(const VectorXd& v, const std::string& what);
/// Guards the promise that nothing returns NaN: a non-finite result is a bug or a kernel fault.
void ensure_finite(const VectorXd& v, const std::string& what);
bool near(double value, double expected);
std::string task_names(const std::vector<int>& task);
double min_singular_value(const MatrixXd& J);
/// End-point position on the task rows.
VectorXd task_position(const Kernels& kernels, const std::vector<int>& task, const VectorXd& q);
void validate(const IkOptions& o);
/// Checks limits against n joints; empty limits mean none.
void validate(const JointLimits& limits, int n);
VectorXd project(const VectorXd& q, const JointLimits& limits);
/// J⁺ rhs through the SVD, damped below the singular threshold (see inverse_velocity).
JointRates damped_solve(const MatrixXd& J, const VectorXd& rhs, const RateOptions& options);
void require_state(const Kernels& kernels, const VectorXd& q, const char* name);
void require_task_vector(const Kernels& kernels, const VectorXd& u, const char* name);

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
    if (goal.rotation)
      e.tail<3>() =
          rotation_vector(*goal.rotation * Eigen::Map<const Matrix3d>(out + 3).transpose());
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

/// `closed_form` names the arm in messages ("planar 2R").
void require_fit(const std::string& mismatch, const char* closed_form, const NumericModel& m);
/// The report of a closed-form solution, checked on the numeric reference model.
IkSolution closed_form_report(const NumericModel& model, VectorXd q, const VectorXd& target,
                              const char* branch, double boundary_distance,
                              const IkOptions& options);
/// Where ik_numeric's descents stop: q (within the limits the descent kept), its residual
/// |target - u(q)| (m) and the Jacobian evaluations it took.
struct Descent {
  VectorXd q;
  double error = inf;
  int iterations = 0;
};

constexpr double ik_max_step = 0.5;  // trust region: |dq| (rad or m) of one step at most

constexpr int ik_restarts = 8;  // restarts after q0 before ik_numeric gives up: the

constexpr int ik_samples = 256;  // nearest to the target of this many random samples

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
                const JointLimits& limits, const IkOptions& options, bool patient = false);
/// q with every entry outside its limits shifted by the whole number of turns (2 pi) that
/// brings it inside, where one does; the other entries unchanged. (Meant for revolute joints;
/// the caller checks the residual afterwards, which a shifted prismatic joint would spoil.)
VectorXd by_turns_into(VectorXd q, const JointLimits& limits);
/// `count` fixed-seed random configurations, uniform within the limits (a joint with an
/// infinite limit draws from a 2 pi interval at its finite limit, or from [-pi, pi] when both
/// are infinite). mt19937_64 and the conversion to [0, 1) are fully specified
/// (std::uniform_real_distribution is not), so the samples are the same everywhere.
std::vector<VectorXd> random_configurations(int n, const JointLimits& limits, int count);
/// Starts for ik_numeric after q0: of ik_samples random_configurations, the ik_restarts whose
/// end points lie nearest the goal, nearest first.
std::vector<VectorXd> restart_points(const Kernels& kernels, const Goal& goal,
                                     const JointLimits& limits);
bool has_limits(const JointLimits& limits);
/// The descents of ik_numeric from one start `s`: within the limits; when that stalls and the
/// joints are limited, an unconstrained descent from the same start, whose solution is accepted
/// if it lies within the limits (joints shifted by whole turns where that brings them in, the
/// error re-checked), else projected into them and descended from once more. Returns the best
/// point within the limits; `iterations` grows by every descent's.
Descent descend_from(const Kernels& kernels, const Goal& goal, const VectorXd& s,
                     const JointLimits& limits, const IkOptions& options, int& iterations);
/// The report of a numeric solution at q: residual and rotation error split (IkSolution).
IkSolution numeric_report(const Kernels& kernels, const Goal& goal, VectorXd q, int iterations,
                          bool converged, const IkOptions& options);
void validate(const Kernels& kernels, const IkGoal& goal, const VectorXd& q0,
              const IkOptions& options);
/// ik_numeric for any goal (see ik.hpp): q0, the restarts, a last patient descent.
IkSolution solve_goal(const Kernels& kernels, const Goal& goal, const VectorXd& q0,
                      const IkOptions& options);

/// Revolute joints wrapped into (-pi, pi] where that stays within the limits.
VectorXd wrapped(VectorXd q, const std::vector<JointType>& joints, const JointLimits& limits);
/// Whether a and b are the same configuration: revolute joints modulo 2 pi.
bool same_configuration(const VectorXd& a, const VectorXd& b, const std::vector<JointType>& joints,
                        double tolerance);
std::vector<JointType> joint_types(const Model& model);
/// The default start of the numeric branch: mid-range where both limits are finite, 0 elsewhere.
VectorXd middle_start(int n, const JointLimits& limits);
/// The model's position task rows, or std::invalid_argument when it has angular ones (the
/// target of ik_solve and IkSolver is a point on the task rows).
void require_position_task(const Model& model);

}  // namespace dhgen::ik_detail
