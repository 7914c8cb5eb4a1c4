// The generated kernels' sines and cosines (templates/abi/kernel_sincos.h) against glibc's libm:
// within 2 ulp over 10^7 angles in [-1e4, 1e4], bit for bit at 0, -0 and at multiples of pi/2,
// libm itself beyond the vectorised range and for infinities and NaN; the same bits from every
// width of vectors.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "kernel_sincos.h"
#include "support.hpp"

namespace dhgen {
namespace {

using test::ulps;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(KernelSincos, WithinTwoUlpOfLibmOverTenMillionAngles) {
  const int n = 10'000'000;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> angle(-1e4, 1e4);
  std::vector<double> x(n), s(n), c(n);
  for (double& v : x) v = angle(rng);
  trig::sincos(n, x.data(), s.data(), c.data());
  std::int64_t worst_sin = 0, worst_cos = 0;
  double at_sin = 0, at_cos = 0;
  for (int i = 0; i < n; ++i) {
    const std::int64_t ds = ulps(s[i], std::sin(x[i])), dc = ulps(c[i], std::cos(x[i]));
    if (ds > worst_sin) worst_sin = ds, at_sin = x[i];
    if (dc > worst_cos) worst_cos = dc, at_cos = x[i];
  }
  EXPECT_LE(worst_sin, 2) << "at x = " << at_sin;
  EXPECT_LE(worst_cos, 2) << "at x = " << at_cos;
}

TEST(KernelSincos, ExactWhereLibmIs) {
  const double zeros[] = {0.0, -0.0};
  double s[2], c[2];
  trig::sincos(2, zeros, s, c);
  EXPECT_TRUE(same_bits(s[0], 0.0));
  EXPECT_TRUE(same_bits(s[1], -0.0));  // the sign of zero too
  EXPECT_EQ(c[0], 1.0);
  EXPECT_EQ(c[1], 1.0);
  // The doubles k pi/2 (pi/2 rounded, times k, rounded): libm gives +-1 for odd k and the
  // tiny remainder (pi/2 rounded - pi/2) k for even k; the reduction must not lose it.
  std::vector<double> x;
  for (int k = -40000; k <= 40000; ++k) x.push_back(k * M_PI_2);
  std::vector<double> xs(x.size()), xc(x.size());
  trig::sincos(static_cast<int>(x.size()), x.data(), xs.data(), xc.data());
  int ones = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_TRUE(same_bits(xs[i], std::sin(x[i]))) << "sin at x = " << x[i];
    EXPECT_TRUE(same_bits(xc[i], std::cos(x[i]))) << "cos at x = " << x[i];
    ones += std::abs(xs[i]) == 1.0 || std::abs(xc[i]) == 1.0;
  }
  EXPECT_EQ(ones, 80001);  // every k has one of them +-1
}

TEST(KernelSincos, LibmBeyondTheVectorisedRange) {
  const double inf = std::numeric_limits<double>::infinity();
  const double x[] = {1e5 + 0.5, -3e7, 1e300, inf, -inf, std::nan(""), 0.5};
  const int n = sizeof x / sizeof x[0];
  double s[n], c[n];
  trig::sincos(n, x, s, c);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(same_bits(s[i], std::sin(x[i]))) << x[i];
    EXPECT_TRUE(same_bits(c[i], std::cos(x[i]))) << x[i];
  }
  for (int i = 3; i < 6; ++i) EXPECT_TRUE(std::isnan(s[i]) && std::isnan(c[i])) << x[i];
  EXPECT_LE(ulps(s[6], std::sin(0.5)), 2);
}

TEST(KernelSincos, AnyCountGivesTheSameValues) {
  // Counts that are not a multiple of the lanes are padded, and the counts take vectors of 2,
  // 4 or 8 lanes (by the processor): the values depend on neither.
  const double x[] = {0.3, -1.2, 2.5, 100.25, -7.0, 3.14159, 1e-300, -0.75, 9999.5};
  double s_all[9], c_all[9];
  trig::sincos(9, x, s_all, c_all);
  for (int n = 1; n <= 9; ++n) {
    double s[9], c[9];
    trig::sincos(n, x, s, c);
    for (int i = 0; i < n; ++i) {
      EXPECT_TRUE(same_bits(s[i], s_all[i]) && same_bits(c[i], c_all[i])) << n << " " << i;
    }
  }
  EXPECT_TRUE(same_bits(s_all[6], 1e-300));  // sin x = x below 2^-27
}

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__)) && !defined(__AVX512F__) && \
    !defined(DHGEN_SINCOS_LIBM)
TEST(KernelSincos, WideLanesGiveTheBitsOfSse2) {
  // AVX2's 4 lanes and AVX-512's 8 (where this processor has them) compute what SSE2's 2 do,
  // bit for bit, near multiples of pi/2 (the second reduction) and beyond 1e5 (libm) too.
  const int n = 100'000;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-1e4, 1e4);
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = i % 97 == 0 ? (i / 97 - 500) * M_PI_2 : angle(rng);
  x[5] = 2e5;
  x[13] = -0.0;
  std::vector<double> s2(n), c2(n), s(n), c(n);
  for (int i = 0; i + 8 <= n; i += 8) trig::sincos_block<2, 8>(&x[i], &s2[i], &c2[i]);
  if (!__builtin_cpu_supports("avx2")) GTEST_SKIP() << "this processor has no AVX2";
  for (const bool wide : {false, true}) {
    if (wide && !__builtin_cpu_supports("avx512f")) continue;
    for (int i = 0; i + 8 <= n; i += 8) {
      const double* a = &x[i];
      if (wide)
        trig::sincos_avx512<8>(&s[i], &c[i], a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]);
      else
        trig::sincos_avx2<8>(&s[i], &c[i], a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7]);
    }
    int differ = 0;
    for (int i = 0; i < n; ++i) differ += !same_bits(s[i], s2[i]) || !same_bits(c[i], c2[i]);
    EXPECT_EQ(differ, 0) << (wide ? "AVX-512" : "AVX2");
  }
}
#endif

TEST(KernelSincos, AngleSums) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-4, 4);
  for (int i = 0; i < 1000; ++i) {
    const double a = angle(rng), b = angle(rng);
    double s = std::sin(a), c = std::cos(a);
    trig::add_angle(s, c, std::sin(b), std::cos(b));
    const long double sum = static_cast<long double>(a) + b;  // exact
    EXPECT_NEAR(s, static_cast<double>(std::sin(sum)), 4e-16);
    EXPECT_NEAR(c, static_cast<double>(std::cos(sum)), 4e-16);
  }
}

}  // namespace
}  // namespace dhgen
