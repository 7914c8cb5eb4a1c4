#include "kernels/mass_matrix_solve.hpp"

#include <Eigen/Cholesky>
#include <limits>
#include <stdexcept>
#include <string>

namespace dhgen {

void solve_mass_matrix(const double* M, int n, const double* B, int cols, double* X) {
  constexpr int cap = max_joints;
  if (n > cap)
    throw std::invalid_argument("mass matrix solve: expected at most " + std::to_string(cap) +
                                " joints, got " + std::to_string(n));
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, cap, cap>;
  const Eigen::Map<const Eigen::MatrixXd> m(M, n, n), b(B, n, cols);
  Eigen::Map<Eigen::MatrixXd> x(X, n, cols);
  const Eigen::LDLT<Mat> ldlt{Mat(m)};
  const double scale = m.diagonal().maxCoeff();
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * scale)) {
    x.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  for (int c = 0; c < cols; ++c) x.col(c) = ldlt.solve(b.col(c));
}

}  // namespace dhgen
