// The eigen procedure of the ellipses and the report at one configuration (manipulability.hpp);
// the sampling procedure is in manipulability_sampled.cpp, the shape matrices in
// manipulability_shapes.cpp, make_selection in selection.cpp.
#include "analysis/manipulability.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "analysis/fast_atan2.hpp"
#include "analysis/manipulability_detail.hpp"
#include "text.hpp"

namespace dhgen {

using manipulability_detail::is_singular;
using manipulability_detail::singular_values;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double zero_component = 1e-12;

// Task maps have at most max_task_rows rows; joint-space matrices at most max_joints (model.hpp)
// rows and columns.
// Fixed maximum sizes keep a whole report on the stack (bench/bench_ellipse.cpp).
using TaskMap = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, max_task_rows, max_joints>;
using JointMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, max_joints, max_joints>;
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, max_joints, 1>;

/// Singular values of G (m of them, zero-padded when G has fewer columns than rows,
/// descending) and its left singular vectors: one SVD serves every quantity of a map.
struct MapSvd {
  TaskValues s;
  TaskAxes U;
};

/// Eigen-decomposition of the Gram matrix G G^T with the row count fixed at compile time
/// (Eigen unrolls the 2 x 2 and 3 x 3 solvers). False when the SVD must decide.
template <int Rows, class Map>
bool gram_decomposition(const Map& G, MapSvd& out) {
  const Eigen::Matrix<double, Rows, Rows> gram = G * G.transpose();
  if constexpr (Rows == 2) {
    // 2 x 2 in closed form: λ = m ± h with m = (a + c)/2, h = hypot((a - c)/2, b); the major
    // eigenvector from whichever row of A - λ1 has no cancellation; λ_min = det / λ_max.
    const double a = gram(0, 0), b = gram(0, 1), c = gram(1, 1), d = (a - c) / 2;
    const double h = std::sqrt(d * d + b * b), major = (a + c) / 2 + h;
    if (!(major > 0)) return false;
    const double minor = (a * c - b * b) / major;
    if (!(minor > 1e-8 * major)) return false;
    if (2 * h >= 1e-6 * major) {  // else a near-circle: Eigen's solvers below decide
      Eigen::Vector2d v = d >= 0 ? Eigen::Vector2d(d + h, b) : Eigen::Vector2d(b, h - d);
      v.normalize();
      out.s << std::sqrt(major), std::sqrt(minor);
      out.U << v(0), -v(1), v(1), v(0);
      return true;
    }
  }
  // The closed-form solver first; its eigenvectors degrade as two eigenvalues approach each
  // other, so there the iterative solver decides.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, Rows, Rows>> eig;
  eig.computeDirect(gram);
  for (int i = 0; i + 1 < Rows; ++i)
    if (eig.eigenvalues()(i + 1) - eig.eigenvalues()(i) < 1e-6 * eig.eigenvalues()(Rows - 1)) {
      eig.compute(gram);
      break;
    }
  const auto& lambda = eig.eigenvalues();  // ascending
  if (eig.info() != Eigen::Success || !(lambda(0) > 1e-8 * lambda(Rows - 1))) return false;
  for (int i = 0; i < Rows; ++i) {
    out.s(i) = std::sqrt(lambda(Rows - 1 - i));
    out.U.col(i) = eig.eigenvectors().col(Rows - 1 - i);
  }
  return true;
}

/// Map: TaskMap or a fixed-size matrix of at most 3 rows (the report's fixed-size paths).
template <class Map>
MapSvd svd_of(const Map& G) {
  const int m = static_cast<int>(G.rows());
  MapSvd out;
  out.s.setZero(m);
  out.U.setIdentity(m, m);
  if (G.size() == 0) return out;
  // Well conditioned: the eigenvectors and eigenvalues of the m x m Gram matrix G G^T are the
  // left singular vectors and squared singular values, at a fraction of an SVD's cost.
  // Squaring loses precision in tiny singular values, so near a singularity (sigma_min /
  // sigma_max below 1e-4) the SVD decides.
  constexpr int rows = Map::RowsAtCompileTime;
  if constexpr (rows == 2 || rows == Eigen::Dynamic)
    if (m == 2 && gram_decomposition<2>(G, out)) return out;
  if constexpr (rows == 3 || rows == Eigen::Dynamic)
    if (m == 3 && gram_decomposition<3>(G, out)) return out;
  const Eigen::JacobiSVD<Map> svd(G, Eigen::ComputeFullU);
  out.s.head(svd.singularValues().size()) = svd.singularValues();
  out.U = svd.matrixU();
  return out;
}

/// "[a, b, c]" with 6 significant digits, for messages.
std::string vector_text(const Eigen::VectorXd& v) { return "[" + join_numbers(v) + "]"; }

/// Index of the component that decides an axis's sign: the first non-zero one in the order
/// y, x, z (two rows: second, first), or -1 when every component is zero.
template <class Vector>
int deciding_component(const Vector& v) {
  static const int plane[] = {1, 0}, space[] = {1, 0, 2};
  const int size = static_cast<int>(v.size());
  for (int k = 0; k < size; ++k) {
    const int i = size == 2 ? plane[k] : size == 3 ? space[k] : k;
    if (std::abs(v(i)) > zero_component) return i;
  }
  return -1;
}

}  // namespace

namespace manipulability_detail {

Eigen::VectorXd singular_values(const Eigen::MatrixXd& G) {
  if (G.rows() > max_task_rows || G.cols() > max_joints) {
    Eigen::VectorXd s = Eigen::VectorXd::Zero(G.rows());
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(G).singularValues();
    s.head(sv.size()) = sv;
    return s;
  }
  return svd_of(TaskMap(G)).s;
}

}  // namespace manipulability_detail

Eigen::VectorXd canonical_axis(const Eigen::VectorXd& v) {
  const int i = deciding_component(v);
  // Adding 0.0 turns -0.0 into +0.0, so that printed axes are free of "-0".
  return ((i >= 0 && v(i) < 0) ? -v : v).array() + 0.0;
}

namespace {

void ellipsoid_of_svd(const MapSvd& svd, EllipsoidValues& e) {
  const int m = static_cast<int>(svd.s.size());
  e.kappa_r = 0;
  e.semi_axes = svd.s;
  e.axes = svd.U;
  for (int c = 0; c < m; ++c) {
    const int i = deciding_component(e.axes.col(c));
    if (i >= 0 && e.axes(i, c) < 0) e.axes.col(c) = -e.axes.col(c);
  }
  e.axes.array() += 0.0;
  if (m > 0 && e.semi_axes(0) > 0) e.kappa_r = e.semi_axes(m - 1) / e.semi_axes(0);
  if (m == 2) {
    // ψ is the line angle of the major axis, atan2 reduced into [0, π) whatever the sign rule's
    // tie threshold did; the major axis is then oriented to agree with it exactly: second
    // component >= 0, and first > 0 when the second is 0. (The threshold rule leaves
    // (1, -1e-13) as it is, which would give ψ = -1e-13.)
    double psi = fast_atan2(e.axes(1, 0), e.axes(0, 0));
    if (psi < 0) psi += pi;
    if (psi >= pi) psi -= pi;
    const bool flip = e.axes(1, 0) < 0 || (e.axes(1, 0) == 0 && e.axes(0, 0) < 0);
    if (flip) e.axes.col(0) = -e.axes.col(0);
    e.axes.col(0).array() += 0.0;
    e.angles.setConstant(1, psi + 0.0);
  } else if (m == 3) {
    e.angles =
        e.axes.col(0).unaryExpr([](double c) { return std::acos(std::clamp(c, -1.0, 1.0)); });
  } else {
    e.angles.resize(0);
  }
}

/// The plane ellipse of a 2 x 2 map G in one pass, the closed form of gram_decomposition<2>
/// and the orientation rules of ellipsoid_of_svd fused, with fixed sizes (the 2R's per-point
/// report, twice per map point). False where those would not use the closed form (near a
/// circle or near singular): the general path decides there.
bool plane_ellipse(const Eigen::Matrix2d& G, EllipsoidValues& e) {
  const double a = G.row(0).squaredNorm(), b = G.row(0).dot(G.row(1)), c = G.row(1).squaredNorm();
  const double d = (a - c) / 2, h = std::sqrt(d * d + b * b), major = (a + c) / 2 + h;
  if (!(major > 0)) return false;
  const double minor = (a * c - b * b) / major;
  if (!(minor > 1e-8 * major) || !(2 * h >= 1e-6 * major)) return false;
  double x = d >= 0 ? d + h : b, y = d >= 0 ? b : h - d;  // the major axis, unnormalised
  if (y < 0 || (y == 0 && x < 0)) x = -x, y = -y;         // ψ's rule: second >= 0, else first > 0
  const double inverse_length = 1 / std::sqrt(x * x + y * y);
  x = x * inverse_length + 0.0;
  y = y * inverse_length + 0.0;
  e.semi_axes.resize(2);
  e.semi_axes << std::sqrt(major), std::sqrt(minor);
  e.kappa_r = e.semi_axes(1) / e.semi_axes(0);
  // The minor axis (-y, x) under the sign rule of canonical_axis: its second component decides.
  const double flip = std::abs(x) > zero_component ? (x < 0 ? -1 : 1) : (y > 0 ? -1 : 1);
  e.axes.resize(2, 2);
  e.axes << x, -y * flip + 0.0, y, x * flip + 0.0;
  const double psi = fast_atan2(y, x);  // [0, π]; π only by rounding a tiny y
  e.angles.setConstant(1, (psi >= pi ? psi - pi : psi) + 0.0);
  return true;
}

Ellipsoid to_ellipsoid(const EllipsoidValues& v) {
  Ellipsoid e;
  e.semi_axes = v.semi_axes;
  e.axes = v.axes;
  e.angles = v.angles;
  e.kappa_r = v.kappa_r;
  return e;
}

Ellipsoid ellipsoid_of_svd(const MapSvd& svd) {
  EllipsoidValues v;
  ellipsoid_of_svd(svd, v);
  return to_ellipsoid(v);
}

template <class Vector>
Conditioning conditioning_of(const Vector& s) {
  Conditioning c;
  if (s.size() == 0) return c;
  c.sigma_max = s(0);
  c.sigma_min = s(s.size() - 1);
  c.w = s.prod();
  c.singular = is_singular(s);
  if (c.sigma_max > 0) c.kappa_r = c.sigma_min / c.sigma_max;
  if (c.singular) return c;
  const double ratio = c.sigma_max / c.sigma_min;
  c.kappa_2 = ratio * ratio;
  const auto s4 = s.array().square().square();
  if (s.size() == 2) {  // sqrt((a + b)(1/a + 1/b)) = (a + b)/sqrt(ab), with a b = (σ1 σ2)⁴
    c.kappa_F = (s4(0) + s4(1)) / (c.w * c.w);
    return c;
  }
  c.kappa_F = std::sqrt(s4.sum() * s4.inverse().sum());
  return c;
}

}  // namespace

Ellipsoid ellipsoid_of_map(const Eigen::MatrixXd& G) {
  if (G.rows() > max_task_rows || G.cols() > max_joints)
    throw std::invalid_argument("ellipsoid: expected at most " + std::to_string(max_task_rows) +
                                " rows and " + std::to_string(max_joints) + " columns");
  return ellipsoid_of_svd(svd_of(TaskMap(G)));
}

Conditioning conditioning(const Eigen::MatrixXd& J) { return conditioning_of(singular_values(J)); }

namespace {

/// μ = ½ Σ w_k e_k² over e_d's order (diagonal first, then rows of the upper triangle),
/// formed entry by entry: no e_d vector is built.
template <class Matrix>
double dci_of(const Matrix& M, const Eigen::VectorXd& weights) {
  const int n = static_cast<int>(M.rows());
  if (M.rows() != M.cols() || n == 0)
    throw std::invalid_argument("dynamic conditioning index: M must be square and non-empty");
  if (weights.size() != 0 && weights.size() != n * (n + 1) / 2)
    throw std::invalid_argument("dynamic conditioning index: expected " +
                                std::to_string(n * (n + 1) / 2) + " weights, got " +
                                std::to_string(weights.size()));
  const double sigma = M.trace() / n;
  double sum = 0;
  int k = 0;
  const auto term = [&](double e) {
    sum += (weights.size() ? weights(k) : 1.0) * e * e;
    ++k;
  };
  for (int i = 0; i < n; ++i) term(M(i, i) - sigma);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) term(M(i, j));
  return 0.5 * sum;
}

/// The joint angles' sines and cosines when the caller has them (null: the kernels evaluate them).
struct Trig {
  const double *sin_q = nullptr, *cos_q = nullptr;
};

/// J, M and g at q cut to the selected rows and joints. The kernels write into stack buffers.
/// Matrices are TaskMap/JointMatrix/JointVector or fixed-size ones of the selection's sizes.
template <class TaskMatrix, class MassMatrix, class TorqueVector>
void reduced_model(const Kernels& kernels, const double* q, const Selection& selection,
                   TaskMatrix& J, MassMatrix& M, TorqueVector& g, Trig trig = {}) {
  const int n = kernels.dof(), m = kernels.task_rows();
  double j_full[max_task_rows * max_joints], m_full[max_joints * max_joints], g_full[max_joints];
  if (trig.sin_q) {
    kernels.jacobian_sincos(q, trig.sin_q, trig.cos_q, j_full);
    kernels.mass_matrix_sincos(q, trig.sin_q, trig.cos_q, m_full);
    kernels.gravity_sincos(q, trig.sin_q, trig.cos_q, g_full);
  } else {
    kernels.jacobian(q, j_full);
    kernels.mass_matrix(q, m_full);
    kernels.gravity(q, g_full);
  }
  const int rows = static_cast<int>(selection.rows.size()),
            k = static_cast<int>(selection.joints.size());
  J.resize(rows, k);
  M.resize(k, k);
  g.resize(k);
  for (int b = 0; b < k; ++b) {
    const int jb = selection.joints[b];
    g(b) = g_full[jb];
    for (int a = 0; a < rows; ++a) J(a, b) = j_full[jb * m + selection.rows[a]];
    for (int a = 0; a < k; ++a) M(a, b) = m_full[jb * n + selection.joints[a]];
  }
}

/// The eigen procedure of manipulability_values with `Rows` task rows and `K` joints fixed at
/// compile time (Eigen::Dynamic: any, up to 3 and max_joints): the same code for every size,
/// unrolled for the small square ones a map meets (2 x 2, 3 x 3).
template <int Rows, int K>
void report(const Kernels& kernels, const double* q, Trig trig, const Selection& selection,
            const ManipulabilityOptions& options, ManipulabilityValues& r) {
  constexpr int max_rows = Rows == Eigen::Dynamic ? max_task_rows : Rows,
                max_k = K == Eigen::Dynamic ? max_joints : K;
  using Task = Eigen::Matrix<double, Rows, K, 0, max_rows, max_k>;
  using Mass = Eigen::Matrix<double, K, K, 0, max_k, max_k>;
  Task J;
  Mass M;
  Eigen::Matrix<double, K, 1, 0, max_k, 1> g;
  reduced_model(kernels, q, selection, J, M, g, trig);
  // M^-1 and det M: for a fixed 2 x 2 or 3 x 3 M, Sylvester's criterion (leading minors > 0)
  // and Eigen's cofactor inverse; otherwise a Cholesky factor. M is symmetric, so
  // J M^-1 = (M^-1 Jᵀ)ᵀ.
  Task G;
  bool positive = false;
  if constexpr (K != Eigen::Dynamic) {
    r.det_M = M.determinant();
    positive = M(0, 0) > 0 && (K < 2 || M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0) > 0) && r.det_M > 0;
    if (positive) G.noalias() = J * M.inverse();
  } else {
    const Eigen::LLT<Mass> llt(M);
    positive = llt.info() == Eigen::Success;
    const double det_L = llt.matrixLLT().diagonal().prod();
    r.det_M = det_L * det_L;
    if (positive) G = llt.solve(J.transpose()).transpose();
  }
  if (!positive) {
    std::vector<std::string> joints;
    for (int j : selection.joints) joints.push_back(std::to_string(j + 1));
    throw std::domain_error("the mass matrix of joints " + join(joints) + " at q = " +
                            vector_text(Eigen::Map<const Eigen::VectorXd>(q, kernels.dof())) +
                            " is not positive definite (a massless or degenerate model?): no "
                            "acceleration ellipse exists there");
  }
  bool closed_form = false;
  if constexpr (Rows == 2 && K == 2)
    closed_form = plane_ellipse(J, r.velocity) && plane_ellipse(G, r.acceleration);
  if (closed_form) {
    r.kinematic = conditioning_of(Eigen::Vector2d(r.velocity.semi_axes));
  } else {
    const MapSvd velocity = svd_of(J), acceleration = svd_of(G);
    r.kinematic = conditioning_of(velocity.s);
    ellipsoid_of_svd(velocity, r.velocity);
    ellipsoid_of_svd(acceleration, r.acceleration);
  }
  r.near_singular = r.kinematic.singular || r.kinematic.kappa_r < options.near_singular_kappa_r;
  r.acceleration_center.noalias() = -G * g;
  r.static_torque = g;
  r.det_J = J.rows() == J.cols() ? J.determinant() : 0.0;
  r.dci = dci_of(M, options.dci_weights);
}

}  // namespace

double dynamic_conditioning_index(const Eigen::MatrixXd& M, const Eigen::VectorXd& weights) {
  return dci_of(M, weights);
}

void manipulability_values(const Kernels& kernels, const double* q, const double* sin_q,
                           const double* cos_q, const Selection& selection,
                           const ManipulabilityOptions& options, ManipulabilityValues& r) {
  const int n = kernels.dof(), m = kernels.task_rows();
  if (selection.rows.empty() || selection.joints.empty())
    throw std::invalid_argument(
        "manipulability: the selection needs at least one task row and one joint");
  for (int row : selection.rows)
    if (row < 0 || row >= m)
      throw std::invalid_argument("manipulability: task row index " + std::to_string(row) +
                                  " out of range");
  for (int j : selection.joints)
    if (j < 0 || j >= n)
      throw std::invalid_argument("manipulability: joint index " + std::to_string(j) +
                                  " out of range");

  if (n > max_joints)
    throw std::invalid_argument("manipulability: at most " + std::to_string(max_joints) +
                                " joints");

  const std::size_t rows = selection.rows.size(), k = selection.joints.size();
  const Trig trig{sin_q, cos_q};
  if (rows == 2 && k == 2) return report<2, 2>(kernels, q, trig, selection, options, r);
  if (rows == 3 && k == 3) return report<3, 3>(kernels, q, trig, selection, options, r);
  report<Eigen::Dynamic, Eigen::Dynamic>(kernels, q, trig, selection, options, r);
}

void manipulability_values(const Kernels& kernels, const double* q, const Selection& selection,
                           const ManipulabilityOptions& options, ManipulabilityValues& r) {
  manipulability_values(kernels, q, nullptr, nullptr, selection, options, r);
}

Manipulability manipulability(const Kernels& kernels, const Eigen::VectorXd& q,
                              const Selection& selection, const ManipulabilityOptions& options) {
  if (q.size() != kernels.dof())
    throw std::invalid_argument("manipulability: expected " + std::to_string(kernels.dof()) +
                                " joint values, got " + std::to_string(q.size()));
  ManipulabilityValues v;
  manipulability_values(kernels, q.data(), selection, options, v);
  Manipulability r;
  r.q = q;
  r.kinematic = v.kinematic;
  r.near_singular = v.near_singular;
  r.velocity = to_ellipsoid(v.velocity);
  r.acceleration = to_ellipsoid(v.acceleration);
  r.acceleration_center = v.acceleration_center;
  r.det_M = v.det_M;
  r.dci = v.dci;
  r.static_torque = v.static_torque;
  if (options.sample) {
    // The sampling procedure needs the reduced J and M again (cheap beside sampling).
    TaskMap J;
    JointMatrix M;
    JointVector g;
    reduced_model(kernels, q.data(), selection, J, M, g);
    r.velocity_sampled = sampled_semi_axes(J, options.samples);
    r.acceleration_sampled = sampled_semi_axes(acceleration_map(J, M), options.samples);
  }
  const int angular = selection.angular_rows, rows = static_cast<int>(selection.rows.size());
  if (angular > 0 && angular < rows) {  // the position rows and the angular rows alone
    const auto part = [&](int first, int count, int angular_rows) {
      const Selection s{{selection.rows.begin() + first, selection.rows.begin() + first + count},
                        selection.joints,
                        angular_rows};
      const Manipulability p = manipulability(kernels, q, s, options);
      return Manipulability::TaskPart{p.kinematic,
                                      p.velocity,
                                      p.acceleration,
                                      p.velocity_sampled,
                                      p.acceleration_sampled,
                                      p.acceleration_center};
    };
    r.translational = part(0, rows - angular, 0);
    r.rotational = part(rows - angular, angular, angular);
  }
  return r;
}

std::pair<double, double> best_kappa_r(const Kernels& kernels, double q1) {
  const auto kappa_r = [&](double q2) {
    return conditioning(kernels.J(Eigen::Vector2d(q1, q2))).kappa_r;
  };
  double best = 0.01;
  for (double q2 = 0.01; q2 < pi; q2 += 0.01)
    if (kappa_r(q2) > kappa_r(best)) best = q2;
  const double golden = (std::sqrt(5.0) - 1) / 2;
  double lo = best - 0.01, hi = best + 0.01;
  while (hi - lo > 1e-10) {
    const double a = hi - golden * (hi - lo), b = lo + golden * (hi - lo);
    if (kappa_r(a) < kappa_r(b))
      lo = a;
    else
      hi = b;
  }
  const double q2 = (lo + hi) / 2;
  return {q2, kappa_r(q2)};
}

}  // namespace dhgen
