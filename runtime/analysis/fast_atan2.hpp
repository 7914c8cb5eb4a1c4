#pragma once
// atan2 of our own for the per-point analyses (maps, placements): glibc's atan2 is correctly
// rounded and takes 20-25 ns here, a quarter of the 2R map's time per point; this one takes a
// fraction of that and stays within 2 ulp of it (tests/test_fast_atan2.cpp: 10^7 pairs).

#include <algorithm>
#include <cmath>

namespace dhgen {

/// atan2(y, x) within 2 ulp of libm's, with its quadrants and signed zeros; zeros, infinities
/// and NaN are handed to std::atan2. The octant reduction takes t = min/max of |x|, |y| into
/// [0, 1], then t > tan(π/8) into u = (t − 1)/(t + 1) (atan t = π/4 + atan u), so |u| <= tan(π/8);
/// atan u = u + u z P(z), z = u², with P of degree 10 fitted by least squares on Chebyshev nodes
/// (tools/atan2_coefficients.py; relative error of the formula 1.4e-18, far below rounding).
inline double fast_atan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  constexpr double huge = 1.7976931348623157e308;
  if (!(ax <= huge && ay <= huge) || (ax == 0 && ay == 0)) return std::atan2(y, x);
  const bool steep = ay > ax;
  const double small = std::min(ax, ay), large = std::max(ax, ay);
  // (t − 1)/(t + 1) with t = small/large, without rounding t first.
  const bool reduced_by_pi_4 = small > 0.41421356237309503 * large;  // t > tan(π/8)
  const double u = reduced_by_pi_4 ? (small - large) / (small + large) : small / large;
  const double z = u * u, z2 = z * z, z4 = z2 * z2;
  constexpr double c[] = {-0.33333333333333187, 0.19999999999951815,  -0.14285714280044026,
                          0.11111110776759447,  -0.09090897585414695, 0.07692057439988456,
                          -0.06663075229586649, 0.05847696323165607,  -0.05038499894536994,
                          0.03804554892856584,  -0.017887779925664465};
  // Estrin's scheme: four short chains instead of one of ten.
  const double p = (c[0] + c[1] * z) + (c[2] + c[3] * z) * z2 +
                   ((c[4] + c[5] * z) + (c[6] + c[7] * z) * z2) * z4 +
                   ((c[8] + c[9] * z) + c[10] * z2) * (z4 * z4);
  const double atan_u = u + u * z * p;
  // θ = k π/4 ± atan u: x >= 0 gives b or π/2 − b, x < 0 gives π − b or π/2 + b (b = π/4 or 0
  // plus atan u); k π/4 in two parts, so that the constant adds no rounding of its own.
  constexpr double hi[] = {0.0, 0.7853981633974483, 1.5707963267948966, 2.356194490192345,
                           3.141592653589793};
  constexpr double lo[] = {0.0, 3.061616997868383e-17, 6.123233995736766e-17,
                           9.184850993605148e-17, 1.2246467991473532e-16};
  const bool negative_x = std::signbit(x);
  const int b = reduced_by_pi_4 ? 1 : 0;
  const int k = steep ? (negative_x ? 2 + b : 2 - b) : (negative_x ? 4 - b : b);
  const double turned = steep == negative_x ? atan_u : -atan_u;
  return std::copysign(hi[k] + (lo[k] + turned), y);
}

}  // namespace dhgen
