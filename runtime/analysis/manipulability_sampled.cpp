// The numeric procedure of the ellipses (docs/methods.md §5, §6): semi-axes from the extreme
// norms over samples of the unit circle or sphere (manipulability.hpp, sampled_semi_axes).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/manipulability.hpp"

namespace dhgen {
namespace {

constexpr double pi = 3.14159265358979323846;

/// Largest and smallest ‖G x‖ over sample directions x (unit vectors), and the x of the largest.
struct Extremes {
  double max = 0, min = 0;
  Eigen::VectorXd argmax;
};

template <class Direction>
Extremes extremes(const Eigen::MatrixXd& G, int count, Direction direction) {
  Extremes e;
  e.min = std::numeric_limits<double>::infinity();
  Eigen::VectorXd image(G.rows());  // reused: no allocation per sample
  for (int i = 0; i < count; ++i) {
    const auto x = direction(i);
    image.noalias() = G * x;
    const double norm = image.norm();
    if (norm > e.max || e.argmax.size() == 0) {
      e.max = norm;
      e.argmax = x;
    }
    e.min = std::min(e.min, norm);
  }
  return e;
}

/// Extreme norms of G x over `n` equally spaced x on the unit circle (G has 2 columns).
Eigen::VectorXd sampled_circle(const Eigen::MatrixXd& G, int n) {
  const Extremes e = extremes(G, n, [n](int i) {
    const double t = 2 * pi * i / n;
    return Eigen::Vector2d(std::cos(t), std::sin(t));
  });
  return Eigen::Vector2d(e.max, e.min);
}

/// Over the unit sphere (G has 3 columns): the largest norm over a Fibonacci sphere of `n`
/// points, the largest over `n` points of the great circle orthogonal to its argument, and the
/// smallest seen on either.
Eigen::VectorXd sampled_sphere(const Eigen::MatrixXd& G, int n) {
  const double golden = pi * (3.0 - std::sqrt(5.0));
  const Extremes sphere = extremes(G, n, [n, golden](int i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z);
    return Eigen::Vector3d(r * std::cos(golden * i), r * std::sin(golden * i), z);
  });
  // The great circle orthogonal to the major axis's preimage holds the middle and minor axes.
  const Eigen::Vector3d a = sphere.argmax;
  const Eigen::Vector3d u = a.unitOrthogonal();
  const Eigen::Vector3d v = a.cross(u);
  const Extremes circle = extremes(G, n, [n, &u, &v](int i) {
    const double t = 2 * pi * i / n;
    return Eigen::Vector3d(std::cos(t) * u + std::sin(t) * v);
  });
  return Eigen::Vector3d(sphere.max, circle.max, std::min(sphere.min, circle.min));
}

}  // namespace

Eigen::VectorXd sampled_semi_axes(const Eigen::MatrixXd& G, int samples) {
  const Eigen::Index m = G.rows();
  if (m != 2 && m != 3) return {};
  const int n = samples > 0 ? samples : m == 2 ? default_circle_samples : default_sphere_samples;
  // Square: the thesis's procedure, unit x in joint space mapped through G. Otherwise the
  // support function ‖Gᵀ u‖ = max over ‖x‖ = 1 of uᵀ G x over unit task directions u, whose
  // extremes over the circle/sphere are the same singular values (zero-padded when G has
  // fewer columns than rows).
  if (G.cols() == m) return m == 2 ? sampled_circle(G, n) : sampled_sphere(G, n);
  const Eigen::MatrixXd Gt = G.transpose();
  return m == 2 ? sampled_circle(Gt, n) : sampled_sphere(Gt, n);
}

}  // namespace dhgen
