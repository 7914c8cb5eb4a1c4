// The shape matrices of the ellipses as the thesis writes them (docs/methods.md §5, §6): the
// velocity shape (J Jᵀ)^-1, the acceleration map J M^-1 and its shape in the general and the
// square form, and the dynamic conditioning index's deviation vector.
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <stdexcept>
#include <string>

#include "analysis/manipulability.hpp"
#include "analysis/manipulability_detail.hpp"

namespace dhgen {
namespace {

using manipulability_detail::is_singular;
using manipulability_detail::singular_values;

Eigen::LLT<Eigen::MatrixXd> factor_mass_matrix(const Eigen::MatrixXd& M) {
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (M.rows() != M.cols() || llt.info() != Eigen::Success)
    throw std::domain_error(
        "the mass matrix is not positive definite (a massless or degenerate "
        "model?): no acceleration ellipse exists");
  return llt;
}

void require_nonsingular(const Eigen::MatrixXd& J, const char* what) {
  if (is_singular(singular_values(J)))
    throw std::domain_error(std::string(what) + ": J is singular (rank-deficient)");
}

}  // namespace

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
    throw std::invalid_argument("acceleration shape (square form): J is " +
                                std::to_string(J.rows()) + " x " + std::to_string(J.cols()) +
                                ", expected square");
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

}  // namespace dhgen
