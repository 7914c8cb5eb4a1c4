// Standard and base inertial parameters (docs/methods.md §8).
//
// The joint torques are linear in the 10 standard inertial parameters of every body,
// tau = Y(q, qd, qdd) pi. Some columns of Y are zero and others are combinations of earlier
// ones, so only b combinations of pi, the base parameters, are determined by the torques.
// They are found numerically as Gautier does ("Numerical calculation of the base inertial
// parameters of robots", J. Robotic Systems 8(4), 1991): Y stacked at random states, its
// rank by QR with column pivoting, and the columns taken in the standard order, each kept when
// it is independent of those kept before it. Plain Eigen, no GiNaC: the generator and the
// runtime both use it.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace dhgen {

/// Standard parameters per body: m, mx, my, mz (the first moment m c), Ixx, Ixy, Ixz, Iyy,
/// Iyz, Izz (the inertia about the joint frame's origin), in that order, in the axes of the
/// body's joint frame (docs/methods.md §8). Body k's parameters are pi[10 k .. 10 k + 9].
constexpr int parameters_per_body = 10;

/// Names of the standard parameters, joints numbered from 1: "m1", "mx1", ..., "Izz1", "m2", ...
std::vector<std::string> standard_parameter_names(int dof);

/// The base parameters of a model: pi_b = map pi, and tau = Y pi = Y_b pi_b with Y_b the
/// columns `columns` of Y.
struct BaseParameters {
  std::vector<int> columns;  // the standard parameter each base parameter leads, ascending
  Eigen::MatrixXd map;       // b x 10 n; map(i, columns[i]) = 1 and map(i, columns[j]) = 0
  int rank = 0;              // of the stacked regressor, by QR with column pivoting
  int states = 0;            // random states stacked
  double condition = 0;      // 2-norm condition number of the stacked Y_b (columns scaled to 1)

  int count() const { return static_cast<int>(columns.size()); }
  /// Base parameter i as a sum, e.g. "mx1 + 0.25 m2" (numeric_sum of its row of the map).
  std::string grouping(int i, const std::vector<std::string>& names) const;
};

/// A combination of the parameters `names` in their order, coefficients to 6 significant
/// digits (1 left out): "Izz1 + 0.0625 m2 - Ixx2".
std::string numeric_sum(const Eigen::RowVectorXd& coefficients,
                        const std::vector<std::string>& names);

/// Writes Y (n x 10 n, column-major) at (q, qd, qdd).
using RegressorFunction =
    std::function<void(const double* q, const double* qd, const double* qdd, double* Y)>;

/// The base parameters of the regressor of an arm with `dof` joints, from the regressor
/// stacked at random states (joint values in [-pi, pi], rates in [-2, 2], accelerations in
/// [-5, 5], a fixed seed: the result is reproducible). Throws std::runtime_error when the
/// column-by-column selection and the pivoted QR disagree on the rank (a numerically
/// ambiguous model).
BaseParameters find_base_parameters(const RegressorFunction& regressor, int dof);

}  // namespace dhgen
