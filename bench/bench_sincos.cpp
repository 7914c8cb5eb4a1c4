// The candidates for the generated kernels' sines and cosines side by side in one run (issue:
// the trigonometry bottleneck): libm one angle at a time (what the kernels did), Eigen's
// array sin/cos, glibc's libmvec through `#pragma omp simd` (SSE and AVX2) and dhgen's own
// (templates/abi/kernel_sincos.h; SSE2 as the kernels are built, and AVX2). Each is timed on 5
// angles (the PUMA 560's τ) and on 1000, and reports `max_ulp`, its largest distance from libm
// over 10^6 angles in [-1e4, 1e4]. Run:
//   ./build/bench_sincos --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "kernel_sincos.h"
#include "sincos/candidates.hpp"

namespace {

using Sincos = void (*)(int n, const double* x, double* s, double* c);

void libm_sincos(int n, const double* x, double* s, double* c) {
  for (int i = 0; i < n; ++i) {
    s[i] = std::sin(x[i]);
    c[i] = std::cos(x[i]);
  }
}

void eigen_sincos(int n, const double* x, double* s, double* c) {
  const Eigen::Map<const Eigen::ArrayXd> a(x, n);
  Eigen::Map<Eigen::ArrayXd>(s, n) = a.sin();
  Eigen::Map<Eigen::ArrayXd>(c, n) = a.cos();
}

void dhgen_sse2_sincos(int n, const double* x, double* s, double* c) {
  dhgen::trig::sincos(n, x, s, c);
}

std::vector<double> angles(int n, double limit, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-limit, limit);
  std::vector<double> x(n);
  for (double& v : x) v = u(rng);
  return x;
}

std::int64_t ulps(double a, double b) {
  const auto ordered = [](double v) {
    std::int64_t i;
    std::memcpy(&i, &v, sizeof i);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const std::int64_t d = ordered(a) - ordered(b);
  return d < 0 ? -d : d;
}

double max_ulp(Sincos f) {
  const int n = 1'000'000;
  const std::vector<double> x = angles(n, 1e4, 5);
  std::vector<double> s(n), c(n);
  f(n, x.data(), s.data(), c.data());
  std::int64_t worst = 0;
  for (int i = 0; i < n; ++i)
    worst = std::max({worst, ulps(s[i], std::sin(x[i])), ulps(c[i], std::cos(x[i]))});
  return static_cast<double>(worst);
}

void run(benchmark::State& state, Sincos f, int n) {
  // 64 sets of n angles of joint-like size, cycled through.
  const std::vector<double> x = angles(64 * n, 3.0, 42);
  std::vector<double> s(n), c(n);
  std::size_t i = 0;
  for (auto _ : state) {
    f(n, x.data() + (i++ & 63) * n, s.data(), c.data());
    benchmark::DoNotOptimize(s.data());
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
  state.counters["max_ulp"] = max_ulp(f);
  state.counters["ns_per_angle"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate |
                                  benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  const std::pair<const char*, Sincos> candidates[] = {
      {"libm", libm_sincos},
      {"eigen", eigen_sincos},
      {"libmvec_sse", libmvec_sse_sincos},
      {"libmvec_avx2", libmvec_avx2_sincos},
      {"dhgen_sse2", dhgen_sse2_sincos},
      {"dhgen_avx2", dhgen_avx2_sincos}};
  const bool avx2 = __builtin_cpu_supports("avx2");
  for (const int n : {5, 1000})
    for (const auto& [name, f] : candidates) {
      if (!avx2 && std::strstr(name, "avx2")) continue;
      const std::string label = "sincos/" + std::to_string(n) + "/" + name;
      benchmark::RegisterBenchmark(label.c_str(), [f = f, n](benchmark::State& s) { run(s, f, n); });
    }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
