// Inverse kinematics: inverse position, velocity and acceleration (docs/methods.md §3).
//
// Inverse position has five solvers; the first four return one report (IkSolution), the last
// a list of them (IkBranches):
//  - ik_planar2r: the closed form of the planar 2R, two branches named by the sign of q2;
//  - ik_puma3:    the closed form of the PUMA's first three joints (wrist centre), four
//                 branches, left/right arm x elbow up/down (definitions below);
//  - ik_numeric:  damped least squares (Levenberg–Marquardt) on the task rows of any arm,
//                 started from a configuration that selects the branch, within joint limits,
//                 with deterministic restarts when the descent from that start stalls;
//  - ik_goal:     the same for a position on some rows and, optionally, a full orientation
//                 (damped least squares on the SE(3) error: position error and the rotation
//                 vector of R_target R(q)ᵀ; docs/methods.md §3);
//  - ik_branches: every distinct solution that descents from a deterministic set of seeds
//                 find (`dhgen ik`).
// ik_solve dispatches among the first three by branch name. Inverse velocity and acceleration
// (q̇ = J⁻¹ u̇, q̈ = J⁻¹ (ü − J̇ q̇)) run on any Kernels backend, with the damped
// pseudo-inverse when J is not square or is near-singular.
//
// Errors: malformed input (wrong size, non-finite number, unknown branch name, a model a
// closed form does not fit) throws std::invalid_argument saying what was expected; a target
// outside the workspace throws UnreachableTarget saying how far outside. Nothing returns NaN:
// a target on a singular boundary is solved and flagged, and every output is checked finite.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernels.hpp"
#include "model.hpp"

namespace dhgen {

/// A target outside the workspace. `distance` (m) is how far outside: exact for the closed
/// forms (distance to the workspace), the best task-space residual for ik_numeric (an upper
/// bound on that distance: the best iterate is a reachable point within the limits; the
/// target may also be reachable and simply not found).
class UnreachableTarget : public std::runtime_error {
 public:
  UnreachableTarget(const std::string& message, double distance);
  double distance;
};

/// Planar 2R branches, by the sign of q2 (docs/methods.md §3): elbow-down q2 > 0, elbow-up q2 < 0.
enum class Branch2R { elbow_down, elbow_up };

/// PUMA first-three-joint branches (ik_puma3 defines arm side and elbow).
enum class Puma3Branch { left_up, left_down, right_up, right_down };

const char* to_string(Branch2R branch);     // "elbow-down", "elbow-up"
const char* to_string(Puma3Branch branch);  // "left-up", "left-down", "right-up", "right-down"
/// The branch a name denotes, or nullopt for any other string.
std::optional<Branch2R> parse_branch2r(const std::string& name);
std::optional<Puma3Branch> parse_puma3_branch(const std::string& name);

/// Joint limits, n each (rad or m); -inf / +inf where a joint has none. Empty: no limits.
struct JointLimits {
  Eigen::VectorXd lower, upper;
};
/// The limits a model file states (Link::q_min, q_max), infinite where it states none.
JointLimits joint_limits(const Model& model);

struct IkOptions {
  int max_iterations = 200;          // ik_numeric: Jacobian evaluations at most per descent
  double tolerance = 1e-12;          // ik_numeric: converged when |target - u(q)| <= this (m)
  double singular_threshold = 1e-4;  // near-singular when sigma_min(J) < this (m/rad)
  double boundary_tolerance = 1e-9;  // closed forms: a target this close (m) to a singular
                                     // boundary is flagged, and accepted up to this far outside
  bool require_convergence = true;   // ik_numeric: throw UnreachableTarget when not converged;
                                     // false returns the best iterate with converged = false
  JointLimits limits;                // ik_numeric: q is projected into these after every step;
                                     // ik_solve: closed-form solutions are checked against them
  double same_tolerance = 1e-6;      // ik_branches: two solutions whose joints all differ by
                                     // at most this (rad modulo 2 pi, or m) are one branch
};

/// Report of an inverse-position solve.
struct IkSolution {
  Eigen::VectorXd q;              // joint variables, n (closed forms: angles in [-pi, pi])
  int iterations = 0;             // Jacobian evaluations, summed over every descent ik_numeric
                                  // ran (0 for a closed form)
  double residual = 0;            // |target - u(q)| over the task rows (m); for a goal with an
                                  // orientation, over its position rows
  double rotation_error = 0;      // goal with an orientation: |rotation_vector(R_t R(q)ᵀ)|, the
                                  // angle (rad) between the target and the reached orientation
  bool converged = false;         // residual <= tolerance (closed forms: <= boundary_tolerance)
  double min_singular_value = 0;  // smallest singular value of the task Jacobian at q (m/rad)
  bool near_singular = false;     // min_singular_value < IkOptions::singular_threshold
  bool on_boundary = false;       // closed forms: target within boundary_tolerance of a
                                  // singular boundary of the workspace
  std::optional<double> boundary_distance;  // closed forms: distance (m) from the target to
                                            // the nearest singular boundary; none for ik_numeric
  std::string branch;                       // branch name (to_string), or "numeric"
};

/// Closed form of the planar 2R (docs/methods.md §3): with c2 = (x² + y² − a1² − a2²)/(2 a1 a2),
/// q2 = ± acos(c2) (+ elbow-down, − elbow-up) and
/// q1 = atan2(y, x) − atan2(a2 sin q2, a1 + a2 cos q2).
/// The workspace is the annulus |a1 − a2| <= r <= a1 + a2; both circles are singular (q2 = 0,
/// q2 = ±pi). Link lengths are read from the model, which must be two revolute standard-DH
/// rows with alpha = 0 and theta offsets 0, a1, a2 > 0, and task rows [x, y]; otherwise
/// std::invalid_argument.
IkSolution ik_planar2r(const NumericModel& model, const Eigen::Vector2d& target, Branch2R branch,
                       const IkOptions& options = {});

/// Closed form of the PUMA's first three joints: the wrist centre (the end point) at `target`
/// (base frame, m). The model must be four standard-DH rows — revolute, revolute, revolute,
/// fixed — with alpha1 = pi/2, alpha2 = 0, alpha3 = -pi/2, a1 = d3 = a4 = 0 (robots/puma3.yaml,
/// thesis table 2.3); h = d1, g = d2, k = a2, l = a3, f = d4 and the theta offsets are read
/// from it. With theta_i = q_i + offset_i, the wrist centre is
///     (x, y) = rho (cos th1, sin th1) + g (sin th1, -cos th1),   z = h + zeta,
///     rho  = k cos th2 + l cos th23 − f sin th23,   zeta = k sin th2 + l sin th23 + f cos th23,
/// a planar 2R (links k and L = sqrt(l² + f²), elbow angle phi = th3 + atan2(f, l)) in the
/// arm's vertical plane, offset by g along the shoulder axis z1. Inverse: rho = ±sqrt(x² + y²
/// − g²) (sign: arm), th1 = atan2(g x + rho y, rho x − g y), then the 2R closed form for
/// (rho, z − h) with cos phi = (rho² + zeta² − k² − L²)/(2 k L) (sign of sin phi: elbow).
///
/// Branches (derived here from the DH table; they are Lee & Ziegler's (1984) geometric ARM and
/// ELBOW indicators, stated for this table — the thesis's eqs. 2.32–2.48 were not available):
///  - arm: rho = x1 · p is the wrist centre's horizontal reach along x1, the axis of frame 1
///    perpendicular to the shoulder axis. Right arm: rho > 0, where a positive q2 raises the
///    wrist (dz/dq2 = rho); left arm: rho < 0. The thesis's pose q = 0 is left-arm (rho = −k − f).
///  - elbow: up when the elbow (origin of frame 2) lies above the line from the shoulder (origin
///    of frame 1) to the wrist centre, in the arm's vertical plane; down when below. In joint
///    terms: elbow-up <=> rho · (f sin q3 − l cos q3) < 0 for the thesis's offsets (the factor
///    f s3 − l c3 = L sin phi is the elbow term of det J, docs/methods.md §2).
/// The workspace is the spherical shell g² + (k − L)² <= |p − (0, 0, h)|² <= g² + (k + L)²
/// about the shoulder, minus the cylinder x² + y² < g² about z0. All three surfaces are
/// singular: the two spheres have the elbow stretched or folded (sin phi = 0, elbow branches
/// meet), the cylinder has rho = 0 (arm branches meet).
IkSolution ik_puma3(const NumericModel& model, const Eigen::Vector3d& target, Puma3Branch branch,
                    const IkOptions& options = {});

/// Damped least squares (Levenberg–Marquardt) on the task rows `task` (0 = x, 1 = y, 2 = z;
/// Model::task) of the end point: from q0, steps dq = Jᵀ (J Jᵀ + mu 1)⁻¹ (target − u(q)),
/// capped at |dq| <= 0.5 (rad or m; a trust region, so that a near-singular J cannot throw q
/// across the range onto a limit) and projected into options.limits, with mu (m²) lowered
/// after a step that reduces the residual and raised (the step retried, shorter and nearer
/// steepest descent) after one that does not: the residual decreases at every step. A joint
/// at a limit that the descent direction Jᵀ e pushes past is held for that step (its column
/// of J dropped). A descent ends when converged, after options.max_iterations Jacobian
/// evaluations, when no step decreases the residual, or when the residual falls by less than
/// 10 % in 10 iterations (a limit or a saddle holds it).
///
/// When the descent from q0 does not converge, ik_numeric tries, in order:
///  1. an unconstrained descent from the same start. If it converges, its solution is accepted
///     when it lies within the limits after shifting joints by whole turns (2 pi) where that
///     brings them in (the residual is re-checked, so a shifted prismatic joint is never
///     accepted); otherwise it is projected into the limits and descended from again;
///  2. the same from up to 8 restarts: of 256 fixed-seed random configurations within the
///     limits (within [-pi, pi] where a joint has none), those whose end points lie nearest
///     the target, nearest first;
///  3. a last descent from the best iterate, without the 10 % rule (it may converge slowly,
///     near a singularity).
/// The result always lies within the limits. The start selects the branch when the descent
/// from it converges; otherwise the branch is whichever restart converged. No clock or global
/// random state is involved: the same call gives the same result. q is not wrapped.
/// IkSolution::iterations sums every descent. Throws UnreachableTarget (the best residual and
/// how many starts were tried) when nothing converges, unless options.require_convergence is
/// false, which returns the best iterate with converged = false.
IkSolution ik_numeric(const Kernels& kernels, const std::vector<int>& task,
                      const Eigen::VectorXd& target, const Eigen::VectorXd& q0,
                      const IkOptions& options = {});

/// What ik_goal drives the end point to: its position on `rows` (0 = x, 1 = y, 2 = z, ascending;
/// may be empty when an orientation is given) and, when `rotation` is set, its orientation, a
/// rotation matrix in the base frame (fk's out[3..11]).
struct IkGoal {
  std::vector<int> rows;
  Eigen::VectorXd position;                 // one value per row (m)
  std::optional<Eigen::Matrix3d> rotation;  // orthonormal, det +1 (checked to 1e-9)
};

/// A full pose: rows x, y, z and the orientation.
IkGoal pose_goal(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation);
/// A point on the model's task rows (which must all be position rows, else
/// std::invalid_argument naming the angular row).
IkGoal point_goal(const Model& model, const Eigen::VectorXd& point);

/// log(R)^∨: the rotation vector (unit axis times angle in [0, π], rad) of a rotation matrix.
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R);
/// R = Rz(yaw) Ry(pitch) Rx(roll): roll about the base x axis first, then pitch about the base y,
/// then yaw about the base z (fixed axes; URDF's rpy). Angles in rad.
Eigen::Matrix3d rpy_rotation(double roll, double pitch, double yaw);
/// (roll, pitch, yaw) of R, inverse of rpy_rotation with pitch in [-π/2, π/2] and roll, yaw in
/// (-π, π]; at pitch = ±π/2 (gimbal lock) roll is 0.
Eigen::Vector3d rpy_angles(const Eigen::Matrix3d& R);

/// ik_numeric for an IkGoal: the same descents, restarts and report, on the error
/// e(q) = [position rows: target − u(q);  orientation: rotation_vector(R_target R(q)ᵀ)]
/// (m and rad in one vector; converged when |e| <= options.tolerance) with the matching rows of
/// the geometric Jacobian (the angular rows are the rotation vector's rate to first order in the
/// error). IkSolution::residual is the position part of |e|, rotation_error the orientation
/// part. Needs the fk and jacobian_geometric kernels only, not the model's task rows.
IkSolution ik_goal(const Kernels& kernels, const IkGoal& goal, const Eigen::VectorXd& q0,
                   const IkOptions& options = {});

/// The solution branches that ik_branches finds.
struct IkBranches {
  std::vector<IkSolution> solutions;  // converged, pairwise distinct (IkOptions::same_tolerance,
                                      // revolute joints modulo 2 pi), sorted by q; revolute
                                      // joints in (-pi, pi] where that is within the limits
  IkSolution best;                    // when `solutions` is empty: the least-error point found
                                      // (converged = false), within the limits
  int seeds = 0;                      // starts tried
};

/// Multi-start numeric IK: from `seeds` deterministic starts — the numeric branch's default start
/// (ik_solve), then seeds − 1 fixed-seed random configurations within the joint limits — the
/// descents of ik_numeric (without its restarts); every converged end point that no earlier one
/// matches is a branch. options.limits, when empty, become the file's joint limits. A goal
/// that none of them reaches gives no solutions and the best point found, never a NaN. The
/// PUMA 560 has up to 8 pose solutions (left/right arm, elbow up/down, wrist flipped or not);
/// multi-start finds the branches whose basins the seeds hit, so more seeds find more.
IkBranches ik_branches(const Model& model, const Kernels& kernels, const IkGoal& goal,
                       int seeds = 64, IkOptions options = {});

/// Dispatcher (for a model whose task rows are all position rows; an angular one throws
/// std::invalid_argument, as it does for IkSolver). `branch` is a closed-form branch name — "elbow-down"/"elbow-up" (ik_planar2r),
/// "left-up"/"left-down"/"right-up"/"right-down" (ik_puma3) — or "numeric" (ik_numeric from
/// q0; q0 empty means the middle of each joint's range, 0 where a limit is infinite). The
/// model is evaluated at its parameter values (Parameter::value; with_parameters changes
/// them), so `kernels` must be built with those too. options.limits, when empty, become the file's
/// joint limits; a closed-form solution outside them throws std::out_of_range naming the joint (use
/// "numeric" there). Unknown branch names throw std::invalid_argument listing the valid ones
/// (ik_branch_names).
IkSolution ik_solve(const Model& model, const Kernels& kernels, const Eigen::VectorXd& target,
                    const std::string& branch, const Eigen::VectorXd& q0 = {},
                    IkOptions options = {});

/// ik_solve prepared once for many targets (workspace maps): the model is evaluated and its
/// structure checked at construction, and a closed-form solve allocates nothing. solve() gives
/// the same q as ik_solve on the same branch (the same formulas), but none of its report:
/// it returns false instead of throwing when the target is unreachable or the solution is
/// outside the joint limits. The "numeric" branch runs ik_numeric from `q0` (ik_solve's
/// default start when empty) for every target. Thread-safe: solve() is const.
class IkSolver {
 public:
  IkSolver(const Model& model, const Kernels& kernels, const std::string& branch,
           const Eigen::VectorXd& q0 = {}, IkOptions options = {});
  ~IkSolver();
  IkSolver(IkSolver&&) noexcept;
  /// q (dof() values) for `target` (task rows of the model); false when unreachable.
  bool solve(const double* target, double* q) const;
  /// The same with sin q and cos q (dof() values each) as well, for the kernels' `_sincos`
  /// entry points: the planar 2R's closed form has them without evaluating a sine or cosine
  /// (within an ulp or two of sin q, cos q), the other branches evaluate them all at once
  /// (templates/abi/kernel_sincos.h).
  bool solve(const double* target, double* q, double* sin_q, double* cos_q) const;
  const std::string& branch() const { return branch_; }
  /// What solve() computes a planar 2R's closed form from, for solving many targets lane by
  /// lane with the same operations (analysis/map_lanes.cpp); empty on the other branches.
  struct Planar2R {
    double a1, a2, tolerance;
    bool elbow_down;
    double lower[2], upper[2];  // the joint limits
  };
  std::optional<Planar2R> planar_2r() const;

 private:
  struct Impl;
  std::string branch_;
  std::unique_ptr<Impl> impl_;
};

/// Branch names ik_solve accepts for `model`: its closed-form branches, if a closed form fits
/// it, then "numeric".
std::vector<std::string> ik_branch_names(const Model& model);

struct RateOptions {
  double singular_threshold = 1e-4;  // near-singular when sigma_min(J) < this (m/rad)
  double max_damping = 1e-2;         // damping lambda at sigma_min = 0 (m/rad)
};

/// Joint rates from task rates, and how they were obtained.
struct JointRates {
  Eigen::VectorXd rates;          // n: qd (inverse_velocity) or qdd (inverse_acceleration)
  bool pseudo_inverse = false;    // J is not square: minimum-norm (least-squares) solution
  bool near_singular = false;     // min_singular_value < singular_threshold: damped
  double min_singular_value = 0;  // smallest of the min(m, n) singular values of J (m/rad)
  double damping = 0;             // lambda of the damped inverse; 0 when J is well conditioned
};

/// q̇ = J⁺ u̇ (docs/methods.md §3), J the m x n task Jacobian at q, ud m task rates (m/s). Through
/// the SVD J = U S Vᵀ, J⁺ = V diag(s / (s² + lambda²)) Uᵀ: the inverse (square J) or the
/// minimum-norm pseudo-inverse (non-square) when sigma_min >= singular_threshold, and the
/// damped one with lambda² = max_damping² (1 − (sigma_min / threshold)²) below it
/// (Nakamura & Hanafusa 1986), which stays finite at a singularity.
JointRates inverse_velocity(const Kernels& kernels, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& ud, const RateOptions& options = {});

/// q̈ = J⁺ (ü − J̇ q̇) (docs/methods.md §3), with J⁺ as in inverse_velocity; udd m task
/// accelerations (m/s²).
JointRates inverse_acceleration(const Kernels& kernels, const Eigen::VectorXd& q,
                                const Eigen::VectorXd& qd, const Eigen::VectorXd& udd,
                                const RateOptions& options = {});

}  // namespace dhgen
