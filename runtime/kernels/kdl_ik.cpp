// The KDL backend's inverse kinematics: KDL's ChainIkSolverPos_LMA (Levenberg–Marquardt on the
// pose error) from several deterministic seeds, its converged ends kept where they lie within
// the joint limits and differ from one another (docs/guide.md, "Backends"; docs/methods.md §3).
// Not a closed form: the independent peer of the generated one, as KDL is for the other kernels.
#include <Eigen/LU>
#include <kdl/chainiksolverpos_lma.hpp>
#include <cmath>
#include <random>

#include "kernel_abi.h"
#include "kernel_sincos.h"  // dhgen::trig, which kernel_ik.h uses
#include "kernel_ik.h"
#include "kernels/kdl_backend.hpp"

namespace dhgen {

namespace {

constexpr double turn = 6.283185307179586;

/// Seed k of the search: k = 0 the middle of the limits (0 where a joint has none), then
/// fixed-seed uniform draws within them ([-pi, pi] where a limit is infinite).
void seed(int k, const std::vector<double>& lower, const std::vector<double>& upper,
          std::mt19937_64& engine, KDL::JntArray& q) {
  for (unsigned j = 0; j < q.rows(); ++j) {
    const bool finite = std::isfinite(lower[j]) && std::isfinite(upper[j]);
    const double lo = finite ? lower[j] : -turn / 2, hi = finite ? upper[j] : turn / 2;
    const double u = static_cast<double>(engine() >> 11) * 0x1.0p-53;  // [0, 1), as specified
    q(j) = k == 0 ? (finite ? 0.5 * (lo + hi) : 0.0) : lo + u * (hi - lo);
  }
}

/// Whether a and b (n joints) are one configuration: every joint within 1e-6, revolute ones
/// modulo a turn (the numeric multi-start search's rule, IkOptions::same_tolerance).
bool same(const double* a, const double* b, const std::vector<bool>& revolute) {
  for (std::size_t j = 0; j < revolute.size(); ++j) {
    const double d = revolute[j] ? std::remainder(a[j] - b[j], turn) : a[j] - b[j];
    if (std::fabs(d) > 1e-6) return false;
  }
  return true;
}

/// The pose error [p_goal - p; rotation vector of R_goal R^T] of `reached`, the rotation to
/// first order (half the skew part of R_goal R^T), which is what matters below 1e-6 rad:
/// KDL's diff() rounds a rotation below that to zero. The skew part is sin(angle) times the
/// axis, small again near a half turn: beyond a quarter turn (trace of R_goal R^T below 1) the
/// rotation vector is KDL's, so that a flipped end frame is never taken for the goal.
Eigen::Matrix<double, 6, 1> pose_error(const KDL::Frame& goal, const KDL::Frame& reached) {
  const KDL::Rotation E = goal.M * reached.M.Inverse();
  Eigen::Matrix<double, 6, 1> e;
  const KDL::Vector dp = goal.p - reached.p;
  e << dp.x(), dp.y(), dp.z(), 0.5 * (E(2, 1) - E(1, 2)), 0.5 * (E(0, 2) - E(2, 0)),
      0.5 * (E(1, 0) - E(0, 1));
  if (E(0, 0) + E(1, 1) + E(2, 2) < 1) {
    const KDL::Vector r = KDL::diff(reached.M, goal.M);
    e.tail<3>() << r.x(), r.y(), r.z();
  }
  return e;
}

}  // namespace

/// Newton steps on the pose error with KDL's Jacobian (at most 4, while the error is above
/// 1e-15 and falls) after ChainIkSolverPos_LMA, whose own error is KDL's diff(): it stops at
/// rotations of about 1e-6 rad. Returns the error at q.
Eigen::Matrix<double, 6, 1> KdlKernels::polish(const KDL::Frame& goal, KDL::JntArray& q) const {
  KDL::Frame reached;
  fk_solver_.JntToCart(q, reached);
  Eigen::Matrix<double, 6, 1> e = pose_error(goal, reached);
  for (int step = 0; step < 4 && e.lpNorm<Eigen::Infinity>() > 1e-15; ++step) {
    jac_solver_.JntToJac(q, jac_);
    const Eigen::Matrix<double, 6, 1> dq = jac_.data.fullPivLu().solve(e);
    KDL::JntArray next(q);
    next.data += dq;
    fk_solver_.JntToCart(next, reached);
    const Eigen::Matrix<double, 6, 1> after = pose_error(goal, reached);
    if (!(after.norm() < e.norm())) break;
    q = next, e = after;
  }
  return e;
}

bool KdlKernels::has_inverse_kinematics() const { return dof_ == 6; }

std::string KdlKernels::ik_structure() const {
  if (dof_ != 6) return "numeric only (KDL's pose solver is used for six joints)";
  return "KDL ChainIkSolverPos_LMA from " + std::to_string(ik_seeds) +
         " seeds (numeric: the distinct solutions its descents reach)";
}

void KdlKernels::inverse_kinematics(const double* pose, const double* free_joints,
                                    double* solutions, int* out_count, int* flags) const {
  if (!has_inverse_kinematics())
    return Kernels::inverse_kinematics(pose, free_joints, solutions, out_count, flags);
  const KDL::Frame goal(KDL::Rotation(pose[0], pose[1], pose[2], pose[3], pose[4], pose[5],
                                      pose[6], pose[7], pose[8]),
                        KDL::Vector(pose[9], pose[10], pose[11]));
  // Position (m) and orientation (rad) weighed alike, as the numeric search weighs them.
  KDL::ChainIkSolverPos_LMA solver(chain_, Eigen::Matrix<double, 6, 1>::Ones(), 1e-12, 500);
  std::mt19937_64 engine(2026);
  KDL::JntArray start(dof_), end(dof_);
  int count = 0;
  double nearest = INFINITY;  // the least position error of a descent, when none converges
  for (int k = 0; k < ik_seeds && count < DHGEN_IK_MAX_SOLUTIONS; ++k) {
    seed(k, lower_, upper_, engine, start);
    solver.CartToJnt(start, goal, end);
    const Eigen::Matrix<double, 6, 1> error = polish(goal, end);
    nearest = std::fmin(nearest, error.head<3>().norm());
    if (!(error.head<3>().norm() <= 1e-10 && error.tail<3>().norm() <= 1e-10)) continue;
    double q[6];
    bool inside = true;
    for (int j = 0; j < 6; ++j) {
      q[j] = revolute_[j] ? ik::wrap(end(j)) : end(j);
      inside = inside && (revolute_[j] ? ik::shift_into(q[j], lower_[j], upper_[j])
                                       : q[j] >= lower_[j] && q[j] <= upper_[j]);
    }
    bool known = !inside;
    for (int i = 0; i < count && !known; ++i) known = same(q, solutions + 6 * i, revolute_);
    if (known) continue;
    for (int j = 0; j < 6; ++j) solutions[6 * count + j] = q[j];
    flags[count++] = 0;
  }
  *out_count = count;
  if (count == 0) flags[0] = DHGEN_IK_UNREACHABLE, solutions[0] = nearest;
}

}  // namespace dhgen
