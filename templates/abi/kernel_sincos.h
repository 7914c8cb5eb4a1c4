/* Sines and cosines of several angles at once, for the generated kernels.
 *
 * Every generated source holds a copy of this file (as it holds kernel_abi.h), so that it
 * compiles with nothing but Eigen. sincos(n, x, s, c) sets s[i] = sin(x[i]) and c[i] =
 * cos(x[i]) for the n angles a kernel needs, all of them in one block of 2, 4 or 8 lanes (the
 * compiler's vector extensions: one SSE2 register per 2 lanes, AVX's per 4) through the same
 * straight-line code, so that the block costs the latency of one evaluation, not n:
 *   - argument reduction x = k pi/2 + y0 + y1 by Cody and Waite's method, pi/2 in two parts
 *     (33 + 53 bits, fdlibm's pio2_1 and pio2_1t: k pi/2 for k < 2^20 is exact in the first),
 *     y = y0 + y1 within 2^-70 of x - k pi/2 for |x| <= 1e5;
 *   - where that would lose bits (|y0| < 2^-10 with k != 0, near a multiple of pi/2: rare,
 *     one branch for the block) those lanes are reduced again with pi/2 in three parts (33 + 33
 *     + 53 bits, as fdlibm's __ieee754_rem_pio2 holds it), y0 + y1 kept as a double-double:
 *     over [-1e5, 1e5] the double nearest a multiple of pi/2 comes within 2^-60.5 of it
 *     (k = 29), and y is still good to about 2^-56 relative there;
 *   - fdlibm's minimax polynomials __kernel_sin and __kernel_cos on [-pi/4, pi/4] (relative
 *     error below 2^-57), evaluated in Estrin's scheme (short dependency chains), with the
 *     tail y1 taken into account;
 *   - the quadrant k mod 4 chooses and signs the two results.
 * Accuracy (tests/test_kernel_sincos.cpp): within 1 ulp of glibc's libm over 10^7 angles in
 * [-1e4, 1e4], identical to it at 0, -0 and at the doubles nearest k pi/2. Angles beyond 1e5
 * in magnitude, infinities and NaN are passed to libm (std::sin, std::cos), as is every angle
 * when the compiler has no vector extensions, when it is told that floating-point arithmetic
 * may be reassociated (-ffast-math), or when DHGEN_SINCOS_LIBM is defined.
 * Costs (docs/benchmarks.md): the PUMA 560's 5 angles in about a quarter of the time of 5
 * libm sincos calls.
 * atan2(y, x), for the closed-form inverse kinematics (kernel_ik.h) and the runtime's
 * per-point analyses (runtime/analysis/fast_atan2.hpp), is within 2 ulp of libm's
 * (tests/test_fast_atan2.cpp). */
#ifndef DHGEN_KERNEL_SINCOS_H
#define DHGEN_KERNEL_SINCOS_H

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>

namespace dhgen {
namespace trig {
namespace {

/// The largest magnitude the vectorised reduction is used for; larger angles go to libm.
constexpr double vector_limit = 1e5;

#if defined(__GNUC__) && !defined(__FAST_MATH__) && !defined(DHGEN_SINCOS_LIBM)

/// Vectors of L doubles (D) and of their bits (B).
template <int L>
struct Lanes {
  typedef double D __attribute__((vector_size(8 * L)));
  typedef std::int64_t B __attribute__((vector_size(8 * L)));
};

/// Whether any lane of m is negative. On x86-64 with GCC the lanes' sign bits are read by one
/// instruction ((v)movmskpd; vptestmq on 8 lanes, AVX-512F's), written as assembly because the
/// lanes of 4 and 8 are compiled only inside the functions for AVX2 and AVX-512 below, where
/// the intrinsics' declarations are not visible (clang rejects such operands outside its
/// command line's instruction set); an OR of the lanes instead adds its horizontal steps to
/// the path to the branch.
template <int L>
[[gnu::always_inline]] inline bool any_negative(const typename Lanes<L>::B& m) {
#if defined(__x86_64__) && !defined(__clang__)
  if constexpr (L == 2) {
    int bits;
#ifdef __AVX__
    asm("vmovmskpd %1, %0" : "=r"(bits) : "x"(m));
#else
    asm("movmskpd %1, %0" : "=r"(bits) : "x"(m));
#endif
    return bits != 0;
  } else if constexpr (L == 4) {
    int bits;
    asm("vmovmskpd %1, %0" : "=r"(bits) : "x"(m));
    return bits != 0;
  } else if constexpr (L == 8) {
    const typename Lanes<8>::B sign = m & static_cast<std::int64_t>(0x8000000000000000u);
    unsigned short bits;
    asm("vptestmq %1, %1, %0" : "=k"(bits) : "v"(sign));
    return bits != 0;
  }
#endif
  std::int64_t a = 0;
  for (int i = 0; i < L; ++i) a |= m[i];
  return a < 0;
}

/// v = the M <= L angles at x, zeros after them, without a trip through memory.
template <int L, int M, std::size_t... lane>
[[gnu::always_inline]] inline void load(const double* x, typename Lanes<L>::D& v,
                                        std::index_sequence<lane...>) {
  v = typename Lanes<L>::D{(static_cast<int>(lane) < M ? x[lane] : 0.0)...};
}

/// sin and cos of L angles; true when some lane is beyond vector_limit in magnitude (or NaN),
/// whose results are then to be replaced. The tests on the lanes are integer subtractions of
/// magnitudes' bits (whose order is the numbers'), the sign bit telling which: no comparisons,
/// which without AVX-512DQ would not stay in the vector registers.
template <int L>
[[gnu::always_inline]] inline bool sincos_lanes(const typename Lanes<L>::D& x,
                                                typename Lanes<L>::D& sine,
                                                typename Lanes<L>::D& cosine) {
#ifdef __clang__
#pragma clang fp contract(off)
#endif
  typedef typename Lanes<L>::D D;
  typedef typename Lanes<L>::B B;
  const std::int64_t magnitude = 0x7fffffffffffffff;
  // k = round(x 2/pi): adding 1.5 2^52 rounds to an integer, whose low bits are k's.
  const double shifter = 0x1.8p52;
  const D shifted = x * 0x1.45f306dc9c883p-1 + shifter;
  const B quadrant = (B)shifted;
  const D k = shifted - shifter;
  const D r = x - k * 0x1.921fb54400000p+0;  // exact
  const D kt = k * 0x1.0b4611a626331p-34;
  D y0 = r - kt, y1 = (r - y0) - kt;
  // Negative where |y0| < 2^-10 and |y0| < |x| (that is, k != 0: k = 0 leaves y0 = x), and
  // where |x| > vector_limit or x is NaN.
  const B ax = (B)x & magnitude, ay = (B)y0 & magnitude;
  const B lost = (ay - 0x3f50000000000000) & (ay - ax);  // 0x3f50...: 2^-10
  const B far = 0x40f86a0000000000 - ax;                 // 0x40f86a...: 1e5
  static_assert(vector_limit == 1e5, "far's constant is vector_limit's bits");
  if (__builtin_expect(any_negative<L>(lost | far), 0) && any_negative<L>(lost)) {
    // Again in the lanes of `lost`, pi/2 in four parts: the products by p1, p2 and p3 are
    // exact, x - k p1 too; two TwoSums keep y0 + y1 exact up to the rounding of k p3t (and of
    // k p3 - e, which only matters when y is not small). Each step subtracts, so that -0
    // stays -0.
    const D a = k * 0x1.0b4611a600000p-34;
    const D s = r - a, sb = s - r;
    const D e = (r - (s - sb)) - (a + sb);  // s + e = r - a
    const D w = k * 0x1.3198a2e000000p-69 - e;
    const D h = s - w, hb = h - s;
    const D t = k * 0x1.b839a252049c1p-104 - ((s - (h - hb)) - (w + hb));  // h - t = s - w
    const D p0 = h - t, p1 = (h - p0) - t;
    const B redo = lost >> 63;
    y0 = (D)(((B)p0 & redo) | ((B)y0 & ~redo));
    y1 = (D)(((B)p1 & redo) | ((B)y1 & ~redo));
  }
  // fdlibm's __kernel_sin(y0, y1) and __kernel_cos(y0, y1), their polynomials in Estrin's
  // form with the powers of z = y0^2 multiplied into the pairs of terms, so that the longest
  // chain from y0 to either result is 8 operations (9 with the powers outside).
  const D z = y0 * y0, z2 = z * z, z4 = z2 * z2, z6 = z4 * z2, hz = 0.5 * z;
  const D v = z * y0, vz2 = v * z2, vz4 = vz2 * z2;
  const D vps = (v * (-0x1.5555555555549p-3 + z * 0x1.111111110f8a6p-7) +
                 vz2 * (-0x1.a01a019c161d5p-13 + z * 0x1.71de357b1fe7dp-19)) +
                vz4 * (-0x1.ae5e68a2b9cebp-26 + z * 0x1.5d93a5acfd57cp-33);
  const D sin_y = y0 - ((hz * y1 - y1) - vps);
  const D z2pc = (z2 * (0x1.555555555554cp-5 + z * -0x1.6c16c16c15177p-10) +
                  z4 * (0x1.a01a019cb1590p-16 + z * -0x1.27e4f809c52adp-22)) +
                 z6 * (0x1.1ee9ebdb4b1c4p-29 + z * -0x1.8fae9be8838d4p-37);
  const D one_hz = 1.0 - hz;
  const D cos_y = one_hz + ((((1.0 - one_hz) - hz) - y0 * y1) + z2pc);
  // Quadrant k mod 4: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s); the signs from bit 1
  // of k and of k + 1. The odd quadrants' by a selection of bits: on 4 and 8 lanes one blend a
  // result on the sign bit of k << 63 (SSE2 has no blend, and GCC makes scalar code of it).
  const B sv = (B)sin_y, cv = (B)cos_y;
  const std::int64_t sign_bit = static_cast<std::int64_t>(0x8000000000000000u);
  const B sine_sign = (quadrant << 62) & sign_bit, cosine_sign = ((quadrant + 1) << 62) & sign_bit;
  if constexpr (L == 2) {
    const B odd = -(quadrant & 1);
    sine = (D)(((cv & odd) | (sv & ~odd)) ^ sine_sign);
    cosine = (D)(((sv & odd) | (cv & ~odd)) ^ cosine_sign);
  } else {
    const B odd = quadrant << 63;
    sine = (D)((odd < 0 ? cv : sv) ^ sine_sign);
    cosine = (D)((odd < 0 ? sv : cv) ^ cosine_sign);
  }
  return __builtin_expect(any_negative<L>(far), 0);
}

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for the m <= 8 angles at x, with libm (out of line, so
/// that the vector code needs no stack frame of its own).
[[gnu::noinline, gnu::cold]] inline void libm_lanes(int m, const double* x, double* s,
                                                    double* c) {
  for (int j = 0; j < m; ++j)
    if (!(std::fabs(x[j]) <= vector_limit)) {
      s[j] = std::sin(x[j]);
      c[j] = std::cos(x[j]);
    }
}

/// s[j] = sin, c[j] = cos of the first m lanes of x.
template <int L, int m>
[[gnu::always_inline]] inline void sincos_vector(const typename Lanes<L>::D& x,
                                                 double* __restrict s, double* __restrict c) {
  typename Lanes<L>::D sv, cv;
  const bool far = sincos_lanes<L>(x, sv, cv);
#pragma GCC unroll 8
  for (int j = 0; j < m; ++j) {
    s[j] = sv[j];
    c[j] = cv[j];
  }
  if (far) {
    double xs[L];
#pragma GCC unroll 8
    for (int j = 0; j < m; ++j) xs[j] = x[j];
    libm_lanes(m, xs, s, c);
  }
}

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for I <= i < N, L lanes at a time.
template <int L, int N, int I = 0>
[[gnu::always_inline]] inline void sincos_block(const double* x, double* __restrict s,
                                                double* __restrict c) {
  if constexpr (I < N) {
    constexpr int m = N - I < L ? N - I : L;
    typename Lanes<L>::D xv;
    load<L, m>(x + I, xv, std::make_index_sequence<L>());
    sincos_vector<L, m>(xv, s + I, c + I);
    sincos_block<L, N, I + L>(x, s, c);
  }
}

// Wider vectors where the processor has them, chosen at run time unless the compiler may use
// them anyway: AVX2's 4 lanes from 3 angles on, AVX-512's 8 from 5 on. Without FMA (the
// AVX-512 instructions have it, so contraction is turned off): the lanes compute the same
// operations as SSE2's, hence the same results on every x86-64 machine. The angles are passed
// in registers, 8 at a time, and put together in registers (unpck, insert: 3 steps): loading
// vectors from where the caller has just stored the angles one by one would stall (the store
// buffer forwards one store to one load), and so would, by the chain of masked inserts the
// compiler makes of it, a vector from an array of them.
#if (defined(__x86_64__) || defined(__i386__)) && !defined(__AVX512F__)
#define DHGEN_SINCOS_DISPATCH 1
/// out = the lanes of a, then those of b (through a reference: a vector returned by value from
/// a function not compiled for AVX would change the ABI, of which GCC warns).
template <class V, class W>
[[gnu::always_inline]] inline void join(const V& a, const V& b, W& out) {
#if defined(__clang__) || __GNUC__ >= 12
  if constexpr (sizeof(V) == 16) out = __builtin_shufflevector(a, b, 0, 1, 2, 3);
  else out = __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7);
#else
  if constexpr (sizeof(V) == 16) out = W{a[0], a[1], b[0], b[1]};
  else out = W{a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]};
#endif
}

/// s[i] = sin, c[i] = cos of the first M <= 8 of x0 ... x7, L lanes at a time.
template <int L, int M>
[[gnu::always_inline]] inline void sincos_wide(double* s, double* c, double x0, double x1,
                                               double x2, double x3, double x4, double x5,
                                               double x6, double x7) {
  typedef typename Lanes<2>::D D2;
  typename Lanes<4>::D low, high;
  join(D2{x0, x1}, D2{x2, x3}, low);
  join(D2{x4, x5}, D2{x6, x7}, high);
  if constexpr (L == 8) {
    typename Lanes<8>::D all;
    join(low, high, all);
    sincos_vector<8, M>(all, s, c);
  } else {
    sincos_vector<4, (M < 4 ? M : 4)>(low, s, c);
    if constexpr (M > 4) sincos_vector<4, M - 4>(high, s + 4, c + 4);
  }
}
template <int M>
[[gnu::target("avx2"), gnu::noinline]] void sincos_avx2(double* s, double* c, double x0,
                                                        double x1, double x2, double x3,
                                                        double x4, double x5, double x6,
                                                        double x7) {
  sincos_wide<4, M>(s, c, x0, x1, x2, x3, x4, x5, x6, x7);
}
template <int M>
#ifdef __clang__
[[gnu::target("avx512f"), gnu::noinline]]
#else
[[gnu::target("avx512f"), gnu::optimize("fp-contract=off"), gnu::noinline]]
#endif
void sincos_avx512(double* s, double* c, double x0, double x1, double x2, double x3, double x4,
                   double x5, double x6, double x7) {
  sincos_wide<8, M>(s, c, x0, x1, x2, x3, x4, x5, x6, x7);
}

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for I <= i < N, 8 angles a call of sincos_avx512 (or
/// of sincos_avx2).
template <bool avx512, int N, int I = 0, std::size_t... j>
[[gnu::always_inline]] inline void sincos_calls(const double* x, double* s, double* c,
                                                std::index_sequence<j...> lanes) {
  if constexpr (I < N) {
    constexpr int m = N - I < 8 ? N - I : 8;
    if constexpr (avx512)
      sincos_avx512<m>(s + I, c + I, (static_cast<int>(j) < m ? x[I + j] : 0.0)...);
    else
      sincos_avx2<m>(s + I, c + I, (static_cast<int>(j) < m ? x[I + j] : 0.0)...);
    sincos_calls<avx512, N, I + 8>(x, s, c, lanes);
  }
}
#endif

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < N.
template <int N>
[[gnu::always_inline]] inline void sincos(const double* x, double* s, double* c) {
#if defined(__AVX512F__)
  sincos_block<8, N>(x, s, c);
#else
#ifdef DHGEN_SINCOS_DISPATCH
  if (N >= 5 && __builtin_cpu_supports("avx512f"))
    return sincos_calls<true, N>(x, s, c, std::make_index_sequence<8>());
#endif
#if defined(__AVX2__)
  sincos_block<4, N>(x, s, c);
#else
#ifdef DHGEN_SINCOS_DISPATCH
  if (N >= 3 && __builtin_cpu_supports("avx2"))
    return sincos_calls<false, N>(x, s, c, std::make_index_sequence<8>());
#endif
  sincos_block<2, N>(x, s, c);
#endif
#endif
}
#undef DHGEN_SINCOS_DISPATCH

#else

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < N.
template <int N>
inline void sincos(const double* x, double* s, double* c) {
  for (int i = 0; i < N; ++i) {
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
}

#endif

/// s[i] = sin(x[i]), c[i] = cos(x[i]) for i < n. (This and add_angle are maybe_unused: a
/// source that includes this header need not call them, and clang's -Wunused-function warns of
/// an unused function of an unnamed namespace, inline or not.)
[[maybe_unused]] inline void sincos(int n, const double* x, double* s, double* c) {
  int i = 0;
  for (; i + 8 <= n; i += 8) sincos<8>(x + i, s + i, c + i);
  switch (n - i) {
    case 1: return sincos<1>(x + i, s + i, c + i);
    case 2: return sincos<2>(x + i, s + i, c + i);
    case 3: return sincos<3>(x + i, s + i, c + i);
    case 4: return sincos<4>(x + i, s + i, c + i);
    case 5: return sincos<5>(x + i, s + i, c + i);
    case 6: return sincos<6>(x + i, s + i, c + i);
    case 7: return sincos<7>(x + i, s + i, c + i);
    default: return;
  }
}

/// (s, c) = (sin, cos)(a + b) from (s, c) = (sin, cos)(a) and (sin, cos)(b).
[[maybe_unused]] inline void add_angle(double& s, double& c, double sin_b, double cos_b) {
  const double sin_a = s;
  s = sin_a * cos_b + c * sin_b;
  c = c * cos_b - sin_a * sin_b;
}

/// atan2(y, x) within 2 ulp of libm's (in a fraction of its time: glibc's is correctly
/// rounded), with its quadrants and signed zeros; zeros, infinities and NaN are handed to
/// std::atan2. The octant reduction takes t = min/max of |x|, |y| into
/// [0, 1], then t > tan(pi/8) into u = (t - 1)/(t + 1) (atan t = pi/4 + atan u), so |u| <= tan(pi/8);
/// atan u = u + u z P(z), z = u^2, with P of degree 10 fitted by least squares on Chebyshev nodes
/// (tools/atan2_coefficients.py; relative error of the formula 1.4e-18, far below rounding).
[[maybe_unused]] inline double atan2(double y, double x) {
  const double ax = std::fabs(x), ay = std::fabs(y);
  constexpr double huge = 1.7976931348623157e308;
  if (!(ax <= huge && ay <= huge) || (ax == 0 && ay == 0)) return std::atan2(y, x);
  const bool steep = ay > ax;
  const double small = std::min(ax, ay), large = std::max(ax, ay);
  // (t - 1)/(t + 1) with t = small/large, without rounding t first.
  const bool reduced_by_pi_4 = small > 0.41421356237309503 * large;  // t > tan(pi/8)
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
  // theta = k pi/4 +- atan u: x >= 0 gives b or pi/2 - b, x < 0 gives pi - b or pi/2 + b (b = pi/4 or 0
  // plus atan u); k pi/4 in two parts, so that the constant adds no rounding of its own.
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

}  // namespace
}  // namespace trig
}  // namespace dhgen

#endif
