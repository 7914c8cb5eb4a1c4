// Numeric solves with the mass matrix, shared by the numeric reference and the KDL peer for
// forward_dynamics and mass_matrix_inverse (kernels.hpp).
#pragma once

#include "model.hpp"

namespace dhgen {

/// X = M^-1 B for the symmetric M (n x n) and B (n x cols), column-major, by Eigen's LDL^T
/// with pivoting. Where M is singular — a pivot not above 1e-12 times M's largest diagonal
/// entry (a joint that moves no mass, docs/methods.md §4) — every entry of X is NaN, the flag
/// that Kernels::acceleration and M_inverse turn into an error. Throws std::invalid_argument
/// for n above max_joints (model.hpp; its workspace is on the stack). Does not allocate.
void solve_mass_matrix(const double* M, int n, const double* B, int cols, double* X);

}  // namespace dhgen
