// Two builds of the generated kernels side by side in one run, e.g. before and after a
// generator change. Each argument is a shared library of the bundled robots' generated
// sources, loaded with dlopen; build one from a checkout with
//   g++ -std=c++17 -O3 -DNDEBUG -fPIC -shared -I/usr/include/eigen3 generated/*/*.cpp -o new.so
// and run
//   ./build/bench_before_after old.so new.so --benchmark_filter=/coriolis/
//       --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
// Benchmarks are named robot/kernel/library (the library's file name), states drawn in
// set-up as in bench_kernels.cpp.
#include <benchmark/benchmark.h>
#include <dlfcn.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "kernel_abi.h"

namespace {

struct States {
  std::vector<std::vector<double>> q, qd, qdd;
};

States random_states(int n, int count) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-3, 3);
  States s;
  for (auto* v : {&s.q, &s.qd, &s.qdd}) v->assign(count, std::vector<double>(n));
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < n; ++j) {
      s.q[i][j] = u(rng);
      s.qd[i][j] = u(rng);
      s.qdd[i][j] = u(rng);
    }
  return s;
}

void run(benchmark::State& state, const dhgen_kernel_table* table, dhgen_kernel_fn kernel) {
  const int n = table->dof;
  const States s = random_states(n, 64);
  std::vector<double> out(
      static_cast<std::size_t>(std::max({n * n, 6 * n, 12 * table->frame_count})));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t j = i++ & 63;
    kernel(s.q[j].data(), s.qd[j].data(), s.qdd[j].data(), nullptr, out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}

}  // namespace

const dhgen_kernel_table* load_table(void* library, const char* path, const std::string& robot) {
  const std::string symbol = "dhgen_" + robot + "_kernels";
  const auto table = reinterpret_cast<dhgen_table_fn>(dlsym(library, symbol.c_str()));
  if (!table) {
    std::fprintf(stderr, "%s: no %s\n", path, symbol.c_str());
    std::exit(1);
  }
  return table();
}

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s OLD.so NEW.so [benchmark options]\n", argv[0]);
    return 2;
  }
  void* libraries[2];
  std::string labels[2];
  for (int l = 0; l < 2; ++l) {
    // An absolute path, so that dlopen does not search the library path for a bare name.
    const std::string path = std::filesystem::absolute(argv[l + 1]).string();
    libraries[l] = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!libraries[l]) {
      std::fprintf(stderr, "%s\n", dlerror());
      return 1;
    }
    labels[l] = std::filesystem::path(argv[l + 1]).filename().string();
  }
  // Each kernel of each robot, the two libraries one after the other.
  for (const std::string robot : {"planar2r", "puma3", "puma560", "stanford", "panda"}) {
    const dhgen_kernel_table* tables[2] = {load_table(libraries[0], argv[1], robot),
                                           load_table(libraries[1], argv[2], robot)};
    for (int l = 0; l < 2; ++l) {
      const dhgen_kernel_table* table = tables[l];
#define DHGEN_REGISTER(name, ...)                                           \
  benchmark::RegisterBenchmark((robot + "/" #name "/" + labels[l]).c_str(), \
                               [table](benchmark::State& s) { run(s, table, table->name); });
      DHGEN_KERNELS(DHGEN_REGISTER)
#undef DHGEN_REGISTER
    }
  }
  argv[2] = argv[0];
  argc -= 2;
  argv += 2;
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
