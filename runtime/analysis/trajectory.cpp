#include "analysis/trajectory.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <type_traits>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif
#include "analysis/ik.hpp"
#include "system/huge_pages.hpp"

namespace dhgen {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr int kNewtonIterations = 20;       // per tracked sample
constexpr double kNewtonTolerance = 1e-12;  // m, as ik_numeric's
// Fewer samples than this are filled on one thread: starting the others would cost more.
constexpr Eigen::Index kParallelSamples = 8192;
constexpr int kParallelChunk = 1024;  // samples a thread takes at a time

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

std::string num(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x + 0.0;
  return out.str();
}

template <class V>
std::string vec(const V& v) {
  std::string s = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + ")";
}

/// v turned by +90° in the path's plane: (−v_y, v_x) for two rows, n × v for three.
Eigen::VectorXd perpendicular(const Eigen::VectorXd& v, const Eigen::Vector3d& n) {
  if (v.size() == 2) return Eigen::Vector2d(-v[1], v[0]);
  return n.normalized().cross(Eigen::Vector3d(v));
}

/// Unit lateral direction of a half-sine.
Eigen::VectorXd lateral(const Path& p) {
  const Eigen::VectorXd w = perpendicular(p.to - p.from, p.normal);
  return w / w.norm();
}

void require_points(const Path& p, const Eigen::VectorXd& v, const char* name) {
  if (v.size() != p.from.size())
    throw std::invalid_argument(std::string("path: ") + name + " has " + std::to_string(v.size()) +
                                " entries, expected " + std::to_string(p.from.size()) +
                                " (one per task row)");
  if (!v.allFinite()) throw std::invalid_argument(std::string("path: ") + name + " is not finite");
}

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

/// Cholesky factorisation A = L Lᵀ in place: L below the diagonal, 1 / L_jj on it (the solves
/// then multiply instead of divide); the upper triangle is not read. False when A is not
/// positive definite. No allocation; small fixed sizes unroll.
template <class Matrix>
bool cholesky(Matrix& A) {
  for (Eigen::Index j = 0; j < A.rows(); ++j) {
    double d = A(j, j);
    for (Eigen::Index p = 0; p < j; ++p) d -= A(j, p) * A(j, p);
    if (!(d > 0)) return false;
    const double inverse = 1 / std::sqrt(d);
    A(j, j) = inverse;
    for (Eigen::Index i = j + 1; i < A.rows(); ++i) {
      double x = A(i, j);
      for (Eigen::Index p = 0; p < j; ++p) x -= A(i, p) * A(j, p);
      A(i, j) = x * inverse;
    }
  }
  return true;
}

/// B := (L Lᵀ)⁻¹ B with L from cholesky; the columns of B side by side (independent chains).
template <class Matrix, class Rhs>
void cholesky_solve(const Matrix& L, Rhs& B) {
  const Eigen::Index n = L.rows();
  for (Eigen::Index i = 0; i < n; ++i) {  // L Y = B
    for (Eigen::Index p = 0; p < i; ++p) B.row(i) -= L(i, p) * B.row(p);
    B.row(i) *= L(i, i);
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {  // Lᵀ X = Y
    for (Eigen::Index p = i + 1; p < n; ++p) B.row(i) -= L(p, i) * B.row(p);
    B.row(i) *= L(i, i);
  }
}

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

double ratio(const Extremes& e) { return e.max > 0 ? e.min / e.max : 0.0; }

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
};

/// J⁺ of one sample, factorised once for all its right-hand sides (docs/methods.md §3): J⁻¹ by
/// LU for a square J, Jᵀ (J Jᵀ)⁻¹ by Cholesky of the Gram matrix for more joints than rows. The
/// same q̇ as ik.hpp's inverse_velocity away from singularities, where the trajectory rejects a
/// sample anyway; here without allocation.
template <class S>
class PseudoInverse {
 public:
  PseudoInverse(const typename S::Map& J, const typename S::Gram& gram)
      : J_(J), L_(gram), square_(J.rows() == J.cols()) {
    if constexpr (S::may_be_square) {
      if (square_) {
        lu_.compute(J);
        det_sign_ = lu_.determinant() > 0 ? 1 : -1;
        return;
      }
    }
    factored_ = cholesky(L_);
  }
  /// J⁺ b; not finite when J Jᵀ is not positive definite (J singular).
  typename S::Joints solve(const typename S::Task& b) const {
    if constexpr (S::may_be_square)
      if (square_) return lu_.solve(b);
    if (!factored_) return S::Joints::Constant(J_.cols(), std::numeric_limits<double>::quiet_NaN());
    typename S::Task y = b;
    cholesky_solve(L_, y);
    return J_.transpose() * y;
  }
  /// The sign of det J, 0 unless J is square.
  signed char det_sign() const { return det_sign_; }

 private:
  const typename S::Map& J_;
  typename S::Gram L_;
  typename S::Lu lu_;
  bool square_, factored_ = true;
  signed char det_sign_ = 0;
};

/// Closed-loop resolved rates of a redundant task (docs/methods.md §7). With G = J Jᵀ and
/// y = G⁻¹ (v − J z), v = u̇ + K (u − u(q)):
///   q̇ = z + Jᵀ y = J⁺ v + (I − J⁺J) z,
/// and its exact time derivative, from J q̇ = v and d(J⁺)/dt = (I − J⁺J) J̇ᵀ G⁻¹ − J⁺ J̇ J⁺:
///   q̈ = w + Jᵀ G⁻¹ (v̇ − J̇ q̇ − J w),  w = J̇ᵀ y + ż,  v̇ = ü + K (u̇ − v).
/// J⁺ here is Jᵀ G⁻¹, G factorised by cholesky; no allocation.
template <class S>
class ResolvedRates {
  using Joints = typename S::Joints;
  using Task = typename S::Task;

 public:
  /// The scheme of `tr` (its nullspace and feedback_gain) over its selected joints.
  ResolvedRates(const Trajectory& tr, const JointLimits& limits)
      : scheme_(tr.nullspace),
        gain_(tr.feedback_gain),
        nullspace_gain_(1 / tr.motion.duration) {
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

  /// q̇ at q with the path at u, u̇: J at q and L = cholesky(J Jᵀ) given; v and y for q̈.
  void rate(Reduced& system, const Joints& q, const typename S::Map& J, const typename S::Gram& L,
            const Task& u, const Task& ud, Joints& qd, Task& v, Task& y) const {
    Task reached;
    system.position(q, reached);
    v = ud + gain_ * (u - reached);
    const Joints z = null_motion(q);
    y = v - J * z;
    cholesky_solve(L, y);
    qd = z + J.transpose() * y;
  }

  /// q̇ at q alone (a Runge–Kutta stage); false when J Jᵀ is not positive definite.
  bool rate(Reduced& system, const Joints& q, const Task& u, const Task& ud, Joints& qd) const {
    typename S::Map J;
    system.jacobian(q, J);
    typename S::Gram L = J * J.transpose();
    if (!cholesky(L)) return false;
    Task v, y;
    rate(system, q, J, L, u, ud, qd, v, y);
    return qd.allFinite();
  }

  /// q̈ at q, q̇ from rate's v and y, with the path at u̇, ü.
  void acceleration(Reduced& system, const Joints& q, const Joints& qd, const typename S::Map& J,
                    const typename S::Gram& L, const Task& v, const Task& y, const Task& ud,
                    const Task& udd, Joints& qdd) const {
    typename S::Map Jd;
    system.jacobian_dot(q, qd, Jd);
    const Joints w = Jd.transpose() * y + null_rate(qd);
    Task b = udd + gain_ * (ud - v) - Jd * qd - J * w;
    cholesky_solve(L, b);
    qdd = w + J.transpose() * b;
  }

 private:
  /// z = −α ∇H (joint_limits) or 0, and its rate ż = −α W q̇, W = diag(1/r_j²).
  Joints null_motion(const Joints& q) const {
    if (scheme_ == Nullspace::minimum_norm) return Joints::Zero(q.size());
    return -nullspace_gain_ * weight_.cwiseProduct(q - centre_);
  }
  Joints null_rate(const Joints& qd) const {
    if (scheme_ == Nullspace::minimum_norm) return Joints::Zero(qd.size());
    return -nullspace_gain_ * weight_.cwiseProduct(qd);
  }

  Nullspace scheme_;
  double gain_, nullspace_gain_;  // K (1/s); α (rad²/s) = 1/tf
  Joints centre_, weight_;        // c_j, 1/r_j² (0 for a joint without limits)
};

/// Why a motion cannot be followed, at sample `index`. Of two failures the earlier sample wins,
/// and at the same sample the check that comes first (Rank): the order a sample-by-sample run
/// would meet them in.
struct Failure {
  enum Rank {
    ik,
    singular,
    flip,
    dynamics
  };  // IK and joint limits, σ_min, det J, M and finiteness
  Eigen::Index index = std::numeric_limits<Eigen::Index>::max();
  Rank rank = ik;
  std::string message;

  bool failed() const { return index != std::numeric_limits<Eigen::Index>::max(); }
  bool operator<(const Failure& o) const {
    return index != o.index ? index < o.index : rank < o.rank;
  }
};

template <class V>
std::string at(double t, const V& u) {
  return "t = " + num(t) + " s, point " + vec(u) + ": ";
}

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

/// What the inverse kinematics along a motion needs besides the system.
struct MarchSetup {
  const Model& model;
  const Kernels& kernels;
  const TrajectoryOptions& options;
  bool full;  // every row and joint selected: the closed forms apply
};

/// Inverse kinematics sample by sample into tr (t, u, u̇, ü and q of samples 0..N): the first on
/// the chosen branch (closed form or numeric from options.q; numeric on the reduced rows and
/// joints from q_fixed when the selection is reduced), every later one by Newton steps from the
/// quadratic extrapolation of the previous three, falling back to ik_solve. Sequential, as each
/// sample starts from the ones before it; returns how many samples it solved, and sets `failure`
/// at the sample that stopped it.
template <class S>
Eigen::Index march(const MarchSetup& setup, Reduced& system, Trajectory& tr, Failure& failure) {
  using Joints = typename S::Joints;
  using Task = typename S::Task;
  const Motion& motion = tr.motion;
  const Selection& sel = tr.selection;
  const int N = motion.samples, k = system.joints();
  const double h = motion.duration / N;
  const PathCurve<Task> curve(motion.path);
  const JointLimits limits = joint_limits(setup.model);
  std::vector<bool> revolute;
  for (const Link& l : setup.model.links)
    if (l.joint != JointType::fixed) revolute.push_back(l.joint == JointType::revolute);
  Task u, du, ddu;
  Joints q(k);
  const ResolvedRates<S> rates(tr, limits);
  const auto fail = [&](Eigen::Index i, std::string message) {
    failure = {i, Failure::ik, std::move(message)};
    return i;
  };
  for (int i = 0; i <= N; ++i) {
    const double t = i == N ? motion.duration : i * h;
    const ProfilePoint s = profile_point(motion.profile, t, motion.duration);
    curve.at(s.s, u, du, ddu);
    tr.t[i] = t;
    column<Task>(tr.u, i) = u, column<Task>(tr.ud, i) = du * s.sd,
                       column<Task>(tr.udd, i) = ddu * (s.sd * s.sd) + du * s.sdd;
    try {
      if (i == 0 && setup.full) {
        const std::string branch = setup.options.branch.empty()
                                       ? ik_branch_names(setup.model).front()
                                       : setup.options.branch;
        const IkSolution ik = ik_solve(setup.model, setup.kernels, u, branch, setup.options.q);
        tr.branch = ik.branch;
        q = ik.q;
      } else if (i == 0) {
        for (int b = 0; b < k; ++b) q[b] = tr.q_fixed[sel.joints[b]];
        if (!newton<S>(system, u, q, 200))
          return fail(i, at(t, u) +
                             "not reached from the start configuration q = " + vec(tr.q_fixed) +
                             " by Newton steps on the selected rows and joints (unreachable, or "
                             "start too far from it)");
        tr.branch = "numeric";
      } else if (tr.redundancy > 0) {
        q = column<Joints>(std::as_const(tr.q), i - 1);
        if (!runge_kutta_step<S>(rates, system, curve, motion, tr.t[i - 1], t, q))
          return fail(i, at(t, u) + "singular: J Jᵀ is not positive definite between t = " +
                             num(tr.t[i - 1]) + " s and this sample (q = " + vec(q) + ")");
        typename S::Task reached;
        system.position(q, reached);
        const double off = (u - reached).norm();
        tr.tracking_error = std::max(tr.tracking_error, off);
        if (!(off <= setup.options.tracking_tolerance))
          return fail(i, at(t, u) + "the resolved rates leave the path by " + num(off) +
                             " m (more than " + num(setup.options.tracking_tolerance) +
                             " m): take more samples");
      } else {
        // The previous samples' quadratic (first samples: constant, linear) extrapolation: an
        // O(h³) guess like a Taylor step from q̇ and q̈, which are only computed later.
        const auto past = [&](int back) { return column<Joints>(std::as_const(tr.q), i - back); };
        const Joints predicted = i == 1   ? Joints(past(1))
                                 : i == 2 ? Joints(2 * past(1) - past(2))
                                          : Joints(3 * (past(1) - past(2)) + past(3));
        q = predicted;
        if (!newton<S>(system, u, q, kNewtonIterations)) {
          if (!setup.full)
            return fail(i, at(t, u) +
                               "unreachable: Newton steps from the previous samples do not reach "
                               "it (residual above " +
                               num(kNewtonTolerance) + " m)");
          const IkSolution ik =
              ik_solve(setup.model, setup.kernels, u,
                       tr.branch == "numeric" ? "numeric" : tr.branch, system.full(predicted));
          q = ik.q;
          for (int b = 0; b < k; ++b)  // the closed forms wrap angles: continue them instead
            if (revolute[sel.joints[b]])
              q[b] -= 2 * pi * std::round((q[b] - predicted[b]) / (2 * pi));
        }
      }
    } catch (const UnreachableTarget& e) {
      return fail(i, at(t, u) + "unreachable: " + e.what());
    } catch (const std::out_of_range& e) {
      return fail(i, at(t, u) + e.what());
    }
    for (int b = 0; b < k; ++b) {
      const int j = sel.joints[b];
      if (q[b] < limits.lower[j] || q[b] > limits.upper[j])
        return fail(i, at(t, u) + "q" + std::to_string(j + 1) + " = " + num(q[b]) +
                           " is outside its joint limits [" + num(limits.lower[j]) + ", " +
                           num(limits.upper[j]) + "]");
    }
    column<Joints>(tr.q, i) = q;
  }
  return N + 1;
}

/// Sample i's kinematics and dynamics once its q is known: q̇ = J⁺ u̇, q̈ = J⁺ (ü − J̇ q̇),
/// τ_static = g, τ and τ_inertial = τ − g, κ_r from J Jᵀ, κ^a_r from J M⁻² Jᵀ (the Gram matrix
/// of J M⁻¹, M symmetric), and the sign of det J in `det_sign`. False, with `failure` set, for a
/// singular sample, an M that is not positive definite, or rates or torques that are not finite.
template <class S>
bool fill_sample(Reduced& system, const ResolvedRates<S>* rates, Trajectory& tr, Eigen::Index i,
                 double threshold, signed char& det_sign, Failure& failure) {
  using Joints = typename S::Joints;
  using Task = typename S::Task;
  const Joints q = column<Joints>(std::as_const(tr.q), i);
  typename S::Map J, Jd;
  system.jacobian(q, J);
  const typename S::Gram gram = J * J.transpose();
  const Extremes sv = singular_extremes(gram);
  const auto fail = [&](Failure::Rank rank, const std::string& what) {
    failure = {i, rank, at(tr.t[i], Task(tr.u.col(i))) + what};
    return false;
  };
  if (!(sv.min >= threshold))
    return fail(Failure::singular, "singular: sigma_min of J = " + num(sv.min) +
                                       " m/rad is below " + num(threshold) + " (q = " + vec(q) +
                                       ")");
  Joints qd, qdd;
  if (rates) {  // redundant: the resolved rates and their exact derivative
    typename S::Gram L = gram;
    if (!cholesky(L))
      return fail(Failure::singular, "singular: J Jᵀ is not positive definite (q = " + vec(q) + ")");
    const Task ud = column<Task>(std::as_const(tr.ud), i);
    Task v, y;
    rates->rate(system, q, J, L, column<Task>(std::as_const(tr.u), i), ud, qd, v, y);
    rates->acceleration(system, q, qd, J, L, v, y, ud, column<Task>(std::as_const(tr.udd), i),
                        qdd);
  } else {
    const PseudoInverse<S> pinv(J, gram);
    det_sign = pinv.det_sign();
    qd = pinv.solve(column<Task>(std::as_const(tr.ud), i));
    system.jacobian_dot(q, qd, Jd);
    qdd = pinv.solve(column<Task>(std::as_const(tr.udd), i) - Jd * qd);
  }
  Joints g, tau, tau_f;
  system.gravity(q, g);
  system.torque(q, qd, qdd, tau);
  system.friction(q, qd, tau_f);
  typename S::Square L;
  system.mass_matrix(q, L);
  if (!cholesky(L))
    return fail(Failure::dynamics, "the mass matrix of the moving joints is not positive definite");
  typename S::MapT Y = J.transpose();
  cholesky_solve(L, Y);  // M⁻¹ Jᵀ = (J M⁻¹)ᵀ
  if (!qd.allFinite() || !qdd.allFinite() || !tau.allFinite())
    return fail(Failure::dynamics, "joint rates or torques are not finite");
  column<Joints>(tr.qd, i) = qd, column<Joints>(tr.qdd, i) = qdd;
  column<Joints>(tr.tau, i) = tau, column<Joints>(tr.tau_static, i) = g,
                         column<Joints>(tr.tau_friction, i) = tau_f,
                         column<Joints>(tr.tau_inertial, i) = tau - g - tau_f;
  tr.kappa_r[i] = ratio(sv);
  tr.kappa_a_r[i] = ratio(singular_extremes(typename S::Gram(Y.transpose() * Y)));
  return true;
}

/// fill_sample on samples 0..count−1, on `threads` threads (0: all) when there are many. Each
/// sample depends on its own q only, so the results are the same whatever the thread count; the
/// failure returned is the earliest.
template <class S>
Failure fill(const Model& model, const Kernels& kernels, const std::vector<int>& task_axes,
             Trajectory& tr,
             Eigen::Index count, const TrajectoryOptions& options,
             std::vector<signed char>& det_signs) {
  Failure first;
  std::optional<ResolvedRates<S>> rates;
  if (tr.redundancy > 0) rates.emplace(tr, joint_limits(model));
  int threads = 1;
#ifdef _OPENMP
  // A backend that keeps work data (KDL's solvers) runs on one thread, and a sweep already
  // runs trajectories in parallel.
  if (count >= kParallelSamples && kernels.thread_safe() && !omp_in_parallel())
    threads = options.threads > 0 ? options.threads : omp_get_max_threads();
#endif
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    Reduced system(kernels, tr.selection, tr.q_fixed, task_axes);
    Failure mine;  // this thread's first: it takes its chunks in increasing order
#pragma omp for schedule(dynamic, kParallelChunk) nowait
    for (Eigen::Index i = 0; i < count; ++i)
      if (!mine.failed())
        fill_sample<S>(system, rates ? &*rates : nullptr, tr, i, options.singular_threshold,
                       det_signs[i], mine);
#pragma omp critical(dhgen_trajectory_failure)
    if (mine < first) first = std::move(mine);
  }
  return first;
}

/// The first branch flip (det J changing sign between two samples) before sample `end`.
Failure branch_flip(const Trajectory& tr, const std::vector<signed char>& det_signs,
                    Eigen::Index end) {
  signed char previous = 0;
  for (Eigen::Index i = 0; i < end; ++i) {
    if (det_signs[i] == 0) continue;
    if (previous != 0 && det_signs[i] != previous)
      return {i, Failure::flip,
              "branch flip between t = " + num(tr.t[i - 1]) + " s and t = " + num(tr.t[i]) +
                  " s at point " + vec(tr.u.col(i)) +
                  ": det J changed sign, the IK solution crossed a singularity onto another branch "
                  "(more samples, "
                  "or a path further from the singular configurations)"};
    previous = det_signs[i];
  }
  return {};
}

/// Huge pages under a large result array, mapped before it is written: on a long trajectory
/// the 4 kB page faults of the ~40 MB result took about as long as the computation, and
/// mapping it up front beat both those faults and mapping it chunk by chunk beside the writes.
void prepare_pages(double* data, Eigen::Index count) {
  advise_huge_pages(data, count);
  map_pages_now(data, count);
}

/// The whole run for R rows and K joints (Shapes): the sequential inverse kinematics, then every
/// sample's kinematics and dynamics (in parallel for long motions), then the earliest failure if
/// there is one, and the energies at both ends.
template <class S>
void run(const MarchSetup& setup, Trajectory& tr) {
  const std::vector<int>& task_axes = setup.model.task;
  Reduced system(setup.kernels, tr.selection, tr.q_fixed, task_axes);
  Failure failure;
  const Eigen::Index solved = march<S>(setup, system, tr, failure);
  std::vector<signed char> det_signs(solved, 0);
  failure =
      std::min(failure, fill<S>(setup.model, setup.kernels, task_axes, tr, solved, setup.options, det_signs));
  // Flips up to the failing sample (inclusive: a flip there comes before its dynamics).
  failure = std::min(
      failure,
      branch_flip(tr, det_signs, std::min(solved, failure.failed() ? failure.index + 1 : solved)));
  if (failure.failed()) throw TrajectoryError(failure.message, tr.t[failure.index]);
  const typename S::Joints q0 = tr.q.col(0), qd0 = tr.qd.col(0), q1 = tr.q.col(solved - 1),
                           qd1 = tr.qd.col(solved - 1);
  tr.kinetic_start = system.kinetic(q0, qd0), tr.potential_start = system.potential(q0);
  tr.kinetic_end = system.kinetic(q1, qd1), tr.potential_end = system.potential(q1);
}

bool is_full(const Model& model, const Selection& s) {
  return static_cast<int>(s.joints.size()) == model.dof() && s.rows.size() == model.task.size();
}

}  // namespace

const char* to_string(PathKind kind) {
  switch (kind) {
    case PathKind::line: return "line";
    case PathKind::arc: return "arc";
    case PathKind::halfsine: return "halfsine";
  }
  return "";
}

const char* to_string(ProfileKind kind) {
  switch (kind) {
    case ProfileKind::cycloidal: return "cycloidal";
    case ProfileKind::quintic: return "quintic";
    case ProfileKind::trapezoid: return "trapezoid";
  }
  return "";
}

const char* to_string(Nullspace scheme) {
  switch (scheme) {
    case Nullspace::minimum_norm: return "minimum-norm";
    case Nullspace::joint_limits: return "joint-limits";
  }
  return "";
}

double feedback_gain(double duration) { return 10 / duration; }

std::size_t trajectory_bytes(int rows, int joints, long long N) {
  // t, κ_r, κ^a_r; u, u̇, ü per row; q, q̇, q̈ and four torques per joint; the det J signs.
  const std::size_t per_sample = sizeof(double) * (3 + 3 * rows + 7 * joints) + 1;
  return per_sample * static_cast<std::size_t>(std::max(N + 1, 0LL));
}

std::optional<Nullspace> parse_nullspace(const std::string& name) {
  for (Nullspace n : {Nullspace::minimum_norm, Nullspace::joint_limits})
    if (name == to_string(n)) return n;
  return std::nullopt;
}

TrajectoryError::TrajectoryError(const std::string& message, double time)
    : std::runtime_error(message), time(time) {}

void validate(const Path& p) {
  const auto m = p.from.size();
  if (m < 1 || m > 3)
    throw std::invalid_argument("path: the start point needs 1 to 3 task rows, got " +
                                std::to_string(m));
  require_points(p, p.from, "the start point");
  if (!p.normal.allFinite() || p.normal.norm() == 0)
    throw std::invalid_argument("path: the plane normal is zero or not finite");
  if (p.kind != PathKind::arc) {
    require_points(p, p.to, "the end point");
    if ((p.to - p.from).norm() == 0)
      throw std::invalid_argument("path: the start and end points coincide");
  }
  if (p.kind == PathKind::halfsine) {
    if (m < 2) throw std::invalid_argument("path: a half-sine needs two or three task rows");
    if (!std::isfinite(p.amplitude))
      throw std::invalid_argument("path: the half-sine amplitude is not finite");
    if (perpendicular(p.to - p.from, p.normal).norm() <= 1e-12 * (p.to - p.from).norm())
      throw std::invalid_argument("path: the half-sine's chord is parallel to the plane normal");
  }
  if (p.kind == PathKind::arc) {
    if (m < 2) throw std::invalid_argument("path: an arc needs two or three task rows");
    require_points(p, p.centre, "the arc centre");
    const Eigen::VectorXd v = p.from - p.centre;
    if (v.norm() == 0)
      throw std::invalid_argument("path: the arc's start is its centre (radius 0)");
    if (!std::isfinite(p.angle) || p.angle == 0)
      throw std::invalid_argument("path: the arc angle must be finite and non-zero");
    if (m == 3 && std::abs(v.dot(p.normal.normalized())) > 1e-9 * v.norm())
      throw std::invalid_argument(
          "path: the arc's start must lie in the plane through the centre perpendicular to the "
          "normal " +
          vec(p.normal));
  }
}

PathPoint path_point(const Path& p, double s) {
  validate(p);
  PathPoint out;
  PathCurve<Eigen::VectorXd>(p).at(s, out.u, out.du, out.ddu);
  return out;
}

Path chord_on_circle(double r, double length, double end_angle) {
  if (!(r > 0) || !(length > 0) || length > 2 * r)
    throw std::invalid_argument("chord: expected 0 < L <= 2 r, got L = " + num(length) +
                                " m, r = " + num(r) + " m");
  const double alpha = std::acos((length * length - 2 * r * r) / (-2 * r * r));
  Path p;
  p.from = Eigen::Vector2d(r * std::cos(end_angle - alpha), r * std::sin(end_angle - alpha));
  p.to = Eigen::Vector2d(r * std::cos(end_angle), r * std::sin(end_angle));
  return p;
}

ProfilePoint profile_point(const Profile& profile, double t, double tf) {
  if (!(tf > 0) || !std::isfinite(tf))
    throw std::invalid_argument("profile: the duration must be positive, got " + num(tf) + " s");
  if (!(t >= 0 && t <= tf))
    throw std::invalid_argument("profile: t = " + num(t) + " s is outside [0, " + num(tf) + "] s");
  const double tau = t / tf;
  switch (profile.kind) {
    case ProfileKind::cycloidal: {
      const double w = 2 * pi / tf;
      return {tau - std::sin(w * t) / (2 * pi), (1 - std::cos(w * t)) / tf,
              w * std::sin(w * t) / tf};
    }
    case ProfileKind::quintic: {
      const double t2 = tau * tau, t3 = t2 * tau;
      return {10 * t3 - 15 * t3 * tau + 6 * t3 * t2, (30 * t2 - 60 * t3 + 30 * t2 * t2) / tf,
              (60 * tau - 180 * t2 + 120 * t3) / (tf * tf)};
    }
    case ProfileKind::trapezoid: {
      const double ta = profile.accel_time;
      if (!(ta > 0 && ta <= tf / 2))
        throw std::invalid_argument(
            "profile: the trapezoid's acceleration time must be in (0, tf/2] = (0, " + num(tf / 2) +
            "] s, got " + num(ta) + " s");
      const double v = 1 / (tf - ta), a = v / ta;
      if (t < ta) return {a * t * t / 2, a * t, a};
      if (t <= tf - ta) return {a * ta * ta / 2 + v * (t - ta), v, 0};
      const double rest = tf - t;
      return {1 - a * rest * rest / 2, a * rest, -a};
    }
  }
  return {};
}

Trajectory trajectory(const Model& model, const Kernels& kernels, const Motion& motion,
                      const TrajectoryOptions& options) {
  const int n = kernels.dof(), N = motion.samples;
  if (kernels.dof() != model.dof() || kernels.task_rows() != static_cast<int>(model.task.size()))
    throw std::invalid_argument("trajectory: kernels (" + kernels.backend() +
                                ") do not match model '" + model.name + "'");
  if (n > max_joints)
    throw std::invalid_argument("trajectory: at most " + std::to_string(max_joints) + " joints");
  for (int row : model.task)
    if (is_angular_row(row))
      throw std::invalid_argument("trajectory: model '" + model.name + "' has the angular task row " +
                                  axis_name(row) + "; a straight-line path needs position rows only");
  if (N < 2 || N % 2 != 0)
    throw std::invalid_argument(
        "trajectory: the number of samples N must be even and >= 2 (Simpson's rule), got " +
        std::to_string(N));
  const std::size_t bytes = trajectory_bytes(static_cast<int>(model.task.size()), n, N);
  if (bytes > max_trajectory_bytes)
    throw std::invalid_argument("trajectory: N = " + std::to_string(N) + " samples need " +
                                num(bytes / 1e9) + " GB of results, more than the " +
                                std::to_string(max_trajectory_bytes >> 30) + " GiB allowed");
  if (!(motion.duration > 0) || !std::isfinite(motion.duration))
    throw std::invalid_argument("trajectory: the duration must be positive, got " +
                                num(motion.duration) + " s");
  Trajectory tr;
  tr.motion = motion;
  tr.selection = make_selection(model, {}, {});
  if (!options.selection.rows.empty()) tr.selection.rows = options.selection.rows;
  if (!options.selection.joints.empty()) tr.selection.joints = options.selection.joints;
  const Selection& sel = tr.selection;
  for (int row : sel.rows) tr.axes.push_back(model.task[row]);
  const int rows = static_cast<int>(sel.rows.size()), k = static_cast<int>(sel.joints.size());
  if (rows > k)
    throw std::invalid_argument(
        "trajectory: " + std::to_string(rows) + " task rows but only " + std::to_string(k) +
        " moving joints; a path cannot be followed with fewer joints than rows");
  if (motion.path.from.size() != rows)
    throw std::invalid_argument(
        "trajectory: the path has " + std::to_string(motion.path.from.size()) +
        " coordinates, expected " + std::to_string(rows) + " (one per selected task row)");
  validate(motion.path);
  profile_point(motion.profile, 0, motion.duration);  // checks the profile's parameters
  if (options.q.size() != 0 && options.q.size() != n)
    throw std::invalid_argument("trajectory: q has " + std::to_string(options.q.size()) +
                                " entries, expected " + std::to_string(n) + " (every joint)");
  if (options.q.size() && !options.q.allFinite())
    throw std::invalid_argument("trajectory: q is not finite");
  const bool full = is_full(model, sel);
  if (!full && !options.branch.empty() && options.branch != "numeric")
    throw std::invalid_argument(
        "trajectory: branch '" + options.branch +
        "' is a closed form of the whole task; with reduced rows or joints the branch is "
        "selected by the start configuration q (numeric IK)");
  tr.q_fixed = options.q.size() ? options.q : Eigen::VectorXd::Zero(n);
  tr.redundancy = k - rows;
  tr.nullspace = options.nullspace;
  tr.feedback_gain = feedback_gain(motion.duration);
  if (!(options.tracking_tolerance > 0))
    throw std::invalid_argument("trajectory: the tracking tolerance must be positive, got " +
                                num(options.tracking_tolerance) + " m");

  tr.t.resize(N + 1);
  tr.u.resize(rows, N + 1), tr.ud.resize(rows, N + 1), tr.udd.resize(rows, N + 1);
  for (Eigen::MatrixXd* m :
       {&tr.q, &tr.qd, &tr.qdd, &tr.tau_static, &tr.tau_inertial, &tr.tau_friction, &tr.tau})
    m->resize(k, N + 1);
  tr.kappa_r.resize(N + 1), tr.kappa_a_r.resize(N + 1);
  for (Eigen::MatrixXd* m :
       {&tr.u, &tr.ud, &tr.udd, &tr.q, &tr.qd, &tr.qdd, &tr.tau_static, &tr.tau_inertial,
        &tr.tau_friction, &tr.tau})
    prepare_pages(m->data(), m->size());
  for (Eigen::VectorXd* v : {&tr.t, &tr.kappa_r, &tr.kappa_a_r})
    prepare_pages(v->data(), v->size());

  const MarchSetup setup{model, kernels, options, full};
  if (rows == 3 && k == 6)
    run<Shapes<3, 6>>(setup, tr);
  else if (rows == 3 && k == 3)
    run<Shapes<3, 3>>(setup, tr);
  else if (rows == 2 && k == 2)
    run<Shapes<2, 2>>(setup, tr);
  else
    run<Shapes<Eigen::Dynamic, Eigen::Dynamic>>(setup, tr);
  return tr;
}

}  // namespace dhgen
