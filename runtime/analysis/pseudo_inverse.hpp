// J⁺, the pseudo-inverse of a task Jacobian (docs/methods.md §3): the one home of its two forms,
// both on Eigen's decompositions, which agree to rounding away from singularities. Two solves
// stay where they are, as their numbers are their own: the numeric IK's Levenberg-Marquardt
// step (ik_numeric.cpp, an LDLT of J Jᵀ + μ I) and the self-motion's complete orthogonal
// decomposition (self_motion.cpp).
//  - damped_pseudo_inverse: through Eigen's SVD J = U S Vᵀ, V diag(s / (s² + λ²)) Uᵀ b: the
//    inverse (square J) or the minimum-norm least-squares solution at λ = 0, damped least
//    squares (Nakamura & Hanafusa 1986) at λ > 0, finite at a singularity (ik.hpp's
//    inverse_velocity and inverse_acceleration);
//  - PseudoInverse: factorised once per J, LU or the Gram matrix's Cholesky factor, without
//    allocation (trajectories, their Newton steps).
// Internal to the runtime.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <limits>

namespace dhgen {

/// J⁺ b with damping λ (0: undamped) from the SVD of J, which must hold the thin U and V.
inline Eigen::VectorXd damped_pseudo_inverse(const Eigen::JacobiSVD<Eigen::MatrixXd>& svd,
                                             const Eigen::VectorXd& b, double damping) {
  const Eigen::VectorXd& s = svd.singularValues();
  Eigen::VectorXd gain(s.size());
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    const double denominator = s[i] * s[i] + damping * damping;
    gain[i] = denominator > 0 ? s[i] / denominator : 0.0;
  }
  return svd.matrixV() * gain.asDiagonal() * (svd.matrixU().transpose() * b);
}

/// J⁺ factorised once for several right-hand sides, for a J away from singularities (a
/// trajectory's samples, which it rejects near one): J⁻¹ by LU for a square J, Jᵀ (J Jᵀ)⁻¹ by
/// Cholesky (LLT) of the Gram matrix for more joints than rows; allocation-free for fixed or
/// bounded sizes. S names the types: Map (J), Gram (J Jᵀ), Lu (the LU of a square J), Task and
/// Joints (vectors), and `may_be_square` (false: J is never square, no LU is kept); see
/// trajectory_detail.hpp's Shapes.
template <class S>
class PseudoInverse {
 public:
  PseudoInverse(const typename S::Map& J, const typename S::Gram& gram)
      : J_(J), square_(J.rows() == J.cols()) {
    if constexpr (S::may_be_square) {
      if (square_) {
        lu_.compute(J);
        det_sign_ = lu_.determinant() > 0 ? 1 : -1;
        return;
      }
    }
    L_.compute(gram);
    factored_ = L_.info() == Eigen::Success;
  }
  /// J⁺ b; not finite when J Jᵀ is not positive definite (J singular).
  typename S::Joints solve(const typename S::Task& b) const {
    if constexpr (S::may_be_square)
      if (square_) return lu_.solve(b);
    if (!factored_) return S::Joints::Constant(J_.cols(), std::numeric_limits<double>::quiet_NaN());
    typename S::Task y = b;
    L_.solveInPlace(y);
    return J_.transpose() * y;
  }
  /// The sign of det J, 0 unless J is square.
  signed char det_sign() const { return det_sign_; }

 private:
  const typename S::Map& J_;
  Eigen::LLT<typename S::Gram> L_;
  typename S::Lu lu_;
  bool square_, factored_ = true;
  signed char det_sign_ = 0;
};

}  // namespace dhgen
