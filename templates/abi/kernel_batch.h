/* Many states per call: the lanes of the generated kernels' batch entry points.
 *
 * Every generated source holds a copy of this file (as it holds kernel_sincos.h), so that it
 * compiles with nothing but Eigen. A kernel's body is one function template over the type of
 * its values, V: double for the entry points of one state, a vector of W doubles (the
 * compiler's vector extensions: W = 2 in SSE2, 4 in AVX2, 8 in AVX-512, chosen at run time)
 * for <name>_batch, which evaluates W states at a time, one per lane, through the same
 * statements. Every lane therefore computes the same operations in the same order as the
 * kernel of one state, and every output is bit-identical to it (docs/design.md, Batches):
 *   - no contraction into fused multiply-adds (clang: the pragma below; GCC: the AVX-512
 *     functions, whose instruction set has them, are compiled with fp-contract=off; SSE2 and
 *     AVX2 have none);
 *   - the sines and cosines of each angle through kernel_sincos.h's sincos_lanes, whose lanes
 *     compute what the kernel of one state computes for each of its angles (or libm, lane by
 *     lane, wherever that kernel calls libm);
 *   - sqrt, tanh, pow lane by lane through libm's functions; sign, |x| and pivot_inverse on
 *     whole vectors, by the same comparisons, product and quotient (each one IEEE operation,
 *     so the same in every lane) and a selection of bits instead of a branch.
 * Vectors are used on x86-64 with GCC or clang, without -ffast-math; elsewhere the batch
 * entry points evaluate one state after another. */
#ifndef DHGEN_KERNEL_BATCH_H
#define DHGEN_KERNEL_BATCH_H

#include <cmath>
#include <cstdlib>
#include <limits>
#include <utility>

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__FAST_MATH__)
#define DHGEN_BATCH_LANES 1
#endif
#ifndef DHGEN_BATCH_MAX_LANES
#define DHGEN_BATCH_MAX_LANES 8
#endif

#ifdef __clang__
#pragma clang fp contract(off)
#endif
#ifdef DHGEN_BATCH_LANES
/* The helpers below take and return vectors of 4 and 8 doubles in functions compiled for
 * SSE2; they are inlined into the AVX2 and AVX-512 functions that call them, and never called
 * across a library's boundary, so the ABI GCC and clang warn of is never used. */
#pragma GCC diagnostic ignored "-Wpsabi"
/* GCC 12 takes the lanes' transposes (load) for reads of the vectors they are writing. */
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#endif

namespace dhgen {
namespace lanes {
namespace {

// One state (V = double): the functions the printed statements call.
/// sign(x): 1, -1 or 0 (0 for NaN), from the two comparisons' difference, without a branch (a
/// branch on the sign of a random rate is mispredicted half of the time).
[[maybe_unused]] inline double sign(double x) {
  return static_cast<double>(static_cast<int>(x > 0.0) - static_cast<int>(x < 0.0));
}
[[maybe_unused]] inline double sqrt(double x) { return std::sqrt(x); }
[[maybe_unused]] inline double abs(double x) { return std::abs(x); }
[[maybe_unused]] inline double tanh(double x) { return std::tanh(x); }
[[maybe_unused]] inline double pow(double x, double y) { return std::pow(x, y); }
/// 1/d for a pivot d of M = L^T D L whose diagonal entry of M was m; NaN when d is not above
/// 1e-12 m, so that a singular M (a joint that moves no mass) gives NaN, never a number.
[[maybe_unused]] inline double pivot_inverse(double d, double m) {
  return d > 1e-12 * m ? 1.0 / d : std::numeric_limits<double>::quiet_NaN();
}
/// x as a value of type V: itself, or the same number in every lane (an angle or a temporary
/// the same for every state).
template <class V, class X>
[[gnu::always_inline]] inline V as(const X& x) {
  if constexpr (sizeof(X) == sizeof(V)) {
    return x;
  } else {
    V v{};
    for (int i = 0; i < static_cast<int>(sizeof(V) / sizeof(double)); ++i) v[i] = x;
    return v;
  }
}

#ifdef DHGEN_BATCH_LANES

/// Vectors of W doubles.
template <int W>
struct Lane {
  typedef double D __attribute__((vector_size(8 * W)));
};
template <class V>
constexpr int width = static_cast<int>(sizeof(V) / sizeof(double));

// W states (V a vector of doubles): the same functions, on vectors or lane by lane.
/// The lanes' bits as integers: what a comparison of two vectors V gives (-1 where true, else 0).
template <class V>
using Mask = decltype(V{} < V{});
/// a where m is true (-1), else b: bits chosen, no arithmetic.
template <class V>
[[gnu::always_inline]] inline V select(const Mask<V>& m, const V& a, const V& b) {
  return (V)((m & (Mask<V>)a) | (~m & (Mask<V>)b));
}
template <class V>
[[gnu::always_inline]] inline V sign(const V& x) {
  const V zero{};
  return select<V>(x > zero, as<V>(1.0), select<V>(x < zero, as<V>(-1.0), zero));
}
template <class V>
[[gnu::always_inline]] inline V sqrt(const V& x) {
  V r{};
  for (int i = 0; i < width<V>; ++i) r[i] = std::sqrt(x[i]);
  return r;
}
template <class V>
[[gnu::always_inline]] inline V abs(const V& x) {
  return (V)((Mask<V>)x & 0x7fffffffffffffff);
}
template <class V>
[[gnu::always_inline]] inline V tanh(const V& x) {
  V r{};
  for (int i = 0; i < width<V>; ++i) r[i] = std::tanh(x[i]);
  return r;
}
template <class X, class Y>
[[gnu::always_inline]] inline auto pow(const X& x, const Y& y) {
  decltype(x + y) r{};
  for (int i = 0; i < width<decltype(x + y)>; ++i)
    r[i] = std::pow(as<decltype(x + y)>(x)[i], as<decltype(x + y)>(y)[i]);
  return r;
}
template <class X, class Y>
[[gnu::always_inline]] inline auto pivot_inverse(const X& d, const Y& m) {
  typedef decltype(d + m) V;
  const V dv = as<V>(d);
  return select<V>(dv > 1e-12 * as<V>(m), 1.0 / dv,
                   as<V>(std::numeric_limits<double>::quiet_NaN()));
}

/// An output entry of W states: takes a vector, or a number the same for all.
template <int W>
struct Out {
  typename Lane<W>::D v;
  [[gnu::always_inline]] void operator=(const typename Lane<W>::D& x) { v = x; }
  [[gnu::always_inline]] void operator=(double x) { v = as<typename Lane<W>::D>(x); }
};

/// Vectors of 4 doubles: a row's 4 consecutive entries, the blocks of the transposes below;
/// QuadIn the same read or written in place at any double's address (one unaligned load or
/// store, where a copy through memory would stall forwarding 16-byte stores to a 32-byte load).
typedef double Quad __attribute__((vector_size(32)));
typedef double QuadIn __attribute__((vector_size(32), aligned(8), may_alias));

/// The 4 x 4 transpose: c[j][l] = r[l][j] (its own inverse), in 8 shuffles.
[[gnu::always_inline]] inline void transpose4(const Quad* r, Quad* c) {
  const Quad t0 = __builtin_shufflevector(r[0], r[1], 0, 4, 2, 6),
             t1 = __builtin_shufflevector(r[0], r[1], 1, 5, 3, 7),
             t2 = __builtin_shufflevector(r[2], r[3], 0, 4, 2, 6),
             t3 = __builtin_shufflevector(r[2], r[3], 1, 5, 3, 7);
  c[0] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  c[1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  c[2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  c[3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

/// x[j0 + j] for j < 4 from 4 whole-row loads a group of 4 lanes and transposes (W 4 or 8).
template <int W>
[[gnu::always_inline]] inline void load_columns(const double* rows, int n, int j0,
                                                typename Lane<W>::D* x) {
  Quad c[W / 4][4];
  for (int g = 0; g < W / 4; ++g) {
    Quad r[4];
    for (int l = 0; l < 4; ++l) r[l] = *reinterpret_cast<const QuadIn*>(rows + (4 * g + l) * n + j0);
    transpose4(r, c[g]);
  }
  for (int j = 0; j < 4; ++j) {
    if constexpr (W == 4)
      x[j0 + j] = c[0][j];
    else
      x[j0 + j] = __builtin_shufflevector(c[0][j], c[1][j], 0, 1, 2, 3, 4, 5, 6, 7);
  }
}

/// Vectors of 2 doubles, the same read or written in place at any double's address.
typedef double Pair __attribute__((vector_size(16)));
typedef double PairIn __attribute__((vector_size(16), aligned(8), may_alias));

/// x[j0], x[j0 + 1] from a 16-byte load a row: rows 0 and 2 (1 and 3) of each group of 4 lanes
/// joined, then the columns unpacked from the two (W 4 or 8).
template <int W>
[[gnu::always_inline]] inline void load_pair(const double* rows, int n, int j0,
                                             typename Lane<W>::D* x) {
  Quad c[W / 4][2];
  for (int g = 0; g < W / 4; ++g) {
    Pair r[4];
    for (int l = 0; l < 4; ++l) r[l] = *reinterpret_cast<const PairIn*>(rows + (4 * g + l) * n + j0);
    const Quad a = __builtin_shufflevector(r[0], r[2], 0, 1, 2, 3),
               b = __builtin_shufflevector(r[1], r[3], 0, 1, 2, 3);
    c[g][0] = __builtin_shufflevector(a, b, 0, 4, 2, 6);
    c[g][1] = __builtin_shufflevector(a, b, 1, 5, 3, 7);
  }
  for (int j = 0; j < 2; ++j) {
    if constexpr (W == 4)
      x[j0 + j] = c[0][j];
    else
      x[j0 + j] = __builtin_shufflevector(c[0][j], c[1][j], 0, 1, 2, 3, 4, 5, 6, 7);
  }
}

/// x[j][l] = rows[l * n + j]: n inputs of W states, row-major (state l at rows + l n). Blocks
/// of 4 columns through transpose4 where there are lanes of 4 or 8, then a pair of columns
/// through load_pair, the rest entry by entry.
template <int W, std::size_t... l>
[[gnu::always_inline]] inline void load(const double* rows, int n, typename Lane<W>::D* x,
                                        std::index_sequence<l...>) {
  int j = 0;
  if constexpr (W % 4 == 0) {
    for (; j + 4 <= n; j += 4) load_columns<W>(rows, n, j, x);
    if (j + 2 <= n) {
      load_pair<W>(rows, n, j, x);
      j += 2;
    }
  }
  for (; j < n; ++j) x[j] = typename Lane<W>::D{rows[static_cast<int>(l) * n + j]...};
}
template <int W>
[[gnu::always_inline]] inline void load(const double* rows, int n, typename Lane<W>::D* x) {
  load<W>(rows, n, x, std::make_index_sequence<W>());
}

/// Vectors of 8 doubles, the same read or written in place at any double's address.
typedef double Octet __attribute__((vector_size(64)));
typedef double OctetIn __attribute__((vector_size(64), aligned(8), may_alias));

/// The 8 x 8 transpose, c[j][l] = r[l][j], in 24 shuffles (pairs, then pairs of pairs within
/// each half of 4, then the halves).
[[gnu::always_inline]] inline void transpose8(const Octet* r, Octet* c) {
  Octet t[8], u[8];
  for (int k = 0; k < 8; k += 2) {
    t[k] = __builtin_shufflevector(r[k], r[k + 1], 0, 8, 2, 10, 4, 12, 6, 14);
    t[k + 1] = __builtin_shufflevector(r[k], r[k + 1], 1, 9, 3, 11, 5, 13, 7, 15);
  }
  for (int k = 0; k < 8; k += 4)
    for (int odd = 0; odd < 2; ++odd) {
      u[k + odd] = __builtin_shufflevector(t[k + odd], t[k + odd + 2], 0, 1, 8, 9, 4, 5, 12, 13);
      u[k + odd + 2] = __builtin_shufflevector(t[k + odd], t[k + odd + 2], 2, 3, 10, 11, 6, 7, 14, 15);
    }
  // u[k] (k < 4) holds columns k and k + 4 of r[0 .. 3], u[k + 4] the same of r[4 .. 7].
  for (int k = 0; k < 4; ++k) {
    c[k] = __builtin_shufflevector(u[k], u[k + 4], 0, 1, 2, 3, 8, 9, 10, 11);
    c[k + 4] = __builtin_shufflevector(u[k], u[k + 4], 4, 5, 6, 7, 12, 13, 14, 15);
  }
}

/// rows[l * size + i] = out[i].v[l]: the outputs of W states, row-major; blocks of 8 outputs
/// through transpose8 where there are 8 lanes, of 4 through transpose4 where there are 4 or 8,
/// then a pair of outputs, the rest entry by entry.
template <int W>
[[gnu::always_inline]] inline void store(const Out<W>* out, int size, double* rows) {
  int i = 0;
  if constexpr (W == 8)
    for (; i + 8 <= size; i += 8) {
      Octet r[8], c[8];
      for (int k = 0; k < 8; ++k) r[k] = out[i + k].v;
      transpose8(r, c);
      for (int l = 0; l < 8; ++l) *reinterpret_cast<OctetIn*>(rows + l * size + i) = c[l];
    }
  if constexpr (W % 4 == 0)
    for (; i + 4 <= size; i += 4)
      for (int g = 0; g < W / 4; ++g) {
        Quad c[4], r[4];
        for (int k = 0; k < 4; ++k) {
          if constexpr (W == 4)
            c[k] = out[i + k].v;
          else if (g == 0)
            c[k] = __builtin_shufflevector(out[i + k].v, out[i + k].v, 0, 1, 2, 3);
          else
            c[k] = __builtin_shufflevector(out[i + k].v, out[i + k].v, 4, 5, 6, 7);
        }
        transpose4(c, r);
        for (int l = 0; l < 4; ++l) *reinterpret_cast<QuadIn*>(rows + (4 * g + l) * size + i) = r[l];
      }
  if constexpr (W % 4 == 0)
    if (i + 2 <= size) {
      // A pair of outputs: unpacked into rows 0 and 2 (1 and 3) of each group of 4 lanes,
      // stored 16 bytes a row.
      for (int g = 0; g < W / 4; ++g) {
        Quad o[2];
        for (int k = 0; k < 2; ++k) {
          if constexpr (W == 4)
            o[k] = out[i + k].v;
          else if (g == 0)
            o[k] = __builtin_shufflevector(out[i + k].v, out[i + k].v, 0, 1, 2, 3);
          else
            o[k] = __builtin_shufflevector(out[i + k].v, out[i + k].v, 4, 5, 6, 7);
        }
        const Quad a = __builtin_shufflevector(o[0], o[1], 0, 4, 2, 6),
                   b = __builtin_shufflevector(o[0], o[1], 1, 5, 3, 7);
        double* row = rows + 4 * g * size + i;
        *reinterpret_cast<PairIn*>(row) = __builtin_shufflevector(a, a, 0, 1);
        *reinterpret_cast<PairIn*>(row + size) = __builtin_shufflevector(b, b, 0, 1);
        *reinterpret_cast<PairIn*>(row + 2 * size) = __builtin_shufflevector(a, a, 2, 3);
        *reinterpret_cast<PairIn*>(row + 3 * size) = __builtin_shufflevector(b, b, 2, 3);
      }
      i += 2;
    }
#pragma GCC unroll 8
  for (int l = 0; l < W; ++l)
    for (int k = i; k < size; ++k) rows[l * size + k] = out[k].v[l];
}

/// s[k] = sin(x[k]), c[k] = cos(x[k]) for the N angles of W states, as trig::sincos computes
/// them for one state: its vector code where it has it (angles beyond vector_limit and NaN by
/// libm), else libm.
template <int W, int N>
[[gnu::always_inline]] inline void sincos(const typename Lane<W>::D* x, typename Lane<W>::D* s,
                                          typename Lane<W>::D* c) {
  for (int k = 0; k < N; ++k) {
#ifndef DHGEN_SINCOS_LIBM
    if (!dhgen::trig::sincos_lanes<W>(x[k], s[k], c[k])) continue;
#endif
    for (int l = 0; l < W; ++l) {
#ifndef DHGEN_SINCOS_LIBM
      if (std::fabs(x[k][l]) <= dhgen::trig::vector_limit) continue;
#endif
      s[k][l] = std::sin(x[k][l]);
      c[k][l] = std::cos(x[k][l]);
    }
  }
}

/// s = sin(x) (or c = cos(x)) of one angle of W states, with libm as the kernel of one state.
template <int W>
[[gnu::always_inline]] inline void sin(const typename Lane<W>::D& x, typename Lane<W>::D& s) {
  for (int l = 0; l < W; ++l) s[l] = std::sin(x[l]);
}
template <int W>
[[gnu::always_inline]] inline void cos(const typename Lane<W>::D& x, typename Lane<W>::D& c) {
  for (int l = 0; l < W; ++l) c[l] = std::cos(x[l]);
}

// The functions of each width: SSE2's (every x86-64), AVX2's, AVX-512F's (without the fused
// multiply-adds its instructions have). flatten: the body and every helper inlined, compiled
// for that instruction set.
#define DHGEN_BATCH_SSE2 [[gnu::flatten]]
#define DHGEN_BATCH_AVX2 [[gnu::target("avx2"), gnu::flatten]]
#ifdef __clang__
#define DHGEN_BATCH_AVX512 [[gnu::target("avx512f"), gnu::flatten]]
#else
#define DHGEN_BATCH_AVX512 [[gnu::target("avx512f"), gnu::optimize("fp-contract=off"), gnu::flatten]]
#endif

/// The lane width for this processor: 8 with AVX-512F, 4 with AVX2, else 2 (SSE2), at most
/// DHGEN_BATCH_MAX_LANES where that is defined, and at most the environment's DHGEN_BATCH_LANES
/// (2 or 4: the tests and benchmarks of one width on a wider processor; anything else is
/// ignored).
[[maybe_unused]] inline int width_available() {
  int most = DHGEN_BATCH_MAX_LANES;
  if (const char* lanes = std::getenv("DHGEN_BATCH_LANES"))
    if ((lanes[0] == '2' || lanes[0] == '4') && lanes[1] == 0) most = lanes[0] - '0';
  if (most >= 8 && __builtin_cpu_supports("avx512f")) return 8;
  if (most >= 4 && __builtin_cpu_supports("avx2")) return 4;
  return 2;
}

#endif

}  // namespace
}  // namespace lanes
}  // namespace dhgen

#endif
