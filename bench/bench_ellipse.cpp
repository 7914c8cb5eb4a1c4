// A full ellipse report (velocity + acceleration ellipses, conditioning, DCI, gravity
// centre; the eigen procedure) per configuration, on each backend. Target: < 2 us on the
// generated backend for the PUMA 560. Run: ./build/bench_ellipse --benchmark_repetitions=10
// --benchmark_report_aggregates_only=true and compare medians.
#include <benchmark/benchmark.h>

#include <random>

#include "analysis/manipulability.hpp"
#include "backends.hpp"

namespace {

void report(benchmark::State& state, const std::string& robot, const std::string& backend) {
  const dhgen::Model model = dhgen::load_model(dhgen::resolve_model_path(robot));
  const auto kernels = dhgen::make_kernels(model, backend);
  const dhgen::Selection selection = dhgen::make_selection(model);
  dhgen::ManipulabilityOptions options;
  options.sample = false;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<Eigen::VectorXd> qs;
  for (int i = 0; i < 64; ++i) {
    Eigen::VectorXd q(kernels->dof());
    for (int j = 0; j < q.size(); ++j) q[j] = u(rng);
    qs.push_back(q);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const dhgen::Manipulability m =
        dhgen::manipulability(*kernels, qs[i++ & 63], selection, options);
    benchmark::DoNotOptimize(m.dci);
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (const char* robot : {"puma560", "puma3", "planar2r"})
    for (const char* backend : {"generated", "numeric", "kdl"})
      benchmark::RegisterBenchmark((std::string(robot) + "/report/" + backend).c_str(),
                                   [robot = std::string(robot), backend = std::string(backend)](
                                       benchmark::State& s) { report(s, robot, backend); });
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
