// The generated kernels of the planar 2R alone (no dhgen runtime): M and g at one state against
// the closed form of two uniform rods (docs/methods.md §2); exits non-zero unless they agree.
#include <cmath>
#include <cstdio>

#include "planar2r/planar2r.hpp"

namespace robot = dhgen::generated::planar2r;

int main() {
  const double q1 = 0.4, q2 = -1.3, m1 = 1, m2 = 1, a1 = 0.25, a2 = 0.25, g0 = 9.81;
  const double lc1 = a1 / 2, lc2 = a2 / 2, I1 = m1 * a1 * a1 / 12, I2 = m2 * a2 * a2 / 12;
  const double M12 = I2 + m2 * (lc2 * lc2 + a1 * lc2 * std::cos(q2));
  const double M[4] = {
      I1 + I2 + m1 * lc1 * lc1 + m2 * (a1 * a1 + lc2 * lc2 + 2 * a1 * lc2 * std::cos(q2)), M12, M12,
      I2 + m2 * lc2 * lc2};
  const double c1 = std::cos(q1), c12 = std::cos(q1 + q2);
  const double g[2] = {(m1 * lc1 + m2 * a1) * g0 * c1 + m2 * lc2 * g0 * c12, m2 * lc2 * g0 * c12};
  const Eigen::Matrix<double, robot::dof, 1> q(q1, q2);
  double generated_M[4];
  robot::mass_matrix(q.data(), nullptr, generated_M);  // the file's parameter values
  const Eigen::Vector2d generated_g = robot::gravity(q);
  double error = 0;
  for (int i = 0; i < 4; ++i) error = std::fmax(error, std::fabs(generated_M[i] - M[i]));
  for (int i = 0; i < 2; ++i) error = std::fmax(error, std::fabs(generated_g[i] - g[i]));
  std::printf("M22 %.17g error %.3g\n", generated_M[3], error);
  return error <= 1e-12 ? 0 : 1;
}
