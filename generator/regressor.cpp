// The inertial-parameter regressor (docs/methods.md §8). Newton-Euler is linear in each
// body's mass m, first moment h and inertia I about its joint frame's origin:
// F = m a + U h and N = I wd + w x (I w) + h x a (newton_euler.cpp), so column (k, p) of Y is
// the torque that body k's wrench for the unit value of parameter p alone causes at joints
// k, k-1, ..., 1 (Khalil & Dombre, Modeling, Identification and Control of Robots, 2002, ch. 10).
#include <tuple>

#include "algorithms.hpp"
#include "base_parameters.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

/// Force and moment about the origin of body k's wrench for standard parameter p alone.
std::pair<Vec3, Vec3> unit_wrench(Algebra& alg, const BodyMotion& b, int p) {
  const Vec3 zero{0, 0, 0};
  if (p == 0) return {b.a, zero};
  if (p <= 3) {
    const int i = p - 1;
    Vec3 e = zero;
    e[i] = 1;
    return {column(b.U, i), alg.cross(e, b.a)};
  }
  // Ixx, Ixy, Ixz, Iyy, Iyz, Izz: the symmetric unit matrix with a one at (r, c) and (c, r).
  static const int row[] = {0, 0, 0, 1, 1, 2}, col[] = {0, 1, 2, 1, 2, 2};
  Mat3 E{zero, zero, zero};
  E[row[p - 4]][col[p - 4]] = E[col[p - 4]][row[p - 4]] = 1;
  return {zero, alg.add(alg.mul(E, b.wd), alg.cross(b.w, alg.mul(E, b.w)))};
}

}  // namespace

std::vector<ex> regressor(Derivation& d) {
  const int n = d.n();
  const std::vector<BodyMotion> motion = body_motions(d, NewtonEulerTerms{});
  std::vector<ex> Y(static_cast<std::size_t>(n) * parameters_per_body * n, 0);
  for (int k = 0; k < n; ++k)
    for (int p = 0; p < parameters_per_body; ++p) {
      const int column = parameters_per_body * k + p;
      auto [f, m] = unit_wrench(d.alg, motion[k], p);
      for (int j = k;; --j) {
        Y[column * n + j] = d.revolute(j) ? m[2] : f[2];
        if (j == 0) break;
        std::tie(f, m) = wrench_to_parent(d, j, f, m);
      }
    }
  return Y;
}

}  // namespace dhgen
