// Time per call of every kernel of one generated kernel library, for bench/scaling.py:
//   scaling_calls LIBRARY.so ROBOT
// loads dhgen_<ROBOT>_kernels() from the library, draws 64 random states in set-up and prints
// one JSON object {"kernel": ns per call, ...}: the median of 5 rounds, each at least 20 ms of
// this thread's CPU time (on a shared machine, wall time would count the waits for a core).
#include <dlfcn.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "kernel_abi.h"

namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double ns_per_call(dhgen_kernel_fn f, const std::vector<std::vector<double>>& states, int dof) {
  std::vector<double> out(12 * 64 * 64);
  std::vector<double> rounds;
  for (int round = 0; round < 5; ++round) {
    long calls = 0;
    const double start = cpu_seconds();
    double seconds = 0;
    while (seconds < 0.02) {
      for (const auto& s : states)
        f(s.data(), s.data() + dof, s.data() + 2 * dof, nullptr, out.data());
      calls += static_cast<long>(states.size());
      seconds = cpu_seconds() - start;
    }
    rounds.push_back(seconds * 1e9 / calls);
  }
  std::sort(rounds.begin(), rounds.end());
  return rounds[rounds.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: scaling_calls LIBRARY.so ROBOT\n");
    return 2;
  }
  void* library = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!library) {
    std::fprintf(stderr, "scaling_calls: %s\n", dlerror());
    return 1;
  }
  const std::string symbol = std::string("dhgen_") + argv[2] + "_kernels";
  const auto table_fn = reinterpret_cast<dhgen_table_fn>(dlsym(library, symbol.c_str()));
  if (!table_fn) {
    std::fprintf(stderr, "scaling_calls: no %s in %s\n", symbol.c_str(), argv[1]);
    return 1;
  }
  const dhgen_kernel_table* table = table_fn();
  if (table->dof > 64 || table->frame_count > 64) {
    std::fprintf(stderr, "scaling_calls: more than 64 joints or frames\n");
    return 1;
  }
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<std::vector<double>> states(64, std::vector<double>(3 * table->dof));
  for (auto& s : states)
    for (double& x : s) x = uniform(rng);
  std::printf("{");
  const char* separator = "";
#define DHGEN_TIME(name, ...)                                                                    \
  std::printf("%s\"%s\": %.6g", separator, #name, ns_per_call(table->name, states, table->dof)); \
  separator = ", ";
  DHGEN_KERNELS(DHGEN_TIME)
#undef DHGEN_TIME
  std::printf("}\n");
  return 0;
}
