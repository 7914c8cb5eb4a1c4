#include "base_parameters.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <random>
#include <stdexcept>

namespace dhgen {

namespace {

constexpr int sampled_states = 30;
// A column is independent of the kept ones when the part of it they do not explain is at
// least this fraction of its norm; structural dependencies leave rounding (~1e-15), and
// the weakest independent columns of the bundled arms leave ~1e-4.
constexpr double independence_tolerance = 1e-8;
// A column whose norm is below this fraction of the largest one is zero.
constexpr double zero_tolerance = 1e-10;
// Coefficients of the map below this (relative to 1) are rounding.
constexpr double coefficient_tolerance = 1e-11;

Eigen::MatrixXd stacked_regressor(const RegressorFunction& regressor, int n) {
  const int p = parameters_per_body * n;
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-2, 2), accel(-5, 5);
  Eigen::MatrixXd W(sampled_states * n, p), Y(n, p);
  Eigen::VectorXd q(n), qd(n), qdd(n);
  for (int s = 0; s < sampled_states; ++s) {
    for (int j = 0; j < n; ++j) {
      q[j] = angle(rng);
      qd[j] = rate(rng);
      qdd[j] = accel(rng);
    }
    regressor(q.data(), qd.data(), qdd.data(), Y.data());
    W.middleRows(s * n, n) = Y;
  }
  return W;
}

/// Columns of W taken in order, each kept when it is independent of those kept before
/// (Gram-Schmidt, twice for orthogonality).
std::vector<int> independent_columns(const Eigen::MatrixXd& W) {
  const double largest = W.colwise().norm().maxCoeff();
  std::vector<int> kept;
  Eigen::MatrixXd Q(W.rows(), 0);
  for (int j = 0; j < W.cols(); ++j) {
    const double norm = W.col(j).norm();
    if (!(norm > zero_tolerance * largest)) continue;
    Eigen::VectorXd r = W.col(j);
    for (int pass = 0; pass < 2; ++pass) r -= Q * (Q.transpose() * r);
    if (r.norm() <= independence_tolerance * norm) continue;
    Q.conservativeResize(Eigen::NoChange, Q.cols() + 1);
    Q.col(Q.cols() - 1) = r / r.norm();
    kept.push_back(j);
  }
  return kept;
}

}  // namespace

std::vector<std::string> standard_parameter_names(int dof) {
  static const char* const names[parameters_per_body] = {"m",   "mx",  "my",  "mz",  "Ixx",
                                                         "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
  std::vector<std::string> out;
  for (int k = 1; k <= dof; ++k)
    for (const char* name : names) out.push_back(name + std::to_string(k));
  return out;
}

std::string numeric_sum(const Eigen::RowVectorXd& coefficients,
                        const std::vector<std::string>& names) {
  std::string out;
  for (Eigen::Index j = 0; j < coefficients.size(); ++j) {
    const double c = coefficients[j];
    if (c == 0) continue;
    const std::string size = std::abs(c) == 1 ? "" : fmt::format("{:.6g} ", std::abs(c));
    out += out.empty() ? (c < 0 ? "-" : "") : (c < 0 ? " - " : " + ");
    out += size + names.at(j);
  }
  return out;
}

std::string BaseParameters::grouping(int i, const std::vector<std::string>& names) const {
  return numeric_sum(map.row(i), names);
}

BaseParameters find_base_parameters(const RegressorFunction& regressor, int dof) {
  if (dof == 0) return {};
  const Eigen::MatrixXd W = stacked_regressor(regressor, dof);
  BaseParameters base;
  base.states = sampled_states;
  base.columns = independent_columns(W);
  const int b = base.count(), p = static_cast<int>(W.cols());

  // Rank by QR with column pivoting, columns scaled to unit norm (zero columns stay zero).
  Eigen::VectorXd scale = W.colwise().norm().transpose();
  const double largest = scale.maxCoeff();
  for (int j = 0; j < p; ++j) scale[j] = scale[j] > zero_tolerance * largest ? 1 / scale[j] : 0;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(W * scale.asDiagonal());
  qr.setThreshold(independence_tolerance);
  base.rank = static_cast<int>(qr.rank());
  if (base.rank != b)
    throw std::runtime_error(
        fmt::format("base parameters: the pivoted QR finds rank {} but the column selection {} "
                    "independent columns; the regressor is numerically ambiguous",
                    base.rank, b));

  // Each standard column as a combination of the kept ones: W_kept beta = W.
  Eigen::MatrixXd kept(W.rows(), b);
  for (int i = 0; i < b; ++i) kept.col(i) = W.col(base.columns[i]);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> solver(kept);
  base.map = solver.solve(W);
  for (int i = 0; i < b; ++i) base.map.col(base.columns[i]) = Eigen::VectorXd::Unit(b, i);
  // Rounding below the 12th significant digit is the least squares' own: dropped, so that
  // exact coefficients (0.25 for a link length) print as such.
  base.map = base.map.unaryExpr([](double c) {
    return std::abs(c) < coefficient_tolerance ? 0.0 : std::stod(fmt::format("{:.12g}", c));
  });

  const Eigen::MatrixXd unit = kept * kept.colwise().norm().cwiseInverse().asDiagonal();
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(unit).singularValues();
  base.condition = b == 0 ? 0 : sigma[0] / sigma[b - 1];
  return base;
}

}  // namespace dhgen
