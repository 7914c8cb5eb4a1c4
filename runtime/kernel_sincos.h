/* Sines and cosines of several angles at once, for the generated kernels.
 *
 * Every generated source holds a copy of this file (as it holds kernel_abi.h), so that it
 * compiles with nothing but Eigen. sincos(n, x, s, c) sets s[i] = sin(x[i]) and c[i] =
 * cos(x[i]) for the n angles a kernel needs, a few lanes at a time with the compiler's vector
 * extensions (SSE2: 2 lanes; AVX: 4), all lanes through the same straight-line code:
 *   - argument reduction x = k pi/2 + y by Cody and Waite's method with pi/2 in three parts
 *     (33 + 33 + 53 bits, as fdlibm's __ieee754_rem_pio2 holds it; k pi/2 for k < 2^20 is
 *     then exact in its first two parts), y kept as a double-double y0 + y1;
 *   - fdlibm's minimax polynomials __kernel_sin and __kernel_cos on [-pi/4, pi/4] (relative
 *     error below 2^-57), which take the tail y1 into account;
 *   - the quadrant k mod 4 chooses and signs the two results.
 * Accuracy (tests/test_kernel_sincos.cpp): within 1 ulp of glibc's libm over 10^7 angles in
 * [-1e4, 1e4], identical to it at 0, -0 and at the doubles nearest k pi/2. Over [-1e5, 1e5]
 * the double nearest a multiple of pi/2 comes within 2^-60.5 of it (k = 29): the three parts
 * give y to about 2^-56 relative even there. Angles beyond 1e5 in magnitude, infinities and
 * NaN are passed to libm (std::sin, std::cos), as is every angle when the compiler has no
 * vector extensions, when it is told that floating-point arithmetic may be reassociated
 * (-ffast-math), or when DHGEN_SINCOS_LIBM is defined.
 * Costs (docs/benchmarks.md): about 2.5 ns for each sine-cosine pair on the benchmark machine
 * at 2 lanes, against about 12 ns for libm's sincos. */
#ifndef DHGEN_KERNEL_SINCOS_H
#define DHGEN_KERNEL_SINCOS_H

#include <cmath>
#include <cstdint>
#include <cstring>

namespace dhgen {
namespace trig {
namespace {

/// The largest magnitude the vectorised reduction is used for; larger angles go to libm.
constexpr double vector_limit = 1e5;

#if defined(__GNUC__) && !defined(__FAST_MATH__) && !defined(DHGEN_SINCOS_LIBM)

#ifdef __AVX__
constexpr int lanes = 4;
#else
constexpr int lanes = 2;
#endif
typedef double vdouble __attribute__((vector_size(8 * lanes)));
typedef std::uint64_t vbits __attribute__((vector_size(8 * lanes)));

/// sin and cos of `lanes` angles of magnitude at most vector_limit.
inline void sincos_lanes(const double* angle, double* sine, double* cosine) {
  vdouble x;
  std::memcpy(&x, angle, sizeof x);
  // k = round(x 2/pi): adding 1.5 2^52 rounds to an integer, whose low bits are k's.
  const double shifter = 0x1.8p52;
  const vdouble shifted = x * 0x1.45f306dc9c883p-1 + shifter;
  const vbits quadrant = (vbits)shifted;
  const vdouble k = shifted - shifter;
  // y = x - k (p1 + p2 + p3 + p3t): the products by p1, p2 and p3 are exact, x - k p1 too;
  // two TwoSums keep y0 + y1 exact up to the rounding of k p3t (and of k p3 - e, which only
  // matters when y is not small). Each step subtracts, so that -0 stays -0.
  const vdouble r = x - k * 0x1.921fb54400000p+0;
  const vdouble a = k * 0x1.0b4611a600000p-34;
  const vdouble s = r - a, sb = s - r;
  const vdouble e = (r - (s - sb)) - (a + sb);  // s + e = r - a
  const vdouble w = k * 0x1.3198a2e000000p-69 - e;
  const vdouble h = s - w, hb = h - s;
  const vdouble t = k * 0x1.b839a252049c1p-104 - ((s - (h - hb)) - (w + hb));  // h - t = s - w
  const vdouble y0 = h - t;
  const vdouble y1 = (h - y0) - t;
  // fdlibm's __kernel_sin(y0, y1) and __kernel_cos(y0, y1).
  const vdouble z = y0 * y0, z2 = z * z, v = z * y0;
  const vdouble rs = 0x1.111111110f8a6p-7 + z * (-0x1.a01a019c161d5p-13 + z * 0x1.71de357b1fe7dp-19) +
                     z * z2 * (-0x1.ae5e68a2b9cebp-26 + z * 0x1.5d93a5acfd57cp-33);
  const vdouble sin_y = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * -0x1.5555555555549p-3);
  const vdouble rc = z * (0x1.555555555554cp-5 + z * (-0x1.6c16c16c15177p-10 + z * 0x1.a01a019cb1590p-16)) +
                     z2 * z2 * (-0x1.27e4f809c52adp-22 + z * (0x1.1ee9ebdb4b1c4p-29 + z * -0x1.8fae9be8838d4p-37));
  const vdouble hz = 0.5 * z, one_hz = 1.0 - hz;
  const vdouble cos_y = one_hz + (((1.0 - one_hz) - hz) + (z * rc - y0 * y1));
  // Quadrant k mod 4: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s).
  const vbits odd = -(quadrant & 1);
  const vbits sv = (vbits)sin_y, cv = (vbits)cos_y;
  const vbits sin_bits = ((cv & odd) | (sv & ~odd)) ^ ((quadrant & 2) << 62);
  const vbits cos_bits = ((sv & odd) | (cv & ~odd)) ^ (((quadrant + 1) & 2) << 62);
  std::memcpy(sine, &sin_bits, sizeof sin_bits);
  std::memcpy(cosine, &cos_bits, sizeof cos_bits);
}

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n.
inline void sincos(int n, const double* x, double* s, double* c) {
  int i = 0;
  for (; i + lanes <= n; i += lanes) sincos_lanes(x + i, s + i, c + i);
  if (i < n) {
    double xs[lanes] = {}, ss[lanes], cs[lanes];
    std::memcpy(xs, x + i, sizeof(double) * (n - i));
    sincos_lanes(xs, ss, cs);
    std::memcpy(s + i, ss, sizeof(double) * (n - i));
    std::memcpy(c + i, cs, sizeof(double) * (n - i));
  }
  for (i = 0; i < n; ++i)
    if (!(std::fabs(x[i]) <= vector_limit)) {
      s[i] = std::sin(x[i]);
      c[i] = std::cos(x[i]);
    }
}

#else

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n.
inline void sincos(int n, const double* x, double* s, double* c) {
  for (int i = 0; i < n; ++i) {
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
}

#endif

/// (s, c) = (sin, cos)(a + b) from (s, c) = (sin, cos)(a) and (sin, cos)(b).
inline void add_angle(double& s, double& c, double sin_b, double cos_b) {
  const double sin_a = s;
  s = sin_a * cos_b + c * sin_b;
  c = c * cos_b - sin_a * sin_b;
}

}  // namespace
}  // namespace trig
}  // namespace dhgen

#endif
