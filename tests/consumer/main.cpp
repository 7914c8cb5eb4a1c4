// Prints M(2,2) of the generated kernels at one state and exits non-zero unless M and g agree
// with the runtime's numeric reference built from the model file as it is now.
#include <cstdio>

#include "backends.hpp"
#include "planar2r/planar2r.hpp"

namespace robot = dhgen::generated::planar2r;

int main() {
  const Eigen::Matrix<double, robot::dof, 1> q(0.4, -1.3);
  double M[4];
  robot::mass_matrix(q.data(), nullptr, M);  // the file's parameter values
  const Eigen::Vector2d g = robot::gravity(q);
  const auto numeric = dhgen::make_kernels(dhgen::load_model(MODEL_FILE), "numeric");
  const double error =
      (numeric->M(q) - Eigen::Map<Eigen::Matrix2d>(M)).norm() + (numeric->g(q) - g).norm();
  std::printf("M22 %.17g error %.3g\n", M[3], error);
  return error <= 1e-12 ? 0 : 1;
}
