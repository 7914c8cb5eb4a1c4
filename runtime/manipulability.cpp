#include "manipulability.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dhgen {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double zero_component = 1e-12;
const char* const axis_names[] = {"x", "y", "z"};

/// Singular values of G, m of them (zero-padded when G has fewer columns than rows), descending.
Eigen::VectorXd singular_values(const Eigen::MatrixXd& G) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(G.rows());
  if (G.size() > 0) {
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(G).singularValues();
    s.head(sv.size()) = sv;
  }
  return s;
}

bool is_singular(const Eigen::VectorXd& s) {
  return s.size() == 0 || s(0) == 0.0 || s(s.size() - 1) <= singular_ratio * s(0);
}

Eigen::LLT<Eigen::MatrixXd> factor_mass_matrix(const Eigen::MatrixXd& M) {
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (M.rows() != M.cols() || llt.info() != Eigen::Success)
    throw std::domain_error("the mass matrix is not positive definite");
  return llt;
}

void require_nonsingular(const Eigen::MatrixXd& J, const char* what) {
  if (is_singular(singular_values(J)))
    throw std::domain_error(std::string(what) + ": J is singular (rank-deficient)");
}

/// Largest and smallest ‖G x‖ over sample directions x (unit vectors), and the x of the largest.
struct Extremes {
  double max = 0, min = 0;
  Eigen::VectorXd argmax;
};

template <class Direction>
Extremes extremes(const Eigen::MatrixXd& G, int count, Direction direction) {
  Extremes e;
  e.min = std::numeric_limits<double>::infinity();
  for (int i = 0; i < count; ++i) {
    const Eigen::VectorXd x = direction(i);
    const double norm = (G * x).norm();
    if (norm > e.max || e.argmax.size() == 0) {
      e.max = norm;
      e.argmax = x;
    }
    e.min = std::min(e.min, norm);
  }
  return e;
}

Eigen::VectorXd sampled_circle(const Eigen::MatrixXd& G, int n) {
  const Extremes e = extremes(G, n, [n](int i) {
    const double t = 2 * pi * i / n;
    return Eigen::Vector2d(std::cos(t), std::sin(t));
  });
  return Eigen::Vector2d(e.max, e.min);
}

Eigen::VectorXd sampled_sphere(const Eigen::MatrixXd& G, int n) {
  const double golden = pi * (3.0 - std::sqrt(5.0));
  const Extremes sphere = extremes(G, n, [n, golden](int i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z);
    return Eigen::Vector3d(r * std::cos(golden * i), r * std::sin(golden * i), z);
  });
  // The great circle orthogonal to the major axis's preimage holds the middle and minor axes.
  const Eigen::Vector3d a = sphere.argmax;
  const Eigen::Vector3d u = a.unitOrthogonal();
  const Eigen::Vector3d v = a.cross(u);
  const Extremes circle = extremes(G, n, [n, &u, &v](int i) {
    const double t = 2 * pi * i / n;
    return Eigen::Vector3d(std::cos(t) * u + std::sin(t) * v);
  });
  return Eigen::Vector3d(sphere.max, circle.max, std::min(sphere.min, circle.min));
}

}  // namespace

Selection make_selection(const Model& model, const std::vector<int>& axes,
                         const std::vector<int>& joints) {
  std::vector<int> wanted = axes.empty() ? model.task : axes;
  std::sort(wanted.begin(), wanted.end());
  Selection s;
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    if (wanted[i] < 0 || wanted[i] > 2)
      throw std::invalid_argument("task axis " + std::to_string(wanted[i]) + ": expected 0 (x), 1 (y) or 2 (z)");
    if (i > 0 && wanted[i] == wanted[i - 1])
      throw std::invalid_argument(std::string("task row ") + axis_names[wanted[i]] + " is given twice");
    const auto row = std::find(model.task.begin(), model.task.end(), wanted[i]);
    if (row == model.task.end()) {
      std::string rows;
      for (int t : model.task) rows += std::string(rows.empty() ? "" : ", ") + axis_names[t];
      throw std::invalid_argument(std::string("task row ") + axis_names[wanted[i]] + " is not a task row of " +
                                  model.name + " (its task rows: " + rows + ")");
    }
    s.rows.push_back(static_cast<int>(row - model.task.begin()));
  }
  const int n = model.dof();
  if (joints.empty()) {
    for (int j = 0; j < n; ++j) s.joints.push_back(j);
    return s;
  }
  s.joints = joints;
  std::sort(s.joints.begin(), s.joints.end());
  for (std::size_t i = 0; i < s.joints.size(); ++i) {
    if (s.joints[i] < 0 || s.joints[i] >= n)
      throw std::invalid_argument("joint " + std::to_string(s.joints[i] + 1) + ": " + model.name +
                                  " has joints 1.." + std::to_string(n));
    if (i > 0 && s.joints[i] == s.joints[i - 1])
      throw std::invalid_argument("joint " + std::to_string(s.joints[i] + 1) + " is given twice");
  }
  return s;
}

Eigen::VectorXd canonical_axis(const Eigen::VectorXd& v) {
  std::vector<int> order;
  if (v.size() == 2) order = {1, 0};
  else if (v.size() == 3) order = {1, 0, 2};
  else for (int i = 0; i < v.size(); ++i) order.push_back(i);
  // Adding 0.0 turns -0.0 into +0.0, so that printed axes are free of "-0".
  for (int i : order)
    if (std::abs(v(i)) > zero_component) return (v(i) < 0 ? -v : v).array() + 0.0;
  return v.array() + 0.0;
}

Ellipsoid ellipsoid_of_map(const Eigen::MatrixXd& G) {
  const int m = static_cast<int>(G.rows());
  Ellipsoid e;
  e.semi_axes = singular_values(G);
  e.axes = Eigen::MatrixXd::Identity(m, m);
  if (G.size() > 0) e.axes = Eigen::JacobiSVD<Eigen::MatrixXd>(G, Eigen::ComputeFullU).matrixU();
  for (int i = 0; i < m; ++i) e.axes.col(i) = canonical_axis(e.axes.col(i));
  if (m > 0 && e.semi_axes(0) > 0) e.kappa_r = e.semi_axes(m - 1) / e.semi_axes(0);
  if (m == 2) {
    // The sign rule puts the major axis in the upper half-plane: atan2 lands in [0, π].
    double psi = std::atan2(e.axes(1, 0), e.axes(0, 0));
    if (psi >= pi) psi -= pi;
    e.angles = Eigen::VectorXd::Constant(1, psi);
  } else if (m == 3) {
    e.angles = e.axes.col(0).unaryExpr([](double c) { return std::acos(std::clamp(c, -1.0, 1.0)); });
  }
  return e;
}

Eigen::VectorXd sampled_semi_axes(const Eigen::MatrixXd& G, int samples) {
  if (G.rows() != G.cols()) return {};
  if (G.rows() == 2) return sampled_circle(G, samples > 0 ? samples : default_circle_samples);
  if (G.rows() == 3) return sampled_sphere(G, samples > 0 ? samples : default_sphere_samples);
  return {};
}

Conditioning conditioning(const Eigen::MatrixXd& J) {
  const Eigen::VectorXd s = singular_values(J);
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
  c.kappa_F = std::sqrt(s.array().pow(4).sum() * s.array().pow(-4).sum());
  return c;
}

Eigen::MatrixXd velocity_shape(const Eigen::MatrixXd& J) {
  require_nonsingular(J, "velocity shape matrix");
  return (J * J.transpose()).inverse();
}

Eigen::MatrixXd acceleration_map(const Eigen::MatrixXd& J, const Eigen::MatrixXd& M) {
  if (J.cols() != M.rows())
    throw std::invalid_argument("acceleration map: J has " + std::to_string(J.cols()) +
                                " columns, M is " + std::to_string(M.rows()) + " x " +
                                std::to_string(M.cols()));
  // M is symmetric, so J M^-1 = (M^-1 Jᵀ)ᵀ.
  return factor_mass_matrix(M).solve(J.transpose()).transpose();
}

Eigen::MatrixXd acceleration_shape(const Eigen::MatrixXd& J, const Eigen::MatrixXd& M) {
  const Eigen::MatrixXd G = acceleration_map(J, M);
  require_nonsingular(J, "acceleration shape matrix");
  return (G * G.transpose()).inverse();
}

Eigen::MatrixXd acceleration_shape_square(const Eigen::MatrixXd& J, const Eigen::MatrixXd& M) {
  if (J.rows() != J.cols())
    throw std::invalid_argument("acceleration shape (square form): J is " + std::to_string(J.rows()) +
                                " x " + std::to_string(J.cols()) + ", expected square");
  if (M.rows() != J.rows() || M.cols() != J.cols())
    throw std::invalid_argument("acceleration shape (square form): M must be " +
                                std::to_string(J.rows()) + " x " + std::to_string(J.rows()));
  require_nonsingular(J, "acceleration shape matrix (square form)");
  const Eigen::MatrixXd MJinv = M * J.inverse();
  return MJinv.transpose() * MJinv;
}

Eigen::VectorXd dci_deviation(const Eigen::MatrixXd& M) {
  const int n = static_cast<int>(M.rows());
  const Eigen::MatrixXd E = M - (M.trace() / n) * Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd e(n * (n + 1) / 2);
  int k = 0;
  for (int i = 0; i < n; ++i) e(k++) = E(i, i);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) e(k++) = E(i, j);
  return e;
}

double dynamic_conditioning_index(const Eigen::MatrixXd& M, const Eigen::VectorXd& weights) {
  if (M.rows() != M.cols() || M.rows() == 0)
    throw std::invalid_argument("dynamic conditioning index: M must be square and non-empty");
  const Eigen::VectorXd e = dci_deviation(M);
  if (weights.size() == 0) return 0.5 * e.squaredNorm();
  if (weights.size() != e.size())
    throw std::invalid_argument("dynamic conditioning index: expected " + std::to_string(e.size()) +
                                " weights, got " + std::to_string(weights.size()));
  return 0.5 * e.dot(weights.cwiseProduct(e));
}

Manipulability manipulability(const Kernels& kernels, const Eigen::VectorXd& q,
                              const Selection& selection, const ManipulabilityOptions& options) {
  const int n = kernels.dof(), m = kernels.task_rows();
  if (q.size() != n)
    throw std::invalid_argument("manipulability: expected " + std::to_string(n) +
                                " joint values, got " + std::to_string(q.size()));
  if (selection.rows.empty() || selection.joints.empty())
    throw std::invalid_argument("manipulability: the selection needs at least one task row and one joint");
  for (int r : selection.rows)
    if (r < 0 || r >= m) throw std::invalid_argument("manipulability: task row index " + std::to_string(r) + " out of range");
  for (int j : selection.joints)
    if (j < 0 || j >= n) throw std::invalid_argument("manipulability: joint index " + std::to_string(j) + " out of range");

  const Eigen::MatrixXd J = kernels.J(q)(selection.rows, selection.joints);
  const Eigen::MatrixXd M = kernels.M(q)(selection.joints, selection.joints);
  const Eigen::VectorXd g = kernels.g(q)(selection.joints);
  const Eigen::MatrixXd G = acceleration_map(J, M);

  Manipulability r;
  r.q = q;
  r.kinematic = conditioning(J);
  r.near_singular = r.kinematic.singular || r.kinematic.kappa_r < options.near_singular_kappa_r;
  r.velocity = ellipsoid_of_map(J);
  r.velocity_sampled = sampled_semi_axes(J, options.samples);
  r.acceleration = ellipsoid_of_map(G);
  r.acceleration_sampled = sampled_semi_axes(G, options.samples);
  r.acceleration_center = -G * g;
  r.det_M = M.determinant();
  r.dci = dynamic_conditioning_index(M, options.dci_weights);
  r.static_torque = g;
  return r;
}

}  // namespace dhgen
