// Kernels side by side in one run: generated vs numeric reference vs KDL, for FK, J, J̇, M, C,
// g, τ, forward dynamics q̈(q, q̇, τ) ("qdd"; the numeric reference's is its M solve: CRBA,
// Newton–Euler and Eigen's LDLᵀ), M⁻¹, [∂τ/∂q, ∂τ/∂q̇] ("dtau", not in KDL) and the regressor
// Y on every bundled arm (states drawn in set-up). Run:
//   ./build/bench_kernels --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
// and compare medians (the machine is shared and noisy); tools/benchmarks.py runs it and
// writes docs/benchmarks.md with the ratios.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <random>

#include "backends.hpp"

namespace {

struct States {
  std::vector<Eigen::VectorXd> q, qd, qdd;
};

States random_states(int n, int count) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-3, 3);
  States s;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd q(n), qd(n), qdd(n);
    for (int j = 0; j < n; ++j) {
      q[j] = u(rng);
      qd[j] = u(rng);
      qdd[j] = u(rng);
    }
    s.q.push_back(q);
    s.qd.push_back(qd);
    s.qdd.push_back(qdd);
  }
  return s;
}

const dhgen::Kernels& kernels(const std::string& robot, const std::string& backend) {
  static std::map<std::string, std::unique_ptr<dhgen::Kernels>> cache;
  auto& k = cache[robot + "/" + backend];
  if (!k) k = dhgen::make_kernels(dhgen::load_model(dhgen::resolve_model_path(robot)), backend);
  return *k;
}

enum class Quantity { fk, J, Jdot, M, C, g, tau, qdd, Minv, dtau, Y };

void run(benchmark::State& state, const std::string& robot, const std::string& backend,
         Quantity what) {
  const dhgen::Kernels& k = kernels(robot, backend);
  const int n = k.dof();
  const States s = random_states(n, 64);
  std::vector<double> out(static_cast<std::size_t>(std::max({10 * n * n, 6 * n, 12})));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t j = i++ & 63;
    switch (what) {
      case Quantity::fk: k.fk(s.q[j].data(), out.data()); break;
      case Quantity::Jdot: k.jacobian_dot(s.q[j].data(), s.qd[j].data(), out.data()); break;
      case Quantity::M: k.mass_matrix(s.q[j].data(), out.data()); break;
      case Quantity::g: k.gravity(s.q[j].data(), out.data()); break;
      case Quantity::tau:
        k.inverse_dynamics(s.q[j].data(), s.qd[j].data(), s.qdd[j].data(), out.data());
        break;
      case Quantity::C: k.coriolis(s.q[j].data(), s.qd[j].data(), out.data()); break;
      case Quantity::J: k.jacobian_geometric(s.q[j].data(), out.data()); break;
      case Quantity::qdd:  // the random qdd stands for tau
        k.forward_dynamics(s.q[j].data(), s.qd[j].data(), s.qdd[j].data(), out.data());
        break;
      case Quantity::Minv: k.mass_matrix_inverse(s.q[j].data(), out.data()); break;
      case Quantity::dtau:
        k.inverse_dynamics_derivatives(s.q[j].data(), s.qd[j].data(), s.qdd[j].data(), out.data());
        break;
      case Quantity::Y:
        k.regressor(s.q[j].data(), s.qd[j].data(), s.qdd[j].data(), out.data());
        break;
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}

void register_all() {
  const std::pair<const char*, Quantity> quantities[] = {
      {"fk", Quantity::fk},    {"Jgeo", Quantity::J},  {"Jdot", Quantity::Jdot},
      {"M", Quantity::M},      {"C", Quantity::C},     {"g", Quantity::g},
      {"tau", Quantity::tau},  {"qdd", Quantity::qdd}, {"Minv", Quantity::Minv},
      {"dtau", Quantity::dtau}, {"Y", Quantity::Y}};
  for (const char* robot : {"planar2r", "puma3", "puma560", "stanford", "panda"})
    for (const auto& [name, what] : quantities)
      for (const char* backend : {"generated", "numeric", "kdl"}) {
        if (what == Quantity::dtau && std::string(backend) == "kdl") continue;  // KDL has none
        const std::string label = std::string(robot) + "/" + name + "/" + backend;
        benchmark::RegisterBenchmark(
            label.c_str(), [robot = std::string(robot), backend = std::string(backend),
                            what = what](benchmark::State& s) { run(s, robot, backend, what); });
      }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
