// What manipulability.cpp (the eigen procedure) and manipulability_shapes.cpp (the shape
// matrices) share: the singular values of a map and the singularity test on them. Internal to
// the runtime.
#pragma once

#include <Eigen/Core>

#include "analysis/manipulability.hpp"

namespace dhgen::manipulability_detail {

/// The singular values of G, descending, as many as G has rows (zero-padded): from the Gram
/// matrix G Gᵀ where that is well conditioned, else from an SVD (manipulability.cpp, svd_of).
Eigen::VectorXd singular_values(const Eigen::MatrixXd& G);

/// Whether descending singular values `s` are those of a rank-deficient map, to rounding
/// (σ_min <= singular_ratio σ_max).
template <class Vector>
bool is_singular(const Vector& s) {
  return s.size() == 0 || s(0) == 0.0 || s(s.size() - 1) <= singular_ratio * s(0);
}

}  // namespace dhgen::manipulability_detail
