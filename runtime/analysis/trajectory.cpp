#include "analysis/trajectory.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "huge_pages.hpp"
#include "ik.hpp"

namespace dhgen {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr int kMaxJoints = 16;
constexpr int kNewtonIterations = 20;  // per tracked sample
constexpr double kNewtonTolerance = 1e-12;  // m, as ik_numeric's

using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
using TaskMap = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, kMaxJoints>;
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
using JointMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints>;
using Gram = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;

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
                                " entries, expected " + std::to_string(p.from.size()) + " (one per task row)");
  if (!v.allFinite()) throw std::invalid_argument(std::string("path: ") + name + " is not finite");
}

/// σ_min and σ_max of an m x k map G (m <= 3 <= k... any k >= m) from its Gram matrix G Gᵀ.
struct Extremes {
  double min = 0, max = 0;
};
template <class Map>
Extremes singular_extremes(const Map& G) {
  constexpr int R = Map::RowsAtCompileTime, MR = Map::MaxRowsAtCompileTime;
  const Eigen::Matrix<double, R, R, 0, MR, MR> A = G * G.transpose();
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
  return {std::sqrt(std::max(0.0, eig.eigenvalues()(0))), std::sqrt(std::max(0.0, eig.eigenvalues()(2)))};
}

double ratio(const Extremes& e) { return e.max > 0 ? e.min / e.max : 0.0; }

/// The selected rows and joints of the kernels, with the other joints held at q_fixed.
class Reduced {
 public:
  Reduced(const Kernels& kernels, const Selection& s, const Eigen::VectorXd& q_fixed)
      : k_(kernels), s_(s), n_(kernels.dof()), m_(kernels.task_rows()), q_(q_fixed),
        rates_(n_), accelerations_(n_) {}

  int joints() const { return static_cast<int>(s_.joints.size()); }
  int rows() const { return static_cast<int>(s_.rows.size()); }

  const Eigen::VectorXd& full(const JointVector& q) {
    for (int b = 0; b < joints(); ++b) q_[s_.joints[b]] = q[b];
    return q_;
  }
  /// The rates of every joint (0 for the fixed ones) in `out`.
  const Eigen::VectorXd& full_rates(const JointVector& qd, Eigen::VectorXd& out) const {
    out.setZero();
    for (int b = 0; b < joints(); ++b) out[s_.joints[b]] = qd[b];
    return out;
  }
  TaskVector position(const JointVector& q) {
    double out[12];
    k_.fk(full(q).data(), out);
    TaskVector u(rows());
    for (int a = 0; a < rows(); ++a) u[a] = out[k_task(a)];
    return u;
  }
  TaskMap jacobian(const JointVector& q) {
    k_.jacobian(full(q).data(), buffer_);
    return task_map();
  }
  TaskMap jacobian_dot(const JointVector& q, const JointVector& qd) {
    k_.jacobian_dot(full(q).data(), full_rates(qd, rates_).data(), buffer_);
    return task_map();
  }
  JointMatrix mass_matrix(const JointVector& q) {
    k_.mass_matrix(full(q).data(), buffer_);
    JointMatrix M(joints(), joints());
    for (int b = 0; b < joints(); ++b)
      for (int a = 0; a < joints(); ++a) M(a, b) = buffer_[s_.joints[b] * n_ + s_.joints[a]];
    return M;
  }
  JointVector gravity(const JointVector& q) {
    k_.gravity(full(q).data(), buffer_);
    return joint_vector();
  }
  JointVector torque(const JointVector& q, const JointVector& qd, const JointVector& qdd) {
    k_.inverse_dynamics(full(q).data(), full_rates(qd, rates_).data(), full_rates(qdd, accelerations_).data(),
                        buffer_);
    return joint_vector();
  }
  double kinetic(const JointVector& q, const JointVector& qd) {
    double T = 0;
    k_.kinetic_energy(full(q).data(), full_rates(qd, rates_).data(), &T);
    return T;
  }
  double potential(const JointVector& q) {
    double V = 0;
    k_.potential_energy(full(q).data(), &V);
    return V;
  }

 private:
  // Index into fk's output of selected row a: the kernels' task row s_.rows[a] is an axis.
  int k_task(int a) const { return task_axes_[s_.rows[a]]; }
  TaskMap task_map() const {
    TaskMap J(rows(), joints());
    for (int b = 0; b < joints(); ++b)
      for (int a = 0; a < rows(); ++a) J(a, b) = buffer_[s_.joints[b] * m_ + s_.rows[a]];
    return J;
  }
  JointVector joint_vector() const {
    JointVector v(joints());
    for (int b = 0; b < joints(); ++b) v[b] = buffer_[s_.joints[b]];
    return v;
  }

 public:
  std::vector<int> task_axes_;  // the model's task: axis of each kernel task row

 private:
  const Kernels& k_;
  const Selection& s_;
  int n_, m_;
  Eigen::VectorXd q_, rates_, accelerations_;
  double buffer_[kMaxJoints * kMaxJoints];
};

/// J⁺ rhs (docs/methods.md §3): the inverse for a square J, Jᵀ (J Jᵀ)⁻¹ rhs for more joints
/// than rows. The same q̇ as ik.hpp's inverse_velocity away from singularities, where the
/// trajectory rejects a sample anyway; here without allocation.
template <int Rows>
JointVector solve_fixed(const TaskMap& J, const TaskVector& rhs) {
  const Eigen::Matrix<double, Rows, 1> b = rhs;
  if (J.cols() == Rows) return Eigen::Matrix<double, Rows, Rows>(J).partialPivLu().solve(b);
  const Eigen::Matrix<double, Rows, Rows> A = J * J.transpose();
  return J.transpose() * A.llt().solve(b);
}

JointVector solve(const TaskMap& J, const TaskVector& rhs) {
  // Fixed sizes for the usual two and three rows: Eigen unrolls them.
  if (J.rows() == 2) return solve_fixed<2>(J, rhs);
  if (J.rows() == 3) return solve_fixed<3>(J, rhs);
  if (J.rows() == J.cols()) return Eigen::PartialPivLU<JointMatrix>(JointMatrix(J)).solve(rhs);
  const Gram A = J * J.transpose();
  return J.transpose() * Eigen::LLT<Gram>(A).solve(rhs);
}

template <int R, int K>
Eigen::Matrix<double, K, 1> solve(const Eigen::Matrix<double, R, K>& J, const Eigen::Matrix<double, R, 1>& rhs) {
  if constexpr (R == K) {
    return J.partialPivLu().solve(rhs);
  } else {
    const Eigen::Matrix<double, R, R> A = J * J.transpose();
    return J.transpose() * A.llt().solve(rhs);
  }
}

/// A sample's kinematics and dynamics once q is known: σ extremes of J and of J M⁻¹, the sign
/// of det J (0 unless J is square), q̇, q̈, g, τ; `spd` is false when M is not positive definite.
struct SampleDynamics {
  Extremes sv, sv_mobility;
  double det_sign = 0;
  JointVector qd, qdd, g, tau;
  bool spd = true;
};

/// With R rows and K joints known at compile time (R, K != Dynamic) Eigen unrolls the small
/// products and factorisations and needs no dynamic-size kernels; Dynamic, Dynamic is the
/// general case.
template <int R, int K>
SampleDynamics sample_dynamics(Reduced& system, const JointVector& q, const TaskVector& ud, const TaskVector& udd) {
  constexpr bool fixed = R != Eigen::Dynamic;
  using Map = std::conditional_t<fixed, Eigen::Matrix<double, R, K>, TaskMap>;
  using Square = std::conditional_t<fixed, Eigen::Matrix<double, K, K>, JointMatrix>;
  using Vector = std::conditional_t<fixed, Eigen::Matrix<double, K, 1>, JointVector>;
  using Task = std::conditional_t<fixed, Eigen::Matrix<double, R, 1>, TaskVector>;
  SampleDynamics out;
  const Map J = system.jacobian(q);
  out.sv = singular_extremes(J);
  if constexpr (fixed) {
    if constexpr (R == K) out.det_sign = J.determinant() > 0 ? 1 : -1;
  } else if (J.rows() == J.cols()) {
    out.det_sign = JointMatrix(J).determinant() > 0 ? 1 : -1;
  }
  const Vector qd = solve(J, Task(ud));
  out.qd = qd;
  const Map Jd = system.jacobian_dot(q, out.qd);
  const Vector qdd = solve(J, Task(Task(udd) - Jd * qd));
  out.qdd = qdd;
  out.g = system.gravity(q), out.tau = system.torque(q, out.qd, out.qdd);
  const Square M = system.mass_matrix(q);
  const Eigen::LLT<Square> llt(M);
  out.spd = llt.info() == Eigen::Success;
  Map G(J.rows(), J.cols());  // J M⁻¹ row by row, M symmetric (vector solves: no matrix kernels)
  for (Eigen::Index a = 0; a < J.rows(); ++a) G.row(a) = llt.solve(Vector(J.row(a).transpose())).transpose();
  out.sv_mobility = singular_extremes(G);
  return out;
}

struct Newton {
  JointVector q;
  bool converged = false;
};

/// Newton steps q += J⁺ (target − u(q)) from `q`, each capped at 0.5 (rad or m) and halved
/// until it reduces the residual.
Newton newton(Reduced& system, const TaskVector& target, JointVector q, int iterations) {
  TaskVector e = target - system.position(q);
  double error = e.norm();
  for (int it = 0; it < iterations && error > kNewtonTolerance; ++it) {
    JointVector dq = solve(system.jacobian(q), e);
    if (!dq.allFinite()) break;
    if (dq.norm() > 0.5) dq *= 0.5 / dq.norm();
    bool reduced = false;
    for (int halving = 0; halving < 30 && !reduced; ++halving, dq /= 2) {
      const JointVector next = q + dq;
      const TaskVector e_next = target - system.position(next);
      if (e_next.norm() < error) {
        q = next, e = e_next, error = e_next.norm(), reduced = true;
      }
    }
    if (!reduced) break;
  }
  return {q, error <= kNewtonTolerance};
}

std::string at(double t, const TaskVector& u) { return "t = " + num(t) + " s, point " + vec(u) + ": "; }

/// u(s) of an already validated path (path_point).
PathPoint evaluate(const Path& p, double s) {
  PathPoint out;
  switch (p.kind) {
    case PathKind::line: {
      out.du = p.to - p.from;
      out.u = p.from + out.du * s;
      out.ddu = Eigen::VectorXd::Zero(p.from.size());
      break;
    }
    case PathKind::arc: {
      const Eigen::VectorXd v = p.from - p.centre, w = perpendicular(v, p.normal);
      const double phi = p.angle * s, c = std::cos(phi), sn = std::sin(phi);
      out.u = p.centre + v * c + w * sn;
      out.du = p.angle * (w * c - v * sn);
      out.ddu = -p.angle * p.angle * (v * c + w * sn);
      break;
    }
    case PathKind::halfsine: {
      const Eigen::VectorXd d = p.to - p.from, n = lateral(p);
      out.u = p.from + d * s + p.amplitude * std::sin(pi * s) * n;
      out.du = d + p.amplitude * pi * std::cos(pi * s) * n;
      out.ddu = -p.amplitude * pi * pi * std::sin(pi * s) * n;
      break;
    }
  }
  return out;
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

TrajectoryError::TrajectoryError(const std::string& message, double time)
    : std::runtime_error(message), time(time) {}

void validate(const Path& p) {
  const auto m = p.from.size();
  if (m < 1 || m > 3) throw std::invalid_argument("path: the start point needs 1 to 3 task rows, got " + std::to_string(m));
  require_points(p, p.from, "the start point");
  if (!p.normal.allFinite() || p.normal.norm() == 0) throw std::invalid_argument("path: the plane normal is zero or not finite");
  if (p.kind != PathKind::arc) {
    require_points(p, p.to, "the end point");
    if ((p.to - p.from).norm() == 0) throw std::invalid_argument("path: the start and end points coincide");
  }
  if (p.kind == PathKind::halfsine) {
    if (m < 2) throw std::invalid_argument("path: a half-sine needs two or three task rows");
    if (!std::isfinite(p.amplitude)) throw std::invalid_argument("path: the half-sine amplitude is not finite");
    if (perpendicular(p.to - p.from, p.normal).norm() <= 1e-12 * (p.to - p.from).norm())
      throw std::invalid_argument("path: the half-sine's chord is parallel to the plane normal");
  }
  if (p.kind == PathKind::arc) {
    if (m < 2) throw std::invalid_argument("path: an arc needs two or three task rows");
    require_points(p, p.centre, "the arc centre");
    const Eigen::VectorXd v = p.from - p.centre;
    if (v.norm() == 0) throw std::invalid_argument("path: the arc's start is its centre (radius 0)");
    if (!std::isfinite(p.angle) || p.angle == 0) throw std::invalid_argument("path: the arc angle must be finite and non-zero");
    if (m == 3 && std::abs(v.dot(p.normal.normalized())) > 1e-9 * v.norm())
      throw std::invalid_argument("path: the arc's start must lie in the plane through the centre perpendicular to the normal " +
                                  vec(p.normal));
  }
}

PathPoint path_point(const Path& p, double s) {
  validate(p);
  return evaluate(p, s);
}

Path chord_on_circle(double r, double length, double end_angle) {
  if (!(r > 0) || !(length > 0) || length > 2 * r)
    throw std::invalid_argument("chord: expected 0 < L <= 2 r, got L = " + num(length) + " m, r = " + num(r) + " m");
  const double alpha = std::acos((length * length - 2 * r * r) / (-2 * r * r));
  Path p;
  p.from = Eigen::Vector2d(r * std::cos(end_angle - alpha), r * std::sin(end_angle - alpha));
  p.to = Eigen::Vector2d(r * std::cos(end_angle), r * std::sin(end_angle));
  return p;
}

ProfilePoint profile_point(const Profile& profile, double t, double tf) {
  if (!(tf > 0) || !std::isfinite(tf)) throw std::invalid_argument("profile: the duration must be positive, got " + num(tf) + " s");
  if (!(t >= 0 && t <= tf)) throw std::invalid_argument("profile: t = " + num(t) + " s is outside [0, " + num(tf) + "] s");
  const double tau = t / tf;
  switch (profile.kind) {
    case ProfileKind::cycloidal: {
      const double w = 2 * pi / tf;
      return {tau - std::sin(w * t) / (2 * pi), (1 - std::cos(w * t)) / tf, w * std::sin(w * t) / tf};
    }
    case ProfileKind::quintic: {
      const double t2 = tau * tau, t3 = t2 * tau;
      return {10 * t3 - 15 * t3 * tau + 6 * t3 * t2, (30 * t2 - 60 * t3 + 30 * t2 * t2) / tf,
              (60 * tau - 180 * t2 + 120 * t3) / (tf * tf)};
    }
    case ProfileKind::trapezoid: {
      const double ta = profile.accel_time;
      if (!(ta > 0 && ta <= tf / 2))
        throw std::invalid_argument("profile: the trapezoid's acceleration time must be in (0, tf/2] = (0, " +
                                    num(tf / 2) + "] s, got " + num(ta) + " s");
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
    throw std::invalid_argument("trajectory: kernels (" + kernels.backend() + ") do not match model '" + model.name + "'");
  if (n > kMaxJoints) throw std::invalid_argument("trajectory: at most " + std::to_string(kMaxJoints) + " joints");
  if (N < 2 || N % 2 != 0)
    throw std::invalid_argument("trajectory: the number of samples N must be even and >= 2 (Simpson's rule), got " +
                                std::to_string(N));
  if (!(motion.duration > 0) || !std::isfinite(motion.duration))
    throw std::invalid_argument("trajectory: the duration must be positive, got " + num(motion.duration) + " s");
  Trajectory tr;
  tr.motion = motion;
  tr.selection = make_selection(model, {}, {});
  if (!options.selection.rows.empty()) tr.selection.rows = options.selection.rows;
  if (!options.selection.joints.empty()) tr.selection.joints = options.selection.joints;
  const Selection& sel = tr.selection;
  for (int row : sel.rows) tr.axes.push_back(model.task[row]);
  const int rows = static_cast<int>(sel.rows.size()), k = static_cast<int>(sel.joints.size());
  if (rows > k)
    throw std::invalid_argument("trajectory: " + std::to_string(rows) + " task rows but only " + std::to_string(k) +
                                " moving joints; a path cannot be followed with fewer joints than rows");
  if (motion.path.from.size() != rows)
    throw std::invalid_argument("trajectory: the path has " + std::to_string(motion.path.from.size()) +
                                " coordinates, expected " + std::to_string(rows) + " (one per selected task row)");
  validate(motion.path);
  profile_point(motion.profile, 0, motion.duration);  // checks the profile's parameters
  if (options.q.size() != 0 && options.q.size() != n)
    throw std::invalid_argument("trajectory: q has " + std::to_string(options.q.size()) + " entries, expected " +
                                std::to_string(n) + " (every joint)");
  if (options.q.size() && !options.q.allFinite()) throw std::invalid_argument("trajectory: q is not finite");
  const bool full = is_full(model, sel);
  if (!full && !options.branch.empty() && options.branch != "numeric")
    throw std::invalid_argument("trajectory: branch '" + options.branch +
                                "' is a closed form of the whole task; with reduced rows or joints the branch is "
                                "selected by the start configuration q (numeric IK)");
  tr.q_fixed = options.q.size() ? options.q : Eigen::VectorXd::Zero(n);

  Reduced system(kernels, sel, tr.q_fixed);
  system.task_axes_ = model.task;
  const JointLimits limits = joint_limits(model);
  std::vector<bool> revolute;
  for (const Link& l : model.links)
    if (l.joint != JointType::fixed) revolute.push_back(l.joint == JointType::revolute);

  tr.t.resize(N + 1);
  tr.u.resize(rows, N + 1), tr.ud.resize(rows, N + 1), tr.udd.resize(rows, N + 1);
  for (Eigen::MatrixXd* m : {&tr.q, &tr.qd, &tr.qdd, &tr.tau_static, &tr.tau_inertial, &tr.tau}) m->resize(k, N + 1);
  tr.kappa_r.resize(N + 1), tr.kappa_a_r.resize(N + 1);
  for (Eigen::MatrixXd* m : {&tr.u, &tr.ud, &tr.udd, &tr.q, &tr.qd, &tr.qdd, &tr.tau_static, &tr.tau_inertial, &tr.tau})
    advise_huge_pages(m->data(), m->size());
  for (Eigen::VectorXd* v : {&tr.t, &tr.kappa_r, &tr.kappa_a_r}) advise_huge_pages(v->data(), v->size());

  using Step = SampleDynamics (*)(Reduced&, const JointVector&, const TaskVector&, const TaskVector&);
  const Step step = rows == 3 && k == 6   ? &sample_dynamics<3, 6>
                    : rows == 3 && k == 3 ? &sample_dynamics<3, 3>
                    : rows == 2 && k == 2 ? &sample_dynamics<2, 2>
                                          : &sample_dynamics<Eigen::Dynamic, Eigen::Dynamic>;
  const double h = motion.duration / N;
  double det_sign = 0;
  JointVector q(k), qd(k), qdd(k);
  for (int i = 0; i <= N; ++i) {
    const double t = i == N ? motion.duration : i * h;
    const ProfilePoint s = profile_point(motion.profile, t, motion.duration);
    const PathPoint p = evaluate(motion.path, s.s);
    const TaskVector u = p.u, ud = p.du * s.sd, udd = p.ddu * s.sd * s.sd + p.du * s.sdd;
    if (i == 0) {
      // The first sample: the chosen branch (closed form or numeric from q), or numeric on the
      // reduced system from q.
      if (full) {
        try {
          const std::string branch = options.branch.empty() ? ik_branch_names(model).front() : options.branch;
          const IkSolution ik = ik_solve(model, kernels, u, branch, options.q);
          tr.branch = ik.branch;
          q = ik.q;
        } catch (const UnreachableTarget& e) {
          throw TrajectoryError(at(t, u) + "unreachable: " + e.what(), t);
        } catch (const std::out_of_range& e) {
          throw TrajectoryError(at(t, u) + e.what(), t);
        }
      } else {
        JointVector start(k);
        for (int b = 0; b < k; ++b) start[b] = tr.q_fixed[sel.joints[b]];
        const Newton solved = newton(system, u, start, 200);
        if (!solved.converged)
          throw TrajectoryError(at(t, u) + "not reached from the start configuration q = " + vec(tr.q_fixed) +
                                    " by Newton steps on the selected rows and joints (unreachable, or start "
                                    "too far from it)", t);
        q = solved.q;
        tr.branch = "numeric";
      }
    } else {
      const JointVector predicted = q + qd * h + qdd * (h * h / 2);
      Newton solved = newton(system, u, predicted, kNewtonIterations);
      if (!solved.converged) {
        if (!full)
          throw TrajectoryError(at(t, u) + "unreachable: Newton steps from the previous sample do not reach it "
                                    "(residual above " + num(kNewtonTolerance) + " m)", t);
        try {
          const IkSolution ik = ik_solve(model, kernels, u, tr.branch == "numeric" ? "numeric" : tr.branch,
                                         system.full(predicted));
          solved.q = ik.q;
          for (int b = 0; b < k; ++b)  // the closed forms wrap angles: continue them instead
            if (revolute[sel.joints[b]]) solved.q[b] -= 2 * pi * std::round((solved.q[b] - predicted[b]) / (2 * pi));
        } catch (const UnreachableTarget& e) {
          throw TrajectoryError(at(t, u) + "unreachable: " + e.what(), t);
        } catch (const std::out_of_range& e) {
          throw TrajectoryError(at(t, u) + e.what(), t);
        }
      }
      q = solved.q;
    }
    for (int b = 0; b < k; ++b) {
      const int j = sel.joints[b];
      if (q[b] < limits.lower[j] || q[b] > limits.upper[j])
        throw TrajectoryError(at(t, u) + "q" + std::to_string(j + 1) + " = " + num(q[b]) + " is outside its joint limits [" +
                                  num(limits.lower[j]) + ", " + num(limits.upper[j]) + "]", t);
    }
    const SampleDynamics d = step(system, q, ud, udd);
    if (!(d.sv.min >= options.singular_threshold))
      throw TrajectoryError(at(t, u) + "singular: sigma_min of J = " + num(d.sv.min) + " m/rad is below " +
                                num(options.singular_threshold) + " (q = " + vec(q) + ")", t);
    if (d.det_sign != 0) {
      if (det_sign != 0 && d.det_sign != det_sign)
        throw TrajectoryError("branch flip between t = " + num(t - h) + " s and t = " + num(t) + " s at point " + vec(u) +
                                  ": det J changed sign, the IK solution crossed a singularity onto another branch "
                                  "(more samples, or a path further from the singular configurations)", t);
      det_sign = d.det_sign;
    }
    qd = d.qd, qdd = d.qdd;
    const JointVector& g = d.g;
    const JointVector& tau = d.tau;
    if (!d.spd) throw TrajectoryError(at(t, u) + "the mass matrix of the moving joints is not positive definite", t);
    if (!qd.allFinite() || !qdd.allFinite() || !tau.allFinite())
      throw TrajectoryError(at(t, u) + "joint rates or torques are not finite", t);
    tr.t[i] = t;
    tr.u.col(i) = u, tr.ud.col(i) = ud, tr.udd.col(i) = udd;
    tr.q.col(i) = q, tr.qd.col(i) = qd, tr.qdd.col(i) = qdd;
    tr.tau.col(i) = tau, tr.tau_static.col(i) = g, tr.tau_inertial.col(i) = tau - g;
    tr.kappa_r[i] = ratio(d.sv);
    tr.kappa_a_r[i] = ratio(d.sv_mobility);
    if (i == 0) tr.kinetic_start = system.kinetic(q, qd), tr.potential_start = system.potential(q);
    if (i == N) tr.kinetic_end = system.kinetic(q, qd), tr.potential_end = system.potential(q);
  }
  return tr;
}

}  // namespace dhgen
