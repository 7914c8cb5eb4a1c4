// The parts of trajectory() (trajectory.cpp) that its path code (trajectory_path.cpp) and its
// march share: the per-sample types, the path as a curve, the reduced system of the selected
// rows and joints, J⁺, the closed-loop resolved rates, Newton steps and the Runge–Kutta step.
// Internal to the runtime.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include "analysis/ik.hpp"
#include "analysis/pseudo_inverse.hpp"
#include "analysis/trajectory.hpp"
#include "kernels/jacobian_derivatives.hpp"
#include "kernels/numeric_reference.hpp"

namespace dhgen::trajectory_detail {

constexpr double pi = 3.14159265358979323846;
constexpr int kNewtonIterations = 20;       // per tracked sample
constexpr double kNewtonTolerance = 1e-12;  // m, as ik_numeric's

using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
using TaskMap = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, max_joints>;
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, max_joints, 1>;
using JointMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, max_joints, max_joints>;

/// The per-sample types for R task rows and K moving joints: fixed sizes when both are known at
/// compile time (Eigen unrolls the small products, the loops below unroll too), bounded dynamic
/// sizes (no allocation either) for R = K = Eigen::Dynamic.
template <int R, int K>
struct Shapes {
  static constexpr bool fixed = R != Eigen::Dynamic;
  static constexpr bool may_be_square = !fixed || R == K;
  using Task = std::conditional_t<fixed, Eigen::Matrix<double, R, 1>, TaskVector>;
  using Joints = std::conditional_t<fixed, Eigen::Matrix<double, K, 1>, JointVector>;
  using Map = std::conditional_t<fixed, Eigen::Matrix<double, R, K>, TaskMap>;  // J, J̇: R x K
  using MapT =
      std::conditional_t<fixed, Eigen::Matrix<double, K, R>,
                         Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, max_joints, 3>>;
  using Square = std::conditional_t<fixed, Eigen::Matrix<double, K, K>, JointMatrix>;  // M: K x K
  using Gram =
      std::conditional_t<fixed, Eigen::Matrix<double, R, R>,
                         Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>>;  // R x R
  using Lu =
      Eigen::PartialPivLU<std::conditional_t<fixed, Eigen::Matrix<double, R, R>, JointMatrix>>;
};

/// v turned by +90° in the path's plane: (−v_y, v_x) for two rows, n × v for three.
Eigen::VectorXd perpendicular(const Eigen::VectorXd& v, const Eigen::Vector3d& n);
/// Unit lateral direction of a half-sine.
Eigen::VectorXd lateral(const Path& p);

/// u(s), u'(s) and u''(s) of a validated path (path_point), its constant vectors computed once.
template <class Task>
class PathCurve {
 public:
  explicit PathCurve(const Path& p)
      : kind_(p.kind), from_(p.from), angle_(p.angle), amplitude_(p.amplitude) {
    switch (p.kind) {
      case PathKind::line: d_ = p.to - p.from; break;
      case PathKind::arc:
        centre_ = p.centre, v_ = p.from - p.centre, w_ = perpendicular(p.from - p.centre, p.normal);
        break;
      case PathKind::halfsine: d_ = p.to - p.from, w_ = lateral(p); break;
    }
  }

  void at(double s, Task& u, Task& du, Task& ddu) const {
    if (kind_ == PathKind::line) {
      u = from_ + d_ * s, du = d_, ddu.setZero(from_.size());
    } else if (kind_ == PathKind::arc) {
      const double phi = angle_ * s, c = std::cos(phi), sn = std::sin(phi);
      u = centre_ + v_ * c + w_ * sn;
      du = angle_ * (w_ * c - v_ * sn);
      ddu = -angle_ * angle_ * (v_ * c + w_ * sn);
    } else {  // halfsine
      const double sn = std::sin(pi * s), c = std::cos(pi * s);
      u = from_ + d_ * s + amplitude_ * sn * w_;
      du = d_ + amplitude_ * pi * c * w_;
      ddu = -amplitude_ * pi * pi * sn * w_;
    }
  }

 private:
  PathKind kind_;
  Task from_, d_, centre_, v_,
      w_;  // d = pf − p0; arc: v = p0 − c, w = v turned by +90°; halfsine: w = n̂
  double angle_, amplitude_;
};

/// A Cholesky factorisation of the R x R Gram matrix J Jᵀ or the K x K mass matrix (Eigen's LLT:
/// fixed or bounded sizes, no allocation).
template <class Matrix>
using Cholesky = Eigen::LLT<Matrix>;

/// σ_min and σ_max of an R x k map G (R <= 3 <= k... any k >= R) from its Gram matrix A = G Gᵀ,
/// whose eigenvalues are the σ².
struct Extremes {
  double min = 0, max = 0;
};
template <class Gram>
Extremes singular_extremes(const Gram& A) {
  if (A.rows() == 1) return {std::sqrt(A(0, 0)), std::sqrt(A(0, 0))};
  if (A.rows() == 2) {
    const double mean = (A(0, 0) + A(1, 1)) / 2, det = A(0, 0) * A(1, 1) - A(0, 1) * A(0, 1);
    const double big = mean + std::hypot((A(0, 0) - A(1, 1)) / 2, A(0, 1));
    return {big > 0 ? std::sqrt(std::max(0.0, det / big)) : 0.0, std::sqrt(big)};
  }
  Eigen::Matrix3d A3;
  for (int b = 0; b < 3; ++b)
    for (int a = 0; a < 3; ++a) A3(a, b) = A(a, b);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(A3, Eigen::EigenvaluesOnly);
  return {std::sqrt(std::max(0.0, eig.eigenvalues()(0))),
          std::sqrt(std::max(0.0, eig.eigenvalues()(2)))};
}

inline double ratio(const Extremes& e) { return e.max > 0 ? e.min / e.max : 0.0; }

/// The selected rows and joints of the kernels, with the other joints held at q_fixed. Each
/// thread needs its own (it holds the kernels' work arrays); outputs are caller-owned.
class Reduced {
 public:
  Reduced(const Kernels& kernels, const Selection& s, const Eigen::VectorXd& q_fixed,
          const std::vector<int>& task_axes)
      : k_(kernels),
        s_(s),
        task_axes_(task_axes),
        n_(kernels.dof()),
        m_(kernels.task_rows()),
        q_(q_fixed),
        rates_(n_),
        accelerations_(n_) {}

  int joints() const { return static_cast<int>(s_.joints.size()); }
  int rows() const { return static_cast<int>(s_.rows.size()); }

  template <class V>
  const Eigen::VectorXd& full(const V& q) {
    for (int b = 0; b < joints(); ++b) q_[s_.joints[b]] = q[b];
    return q_;
  }
  template <class V, class Task>
  void position(const V& q, Task& u) {
    double out[12];
    k_.fk(full(q).data(), out);
    u.resize(rows());
    for (int a = 0; a < rows(); ++a) u[a] = out[task_axes_[s_.rows[a]]];
  }
  template <class V, class Map>
  void jacobian(const V& q, Map& J) {
    k_.jacobian(full(q).data(), buffer_);
    task_map(J);
  }
  template <class V, class Map>
  void jacobian_dot(const V& q, const V& qd, Map& Jd) {
    k_.jacobian_dot(full(q).data(), full_rates(qd, rates_).data(), buffer_);
    task_map(Jd);
  }
  template <class V, class Square>
  void mass_matrix(const V& q, Square& M) {
    k_.mass_matrix(full(q).data(), buffer_);
    M.resize(joints(), joints());
    for (int b = 0; b < joints(); ++b)
      for (int a = 0; a < joints(); ++a) M(a, b) = buffer_[s_.joints[b] * n_ + s_.joints[a]];
  }
  template <class V>
  void gravity(const V& q, V& g) {
    k_.gravity(full(q).data(), buffer_);
    joint_vector(g);
  }
  template <class V>
  void torque(const V& q, const V& qd, const V& qdd, V& tau) {
    k_.inverse_dynamics(full(q).data(), full_rates(qd, rates_).data(),
                        full_rates(qdd, accelerations_).data(), buffer_);
    joint_vector(tau);
  }
  template <class V>
  void friction(const V& q, const V& qd, V& tau_f) {
    k_.friction(full(q).data(), full_rates(qd, rates_).data(), buffer_);
    joint_vector(tau_f);
  }
  template <class V>
  double kinetic(const V& q, const V& qd) {
    double T = 0;
    k_.kinetic_energy(full(q).data(), full_rates(qd, rates_).data(), &T);
    return T;
  }
  /// ∇w over the selected joints of w = √det(J Jᵀ) of the selected rows and joints, from
  /// ∂w/∂q_c = w tr(J⁺ ∂J/∂q_c) = w Σ P_ab (∂J/∂q_c)_ab with P = (J Jᵀ)⁻¹ J given
  /// (docs/methods.md §3) and the kernels' jacobian_hessian.
  template <class V, class Map>
  void manipulability_gradient(const V& q, const Map& P, double w, V& gradient) {
    k_.jacobian_hessian(full(q).data(), hessian_);
    gradient.resize(joints());
    for (int c = 0; c < joints(); ++c) {
      const double* H = hessian_ + static_cast<std::ptrdiff_t>(s_.joints[c]) * n_ * m_;
      double sum = 0;
      for (int b = 0; b < joints(); ++b)
        for (int a = 0; a < rows(); ++a) sum += P(a, b) * H[s_.joints[b] * m_ + s_.rows[a]];
      gradient[c] = w * sum;
    }
  }
  /// w, ∇w and its rate (∇²w) q̇ over the selected rows and joints, exactly, on nested dual
  /// numbers through `reference` (manipulability_gradient_rate).
  template <class V>
  double manipulability_rate(const NumericReference& reference, const V& q, const V& qd,
                             V& gradient, V& rate) {
    gradient.resize(joints()), rate.resize(joints());
    full_rates(qd, rates_);
    return manipulability_gradient_rate(reference, full(q).data(), rates_.data(), s_.rows,
                                        s_.joints, gradient.data(), rate.data());
  }
  template <class V>
  double potential(const V& q) {
    double V_ = 0;
    k_.potential_energy(full(q).data(), &V_);
    return V_;
  }

 private:
  /// The rates of every joint (0 for the fixed ones) in `out`.
  template <class V>
  const Eigen::VectorXd& full_rates(const V& qd, Eigen::VectorXd& out) const {
    out.setZero();
    for (int b = 0; b < joints(); ++b) out[s_.joints[b]] = qd[b];
    return out;
  }
  template <class Map>
  void task_map(Map& J) const {
    J.resize(rows(), joints());
    for (int b = 0; b < joints(); ++b)
      for (int a = 0; a < rows(); ++a) J(a, b) = buffer_[s_.joints[b] * m_ + s_.rows[a]];
  }
  template <class V>
  void joint_vector(V& v) const {
    v.resize(joints());
    for (int b = 0; b < joints(); ++b) v[b] = buffer_[s_.joints[b]];
  }

  const Kernels& k_;
  const Selection& s_;
  const std::vector<int>& task_axes_;  // the model's task: axis of each kernel task row
  int n_, m_;
  Eigen::VectorXd q_, rates_, accelerations_;
  double buffer_[max_joints * max_joints];
  double hessian_[6 * max_joints * max_joints];  // jacobian_hessian: m x n², m <= 6
};

/// Closed-loop resolved rates of a redundant task (docs/methods.md §7). With G = J Jᵀ and
/// y = G⁻¹ (v − J z), v = u̇ + K (u − u(q)):
///   q̇ = z + Jᵀ y = J⁺ v + (I − J⁺J) z,
/// and its exact time derivative, from J q̇ = v and d(J⁺)/dt = (I − J⁺J) J̇ᵀ G⁻¹ − J⁺ J̇ J⁺:
///   q̈ = w + Jᵀ G⁻¹ (v̇ − J̇ q̇ − J w),  w = J̇ᵀ y + ż,  v̇ = ü + K (u̇ − v).
/// J⁺ here is Jᵀ G⁻¹, G factorised by Cholesky; no allocation.
template <class S>
class ResolvedRates {
  using Joints = typename S::Joints;
  using Task = typename S::Task;

 public:
  /// The scheme of `tr` (its nullspace and feedback_gain) over its selected joints; `model`
  /// gives the numeric reference for the manipulability scheme's exact ż.
  ResolvedRates(const Trajectory& tr, const JointLimits& limits, const Model& model)
      : scheme_(tr.nullspace), gain_(tr.feedback_gain), nullspace_gain_(1 / tr.motion.duration) {
    if (scheme_ == Nullspace::manipulability)
      reference_ = std::make_shared<const NumericReference>(model);
    const int k = static_cast<int>(tr.selection.joints.size());
    centre_.setZero(k), weight_.setZero(k);
    for (int b = 0; b < k; ++b) {
      const int j = tr.selection.joints[b];
      const double half = (limits.upper[j] - limits.lower[j]) / 2;
      if (!std::isfinite(half) || !(half > 0)) continue;
      centre_[b] = (limits.upper[j] + limits.lower[j]) / 2;
      weight_[b] = 1 / (half * half);
    }
  }

  /// q̇ at q with the path at u, u̇: J at q and L, the Cholesky factors of J Jᵀ, given; v and y
  /// for q̈.
  void rate(Reduced& system, const Joints& q, const typename S::Map& J,
            const Cholesky<typename S::Gram>& L, const Task& u, const Task& ud, Joints& qd, Task& v,
            Task& y) const {
    Task reached;
    system.position(q, reached);
    v = ud + gain_ * (u - reached);
    const Joints z = null_motion(system, q, J, L);
    y = v - J * z;
    L.solveInPlace(y);
    qd = z + J.transpose() * y;
  }

  /// q̇ at q alone (a Runge–Kutta stage); false when J Jᵀ is not positive definite.
  bool rate(Reduced& system, const Joints& q, const Task& u, const Task& ud, Joints& qd) const {
    typename S::Map J;
    system.jacobian(q, J);
    const Cholesky<typename S::Gram> L(J * J.transpose());
    if (L.info() != Eigen::Success) return false;
    Task v, y;
    rate(system, q, J, L, u, ud, qd, v, y);
    return qd.allFinite();
  }

  /// q̈ at q, q̇ from rate's v and y, with the path at u̇, ü.
  void acceleration(Reduced& system, const Joints& q, const Joints& qd, const typename S::Map& J,
                    const Cholesky<typename S::Gram>& L, const Task& v, const Task& y,
                    const Task& ud, const Task& udd, Joints& qdd) const {
    typename S::Map Jd;
    system.jacobian_dot(q, qd, Jd);
    const Joints w = Jd.transpose() * y + null_rate(system, q, qd);
    Task b = udd + gain_ * (ud - v) - Jd * qd - J * w;
    L.solveInPlace(b);
    qdd = w + J.transpose() * b;
  }

 private:
  /// z = −α ∇H (joint_limits), α ∇w / w (manipulability: α ∇ ln w, J and the Cholesky factor
  /// L of J Jᵀ at q given) or 0.
  Joints null_motion(Reduced& system, const Joints& q, const typename S::Map& J,
                     const Cholesky<typename S::Gram>& L) const {
    if (scheme_ == Nullspace::minimum_norm) return Joints::Zero(q.size());
    if (scheme_ == Nullspace::joint_limits)
      return -nullspace_gain_ * weight_.cwiseProduct(q - centre_);
    typename S::Map P = J;
    L.solveInPlace(P);  // (J Jᵀ)⁻¹ J
    const double w = L.matrixLLT().diagonal().prod();
    Joints gradient;
    system.manipulability_gradient(q, P, w, gradient);
    return nullspace_gain_ / w * gradient;
  }
  /// ż: −α W q̇, W = diag(1/r_j²) (joint_limits); α ((∇²w) q̇ / w − ∇w (∇w · q̇) / w²)
  /// (manipulability).
  Joints null_rate(Reduced& system, const Joints& q, const Joints& qd) const {
    if (scheme_ == Nullspace::minimum_norm) return Joints::Zero(qd.size());
    if (scheme_ == Nullspace::joint_limits) return -nullspace_gain_ * weight_.cwiseProduct(qd);
    Joints gradient, rate;
    const double w = system.manipulability_rate(*reference_, q, qd, gradient, rate);
    return nullspace_gain_ * (rate / w - gradient * (gradient.dot(qd) / (w * w)));
  }

  Nullspace scheme_;
  double gain_, nullspace_gain_;  // K (1/s); α (rad²/s) = 1/tf
  Joints centre_, weight_;        // c_j, 1/r_j² (0 for a joint without limits)
  std::shared_ptr<const NumericReference> reference_;  // manipulability: the exact ż
};

/// Newton steps q += J⁺ (target − u(q)) from `q`, each capped at 0.5 (rad or m) and halved
/// until it reduces the residual. True when the residual is within kNewtonTolerance.
template <class S>
bool newton(Reduced& system, const typename S::Task& target, typename S::Joints& q,
            int iterations) {
  typename S::Task u, e;
  system.position(q, u);
  e = target - u;
  double error = e.norm();
  typename S::Map J;
  for (int it = 0; it < iterations && error > kNewtonTolerance; ++it) {
    system.jacobian(q, J);
    typename S::Joints dq = PseudoInverse<S>(J, J * J.transpose()).solve(e);
    if (!dq.allFinite()) break;
    if (dq.norm() > 0.5) dq *= 0.5 / dq.norm();
    bool reduced = false;
    for (int halving = 0; halving < 30 && !reduced; ++halving, dq /= 2) {
      const typename S::Joints next = q + dq;
      system.position(next, u);
      const typename S::Task e_next = target - u;
      if (e_next.norm() < error) q = next, e = e_next, error = e_next.norm(), reduced = true;
    }
    if (!reduced) break;
  }
  return error <= kNewtonTolerance;
}

/// Column i of a result array as a vector of type V (fixed-size where V is: the copies unroll).
template <class V, class Array>
auto column(Array& m, Eigen::Index i) {
  using Target = std::conditional_t<std::is_const_v<Array>, const V, V>;
  return Eigen::Map<Target>(m.col(i).data(), m.rows());
}

/// The path's point and velocity at time t.
template <class Task>
void desired(const PathCurve<Task>& curve, const Motion& motion, double t, Task& u, Task& ud) {
  const ProfilePoint s = profile_point(motion.profile, t, motion.duration);
  Task du, ddu;
  curve.at(s.s, u, du, ddu);
  ud = du * s.sd;
}

/// One step of the classical fourth-order Runge–Kutta method for q̇ = f(t, q), the resolved
/// rates, from t0 to t1 (docs/methods.md §7). False when a stage is singular.
template <class S>
bool runge_kutta_step(const ResolvedRates<S>& rates, Reduced& system,
                      const PathCurve<typename S::Task>& curve, const Motion& motion, double t0,
                      double t1, typename S::Joints& q) {
  using Joints = typename S::Joints;
  const double h = t1 - t0;
  typename S::Task u, ud;
  Joints k1, k2, k3, k4;
  const auto f = [&](double t, const Joints& at, Joints& out) {
    desired(curve, motion, t, u, ud);
    return rates.rate(system, at, u, ud, out);
  };
  if (!f(t0, q, k1) || !f(t0 + h / 2, Joints(q + h / 2 * k1), k2) ||
      !f(t0 + h / 2, Joints(q + h / 2 * k2), k3) || !f(t1, Joints(q + h * k3), k4))
    return false;
  q += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  return true;
}

}  // namespace dhgen::trajectory_detail
