// Trajectories, energy and task placement (docs/methods.md §7). Targets: one PUMA 560
// trajectory of 1e5 samples (IK, inverse velocity and acceleration kinematics, τ, power and
// energy) under 100 ms; a placement sweep of 1e4 chords of 201 samples each on planar2r under
// 2 s (all cores). Run: ./build/bench_energy --benchmark_repetitions=5
// --benchmark_report_aggregates_only=true and compare medians.
#include <benchmark/benchmark.h>

#include "analysis/energy.hpp"
#include "analysis/placement.hpp"
#include "backends.hpp"

namespace {

void puma560_trajectory(benchmark::State& state) {
  const dhgen::Model model = dhgen::load_model(dhgen::resolve_model_path("puma560"));
  const auto kernels = dhgen::make_kernels(model, "generated");
  dhgen::Motion motion;
  motion.path.from = Eigen::Vector3d(0.5, -0.15, 0.3);
  motion.path.to = Eigen::Vector3d(0.4, 0.2, 0.5);
  motion.duration = 1.0;
  motion.samples = 100000;
  dhgen::TrajectoryOptions options;
  options.q = (Eigen::VectorXd(6) << 0, 0.5, -0.5, 0, 0.3, 0).finished();
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    const dhgen::Trajectory tr = dhgen::trajectory(model, *kernels, motion, options);
    const dhgen::EnergyReport e = dhgen::energy(tr);
    benchmark::DoNotOptimize(e.E);
  }
}

void planar2r_placement(benchmark::State& state) {
  const dhgen::Model model = dhgen::load_model(dhgen::resolve_model_path("planar2r"));
  const auto kernels = dhgen::make_kernels(model, "generated");
  dhgen::PlacementTask task;
  task.duration = 9.0;
  task.samples = 200;  // 201 samples
  std::vector<double> radii, angles;
  for (int i = 0; i < 100; ++i) radii.push_back(0.11 + 0.38 * i / 99);
  for (int i = 0; i < 100; ++i) angles.push_back(-3.14159 + 6.28318 * i / 100);
  const auto placements = dhgen::polar_placements(radii, angles);  // 1e4 chords
  dhgen::TrajectoryOptions options;
  options.branch = "elbow-down";
  for (auto _ : state) {
    const dhgen::PlacementSweep sweep =
        dhgen::place(model, *kernels, task, placements, {}, options);
    benchmark::DoNotOptimize(sweep.cheapest);
  }
}

}  // namespace

// Argument: threads (1, and 0 = all cores).
BENCHMARK(puma560_trajectory)
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK(planar2r_placement)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();
BENCHMARK_MAIN();
