// Kinematic and dynamic manipulability at one configuration (docs/methods.md §5, §6): Yoshikawa's
// measure, condition numbers, the velocity ellipse/ellipsoid, Ma & Angeles' dynamic
// conditioning index, Yoshikawa's acceleration ellipse/ellipsoid and its gravity shift
// (Chiacchio et al. 1992), each by the eigen procedure and by sampling (2 or 3 task rows).
//
// Every ellipse here is the image of a unit sphere under a linear map G (m x k): the velocity
// ellipse of ‖q̇‖ = 1 under G = J, the acceleration ellipse of ‖τ̃‖ = 1 under G = J M^-1. Its
// semi-axes are the singular values of G and its axes the left singular vectors, which is the
// eigen procedure on the shape matrix A = (G Gᵀ)^-1 (eigenvalues λ, semi-axes λ^-1/2) without
// forming the inverse, so a singular J gives a zero semi-axis instead of an infinite λ.
//
// Task rows and joints can be reduced (docs/methods.md §5: the vertical plane of a spatial arm with
// q1 fixed uses rows x, z and joints 2, 3): J, M and g are cut to the selected rows and
// columns; unselected joints keep their values in q and do not move.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <utility>
#include <vector>

#include "kernels.hpp"
#include "model.hpp"

namespace dhgen {

/// The task rows and joints an analysis looks at.
struct Selection {
  std::vector<int> rows;    // indices into the kernels' task rows, in ascending x, y, z, wx, wy,
                            // wz order
  std::vector<int> joints;  // 0-based joint indices, ascending
  int angular_rows = 0;     // how many of `rows`, the last ones, are angular (wx, wy, wz)
};

/// Rows of `model.task` that hold `axes` (0 = x, 1 = y, 2 = z, 3-5 = wx, wy, wz), and `joints`
/// (0-based); empty means every task row resp. every joint. Rows come out ordered x, y, z, wx,
/// wy, wz whatever the order of `axes` or of the model's task, which is what the sign rule and
/// the angles below assume.
/// Throws std::invalid_argument naming the axis or joint that the model does not have, or a
/// repeated one.
Selection make_selection(const Model& model, const std::vector<int>& axes = {},
                         const std::vector<int>& joints = {});

/// An ellipse (m = 2) or ellipsoid (m = 3): the image of the unit sphere under a map G.
struct Ellipsoid {
  Eigen::VectorXd semi_axes;  // m, major first (the singular values of G, zero-padded)
  Eigen::MatrixXd axes;       // m x m; column i is the unit axis of semi_axes(i), sign rule applied
  /// m = 2: {ψ}, the line angle of the major axis in [0, π) from the first row's axis towards
  /// the second's, atan2 of the axis reduced into [0, π); the major axis is then (cos ψ, sin ψ)
  /// to rounding (its sign follows ψ exactly: second component >= 0, first > 0 when the second
  /// is 0, even where canonical_axis's 1e-12 tie threshold would decide otherwise).
  /// m = 3: {Ψx, Ψy, Ψz} = acos of the major axis's components. m = 1: empty.
  Eigen::VectorXd angles;
  double kappa_r = 0;  // minor / major semi-axis (σ_min/σ_max of G); 0 when G = 0
};

/// Eigen procedure (docs/methods.md §5): semi-axes, axes and angles of the image of ‖x‖ = 1 under
/// G. Rows of G are task rows in x, y, z order (Selection::rows).
Ellipsoid ellipsoid_of_map(const Eigen::MatrixXd& G);

/// The deterministic sign of an axis (docs/methods.md §5): flips `v` so that its first non-zero
/// component in the order y, x, z is positive. For two rows (a plane) the second row plays the
/// part of y: order (second, first). |component| <= 1e-12 counts as zero.
Eigen::VectorXd canonical_axis(const Eigen::VectorXd& v);

/// Numeric procedure (docs/methods.md §5, §6): the semi-axes of the image of ‖x‖ = 1 under an
/// m x k map G, m = 2 or 3, from extreme norms over samples of a unit circle (m = 2, `samples`
/// equally spaced angles) or unit sphere (m = 3: the major axis is the largest norm over a
/// Fibonacci sphere of `samples` points, the middle one the largest over `samples` points of
/// the great circle orthogonal to the major's argument, the minor the smallest norm seen).
/// Which norms are sampled depends on the shape of G:
///  - square (k = m): the thesis's procedure, ‖G x‖ over unit joint-space x (q̇ or τ̃);
///  - any other k: the support function ‖Gᵀ u‖ = max over ‖x‖ = 1 of uᵀ G x over unit task
///    directions u (the same sample sets, now in task space), whose maximum is σ_max, minimum
///    σ_min (0 when k < m) and, for m = 3, maximum over the great circle orthogonal to the
///    argmax the middle singular value. This covers the PUMA 560's 3 x 6 J, the Panda, and
///    reduced rows without reduced joints.
/// Returns m values, major first, comparable with Ellipsoid::semi_axes; an empty vector when
/// m is not 2 or 3. `samples` <= 0 chooses the default (3600 circle, 40000 sphere).
Eigen::VectorXd sampled_semi_axes(const Eigen::MatrixXd& G, int samples = 0);

/// Default sample counts of sampled_semi_axes.
constexpr int default_circle_samples = 3600;
constexpr int default_sphere_samples = 40000;

/// Condition numbers of the velocity shape matrix A = (J Jᵀ)^-1 (docs/methods.md §5).
struct Conditioning {
  double sigma_max = 0, sigma_min = 0;  // extreme singular values of J (m of them, zero-padded)
  double w = 0;                         // Yoshikawa: sqrt(det(J Jᵀ)) = product of singular values
  /// κ = ‖A‖‖A^-1‖ in the 2-norm, (σ_max/σ_min)², and Frobenius, sqrt(Σσ⁴ Σσ^-4); absent when
  /// J is singular (they are infinite). Note κ_2 is the square of J's own condition number.
  std::optional<double> kappa_2, kappa_F;
  double kappa_r = 0;     // the thesis's κ_r = σ_min/σ_max of J, in [0, 1]
  bool singular = false;  // σ_min <= singular_ratio σ_max: rank-deficient to rounding
};

/// σ_min/σ_max at or below which J counts as singular (rounding level of the kernels).
constexpr double singular_ratio = 1e-10;

Conditioning conditioning(const Eigen::MatrixXd& J);

/// A planar 2R arm's elbow angle q2 in (0, π) where κ_r of J(q1, q2) is largest, and that
/// κ_r (independent of q1): a scan in steps of 0.01 rad, then golden-section refinement to 1e-10.
std::pair<double, double> best_kappa_r(const Kernels& kernels, double q1);

/// Velocity shape matrix A = (J Jᵀ)^-1: the ellipse is u̇ᵀ A u̇ = 1. Throws std::domain_error
/// when J is singular.
Eigen::MatrixXd velocity_shape(const Eigen::MatrixXd& J);

/// The acceleration map J M^-1 (m x k) of ũ = J M^-1 τ̃ (docs/methods.md §6). Throws
/// std::domain_error when M is not positive definite (then no acceleration ellipse exists).
Eigen::MatrixXd acceleration_map(const Eigen::MatrixXd& J, const Eigen::MatrixXd& M);

/// Acceleration shape matrix, general form B = (J M^-1 M^-ᵀ Jᵀ)^-1: ũᵀ B ũ = 1. Throws
/// std::domain_error when J is singular or M is not positive definite.
Eigen::MatrixXd acceleration_shape(const Eigen::MatrixXd& J, const Eigen::MatrixXd& M);

/// The same for a square J, as Yoshikawa writes it: B = (M J^-1)ᵀ (M J^-1). Throws
/// std::invalid_argument when J is not square, std::domain_error when it is singular.
Eigen::MatrixXd acceleration_shape_square(const Eigen::MatrixXd& J, const Eigen::MatrixXd& M);

/// Ma & Angeles' dynamic conditioning index (docs/methods.md §6): μ = ½ e_dᵀ W e_d, where e_d holds
/// the upper triangle of E = M - (tr M / n) 1 ordered E11..Enn, then E12..E1n, E23, ..., and
/// W = diag(weights), n(n+1)/2 entries (empty: identity). Throws std::invalid_argument on a
/// size mismatch.
double dynamic_conditioning_index(const Eigen::MatrixXd& M, const Eigen::VectorXd& weights = {});

/// The vector e_d of dynamic_conditioning_index, in its order.
Eigen::VectorXd dci_deviation(const Eigen::MatrixXd& M);

struct ManipulabilityOptions {
  bool sample = true;                   // run the sampling procedure too (it costs ~1000x the rest)
  int samples = 0;                      // sampled_semi_axes' count; <= 0: its defaults
  Eigen::VectorXd dci_weights;          // diagonal of W; empty: identity
  double near_singular_kappa_r = 1e-2;  // κ_r below this is reported as near-singular
};

/// Everything docs/methods.md §5–6 reports at one configuration, for the selected rows and joints.
struct Manipulability {
  Eigen::VectorXd q;                 // the full configuration (every joint)
  Conditioning kinematic;            // of the reduced J
  bool near_singular = false;        // κ_r < near_singular_kappa_r (true as well when singular)
  Ellipsoid velocity;                // of J, semi-axes per unit ‖q̇‖ (m/s per rad/s)
  Eigen::VectorXd velocity_sampled;  // sampled_semi_axes (joint-space samples when the
                                     // reduced J is square, task directions otherwise);
                                     // empty unless 2 or 3 rows, or options.sample is false
  Ellipsoid acceleration;            // of J M^-1, semi-axes per unit ‖τ̃‖ (m/s² per N m)
  Eigen::VectorXd acceleration_sampled;
  Eigen::VectorXd acceleration_center;  // -J M^-1 g: centre of the ellipse at rest with gravity
  double det_M = 0;                     // of the reduced M
  double dci = 0;                       // μ of the reduced M
  Eigen::VectorXd static_torque;        // g(q) of the selected joints (N m or N)
  /// When the selection mixes position and angular rows (Selection::angular_rows), the same
  /// report of the position rows alone and of the angular rows alone (Corke's 'trans' and
  /// 'rot'); the fields above are then the combined ellipsoids, whose axes mix m/s and rad/s
  /// (m/s² and rad/s²), so that their shape depends on the units and the reference point.
  struct TaskPart {
    Conditioning kinematic;
    Ellipsoid velocity, acceleration;
    Eigen::VectorXd velocity_sampled, acceleration_sampled, acceleration_center;
  };
  std::optional<TaskPart> translational, rotational;
};

/// Fixed-capacity forms of the report, for loops over many configurations (workspace maps):
/// at most max_task_rows task rows (x, y, z, wx, wy, wz) and max_joints joints (model.hpp),
/// held on the stack, nothing allocated.
constexpr int max_task_rows = 6;
using TaskValues = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, max_task_rows, 1>;
using TaskAxes = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, max_task_rows, max_task_rows>;
using JointValues = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, max_joints, 1>;

/// Ellipsoid in fixed-capacity storage; the same fields and meaning.
struct EllipsoidValues {
  TaskValues semi_axes;
  TaskAxes axes;
  TaskValues angles;
  double kappa_r = 0;
};

/// Manipulability without the configuration and the sampled semi-axes; the same meaning.
struct ManipulabilityValues {
  Conditioning kinematic;
  bool near_singular = false;
  EllipsoidValues velocity, acceleration;
  TaskValues acceleration_center;
  double det_M = 0, dci = 0;
  JointValues static_torque;
  /// det of the reduced J when it is square (as many rows as joints), else 0: its sign tells
  /// the two sides of a singular curve apart (workspace maps).
  double det_J = 0;
};

/// The eigen procedure of manipulability() into `out`, allocation-free (options.sample is
/// ignored): the one per-point computation, which manipulability() wraps. `q` holds dof()
/// values. Throws as manipulability() does.
void manipulability_values(const Kernels& kernels, const double* q, const Selection& selection,
                           const ManipulabilityOptions& options, ManipulabilityValues& out);
/// The same given sin q and cos q as well (dof() values each, as IkSolver::solve gives them):
/// J, M and g come from the kernels' `_sincos` entry points, which evaluate no sine or cosine.
void manipulability_values(const Kernels& kernels, const double* q, const double* sin_q,
                           const double* cos_q, const Selection& selection,
                           const ManipulabilityOptions& options, ManipulabilityValues& out);

/// Manipulability of `kernels` at `q` (dof() values) for `selection`. Uses the J, M and g
/// kernels only (so the kdl backend, which has no Christoffel C, serves too). Throws
/// std::invalid_argument on a size mismatch, std::domain_error when the reduced M is not
/// positive definite (a massless model, say), naming q and saying that no acceleration
/// ellipse exists there.
Manipulability manipulability(const Kernels& kernels, const Eigen::VectorXd& q,
                              const Selection& selection,
                              const ManipulabilityOptions& options = {});

}  // namespace dhgen
