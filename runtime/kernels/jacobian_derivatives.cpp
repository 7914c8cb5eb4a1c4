#include "kernels/jacobian_derivatives.hpp"
#include "kernels/numeric_reference.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/AutoDiff>

namespace dhgen {

namespace {

using Dual = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
constexpr int max_task = 6;
template <class S>
using TaskMat = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic, 0, max_task, max_joints>;

/// sqrt(det(J J^T)) as the product of the diagonal of the Cholesky factor of J J^T.
Dual manipulability(const TaskMat<Dual>& J) {
  const Eigen::Index m = J.rows();
  Eigen::Matrix<Dual, Eigen::Dynamic, Eigen::Dynamic, 0, max_task, max_task> A = J * J.transpose();
  Eigen::Matrix<Dual, Eigen::Dynamic, Eigen::Dynamic, 0, max_task, max_task> L(m, m);
  Dual w = 1.0;
  for (Eigen::Index j = 0; j < m; ++j) {
    Dual pivot = A(j, j);
    for (Eigen::Index c = 0; c < j; ++c) pivot -= L(j, c) * L(j, c);
    L(j, j) = sqrt(pivot);
    for (Eigen::Index i = j + 1; i < m; ++i) {
      Dual sum = A(i, j);
      for (Eigen::Index c = 0; c < j; ++c) sum -= L(i, c) * L(j, c);
      L(i, j) = sum / L(j, j);
    }
    w *= L(j, j);
  }
  return w;
}

}  // namespace

void jacobian_hessian_by_rates(const Kernels& k, const double* q, double* out) {
  const int n = k.dof(), m = k.task_rows();
  std::array<double, max_joints> unit{};
  for (int j = 0; j < n; ++j) {
    unit[j] = 1.0;
    k.jacobian_dot(q, unit.data(), out + static_cast<std::ptrdiff_t>(j) * m * n);
    unit[j] = 0.0;
  }
}

void manipulability_gradient_by_duals(const Kernels& k, const double* q, double* out) {
  const int n = k.dof(), m = k.task_rows();
  TaskMat<double> J(m, n), dJ(m, n);
  k.jacobian(q, J.data());
  std::array<double, max_joints> unit{};
  TaskMat<Dual> Je(m, n);
  for (int j = 0; j < n; ++j) {
    unit[j] = 1.0;
    k.jacobian_dot(q, unit.data(), dJ.data());
    unit[j] = 0.0;
    for (int c = 0; c < n; ++c)
      for (int r = 0; r < m; ++r) Je(r, c) = Dual(J(r, c), Eigen::Matrix<double, 1, 1>(dJ(r, c)));
    const double dw = manipulability(Je).derivatives()[0];
    out[j] = std::isfinite(dw) ? dw : std::numeric_limits<double>::quiet_NaN();
  }
}

}  // namespace dhgen

namespace dhgen {

// The numeric reference's two Jacobian-derivative kernels, by the functions above.
void NumericReference::jacobian_hessian(const double* q, double* out) const {
  jacobian_hessian_by_rates(*this, q, out);
}

void NumericReference::manipulability_gradient(const double* q, double* out) const {
  manipulability_gradient_by_duals(*this, q, out);
}

}  // namespace dhgen
