// Kernels side by side in one run: generated vs numeric reference vs KDL, for FK, J, J̇, M, C,
// g, τ, forward dynamics q̈(q, q̇, τ) ("qdd"; the numeric reference's is its M solve: CRBA,
// Newton–Euler and Eigen's LDLᵀ), M⁻¹, [∂τ/∂q, ∂τ/∂q̇] ("dtau", not in KDL) and the regressor
// Y on every bundled arm (states drawn in set-up); every other kernel of the table (frames, the
// task-row J, T, V, τ_f, Y_b) on the generated variants below only, through Kernels::call. Beside the compiled-in generated kernels:
// the same through their entry points from precomputed sines and cosines (generated-sincos),
// and built again with libm's sin and cos one angle at a time as before the vectorised sines
// and cosines (generated-libm, DHGEN_SINCOS_LIBM) and with -mavx2 (generated-avx2), both
// loaded from modules the build makes beside this program. Run:
//   ./build/bench_kernels --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
// and compare medians (the machine is shared and noisy). `<arm>/<kernel>/batch` is the same kernel
// at 1024 states through its batch entry point, time per state (batch-avx2, batch-sse2: capped
// at AVX2's 4 lanes and SSE2's 2). tools/benchmarks.py runs it and
// writes docs/benchmarks.md with the ratios.
#include <benchmark/benchmark.h>

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>

#include "analysis/ik.hpp"
#include "analysis/ik_closed.hpp"
#include "backends.hpp"
#include "kernels/generated_backend.hpp"

namespace {

struct States {
  std::vector<Eigen::VectorXd> q, qd, qdd, sin_q, cos_q;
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
    s.sin_q.push_back(q.array().sin());
    s.cos_q.push_back(q.array().cos());
  }
  return s;
}

/// The generated kernels of `robot` in the module `library` (bench_generated_libm, _avx2).
std::unique_ptr<dhgen::Kernels> load_module(const char* library, const std::string& robot) {
  std::shared_ptr<void> handle(::dlopen(library, RTLD_NOW | RTLD_LOCAL), [](void* h) {
    if (h) ::dlclose(h);
  });
  if (!handle) throw std::runtime_error(std::string("dlopen: ") + ::dlerror());
  const std::string symbol = "dhgen_" + robot + "_kernels";
  auto* table = reinterpret_cast<dhgen_table_fn>(::dlsym(handle.get(), symbol.c_str()));
  if (!table) throw std::runtime_error(std::string(library) + " has no " + symbol);
  return std::make_unique<dhgen::GeneratedKernels>(table(), std::vector<double>{}, handle);
}

const dhgen::Kernels& kernels(const std::string& robot, const std::string& backend) {
  static std::map<std::string, std::unique_ptr<dhgen::Kernels>> cache;
  auto& k = cache[robot + "/" + backend];
  if (k) return *k;
  if (backend == "generated-libm") {
    k = load_module(DHGEN_BENCH_LIBM, robot);
  } else if (backend == "generated-avx2") {
    k = load_module(DHGEN_BENCH_AVX2, robot);
  } else {
    const std::string name = backend == "generated-sincos" ? "generated" : backend;
    k = dhgen::make_kernels(dhgen::load_model(dhgen::resolve_model_path(robot)), name);
  }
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
  if (backend == "generated-sincos") {
    for (auto _ : state) {
      const std::size_t j = i++ & 63;
      const double *q = s.q[j].data(), *sq = s.sin_q[j].data(), *cq = s.cos_q[j].data();
      switch (what) {
        case Quantity::fk: k.fk_sincos(q, sq, cq, out.data()); break;
        case Quantity::Jdot: k.jacobian_dot_sincos(q, sq, cq, s.qd[j].data(), out.data()); break;
        case Quantity::M: k.mass_matrix_sincos(q, sq, cq, out.data()); break;
        case Quantity::g: k.gravity_sincos(q, sq, cq, out.data()); break;
        case Quantity::tau:
          k.inverse_dynamics_sincos(q, sq, cq, s.qd[j].data(), s.qdd[j].data(), out.data());
          break;
        case Quantity::C: k.coriolis_sincos(q, sq, cq, s.qd[j].data(), out.data()); break;
        case Quantity::J: k.jacobian_geometric_sincos(q, sq, cq, out.data()); break;
        case Quantity::qdd:  // the random qdd stands for tau
          k.forward_dynamics_sincos(q, sq, cq, s.qd[j].data(), s.qdd[j].data(), out.data());
          break;
        case Quantity::Minv: k.mass_matrix_inverse_sincos(q, sq, cq, out.data()); break;
        case Quantity::dtau:
          k.inverse_dynamics_derivatives_sincos(q, sq, cq, s.qd[j].data(), s.qdd[j].data(),
                                                out.data());
          break;
        case Quantity::Y:
          k.regressor_sincos(q, sq, cq, s.qd[j].data(), s.qdd[j].data(), out.data());
          break;
      }
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
    }
    return;
  }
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

/// Kernel `index` of the table through Kernels::call (call_sincos for generated-sincos).
void run_row(benchmark::State& state, const std::string& robot, const std::string& backend,
             std::size_t index) {
  const dhgen::Kernels& k = kernels(robot, backend);
  const int n = k.dof();
  const States s = random_states(n, 64);
  std::vector<double> out(static_cast<std::size_t>(std::max({10 * n * n, 12 * k.frame_count(), 12})));
  const bool from_sincos = backend == "generated-sincos";
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t j = i++ & 63;
    if (from_sincos)
      k.call_sincos(index, s.q[j].data(), s.sin_q[j].data(), s.cos_q[j].data(), s.qd[j].data(),
                    s.qdd[j].data(), out.data());
    else
      k.call(index, s.q[j].data(), s.qd[j].data(), s.qdd[j].data(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}

/// Kernel `index` at 1024 states through one call of its batch entry point (Kernels::call_batch
/// on one thread: W states a lane); the counter per_state is the processor time per state, to
/// read beside `<arm>/<kernel>/generated`'s time per call. `lanes` caps the
/// width (DHGEN_BATCH_LANES: "4" is AVX2's on a processor with AVX-512), null leaves the
/// widest.
void run_batch(benchmark::State& state, const std::string& robot, std::size_t index,
               const char* lanes) {
  const dhgen::Kernels& k = kernels(robot, "generated");
  constexpr int count = 1024;
  const int n = k.dof();
  std::vector<double> q, qd, qdd;
  const States s = random_states(n, count);
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < n; ++j) {
      q.push_back(s.q[i][j]);
      qd.push_back(s.qd[i][j]);
      qdd.push_back(s.qdd[i][j]);
    }
  std::vector<double> out(static_cast<std::size_t>(count) * k.output_size(index));
  if (lanes)
    ::setenv("DHGEN_BATCH_LANES", lanes, 1);
  else
    ::unsetenv("DHGEN_BATCH_LANES");
  for (auto _ : state) {
    k.call_batch(index, count, q.data(), qd.data(), qdd.data(), out.data(), 1);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_state"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * count,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  ::unsetenv("DHGEN_BATCH_LANES");
}

/// Inverse kinematics of 64 poses (fk of random q within the limits): "generated" is the
/// closed form (every branch, kernel_abi.h's inverse_kinematics), "numeric" today's path of
/// `dhgen ik` (ik_branches: damped least squares from 64 seeds, on the generated kernels).
/// The UR5e is tests/models/ur5e.yaml (compiled on demand).
void run_ik(benchmark::State& state, const std::string& robot, const std::string& method) {
  const std::string arm =
      robot == "ur5e" ? std::string(DHGEN_BENCH_SOURCE_DIR) + "/tests/models/ur5e.yaml" : robot;
  const dhgen::Kernels& k = kernels(arm, "generated");
  const dhgen::Model model = dhgen::load_model(dhgen::resolve_model_path(arm));
  const dhgen::JointLimits limits = dhgen::joint_limits(model);
  std::mt19937_64 rng(42);
  std::vector<std::array<double, 12>> poses(64);
  for (auto& pose : poses) {
    Eigen::VectorXd q(6);
    for (int j = 0; j < 6; ++j)
      q[j] = std::uniform_real_distribution<double>(limits.lower[j], limits.upper[j])(rng);
    pose = dhgen::end_pose(k, q.data());
  }
  double solutions[DHGEN_IK_MAX_SOLUTIONS * 6];
  int count = 0, flags[DHGEN_IK_MAX_SOLUTIONS];
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& pose = poses[i++ & 63];
    if (method == "generated") {
      k.inverse_kinematics(pose.data(), nullptr, solutions, &count, flags);
    } else {
      Eigen::Matrix3d R;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) R(r, c) = pose[3 * r + c];
      const Eigen::Vector3d p(pose[9], pose[10], pose[11]);
      count = static_cast<int>(dhgen::ik_branches(model, k, dhgen::pose_goal(p, R)).solutions.size());
    }
    benchmark::DoNotOptimize(count);
    benchmark::ClobberMemory();
  }
}

void register_all() {
  for (const char* robot : {"puma560", "stanford", "ur5e"})
    for (const char* method : {"generated", "numeric"}) {
      const std::string label = std::string(robot) + "/ik/" + method;
      benchmark::RegisterBenchmark(label.c_str(), [robot = std::string(robot),
                                                   method = std::string(method)](
                                                      benchmark::State& s) { run_ik(s, robot, method); });
    }
  const std::pair<const char*, Quantity> quantities[] = {
      {"fk", Quantity::fk},    {"Jgeo", Quantity::J},  {"Jdot", Quantity::Jdot},
      {"M", Quantity::M},      {"C", Quantity::C},     {"g", Quantity::g},
      {"tau", Quantity::tau},  {"qdd", Quantity::qdd}, {"Minv", Quantity::Minv},
      {"dtau", Quantity::dtau}, {"Y", Quantity::Y}};
  for (const char* robot : {"planar2r", "puma3", "puma560", "stanford", "panda"})
    for (const auto& [name, what] : quantities)
      for (const char* backend : {"generated", "generated-sincos", "generated-libm",
                                  "generated-avx2", "numeric", "kdl"}) {
        if (std::string(backend) == "generated-avx2" && !__builtin_cpu_supports("avx2")) continue;
        if (what == Quantity::dtau && std::string(backend) == "kdl") continue;  // KDL has none
        const std::string label = std::string(robot) + "/" + name + "/" + backend;
        benchmark::RegisterBenchmark(
            label.c_str(), [robot = std::string(robot), backend = std::string(backend),
                            what = what](benchmark::State& s) { run(s, robot, backend, what); });
      }
  const std::vector<dhgen::KernelInfo>& table = dhgen::kernel_table();
  for (const char* robot : {"planar2r", "puma3", "puma560", "stanford", "panda"})
    for (std::size_t index = 0; index < table.size(); ++index) {
      const std::string name = table[index].symbol;
      if (std::any_of(std::begin(quantities), std::end(quantities),
                      [&](const auto& q) { return name == q.first; }))
        continue;
      for (const char* backend :
           {"generated", "generated-sincos", "generated-libm", "generated-avx2"}) {
        if (std::string(backend) == "generated-avx2" && !__builtin_cpu_supports("avx2")) continue;
        const std::string label = std::string(robot) + "/" + name + "/" + backend;
        benchmark::RegisterBenchmark(
            label.c_str(), [robot = std::string(robot), backend = std::string(backend),
                            index](benchmark::State& s) { run_row(s, robot, backend, index); });
      }
    }
  for (const char* robot : {"planar2r", "puma3", "puma560", "stanford", "panda"})
    for (std::size_t index = 0; index < table.size(); ++index)
      for (const auto& [suffix, lanes] : {std::pair<const char*, const char*>{"batch", nullptr},
                                          {"batch-avx2", "4"}, {"batch-sse2", "2"}}) {
        if (lanes && std::string(lanes) == "4" && !__builtin_cpu_supports("avx2")) continue;
        const std::string label = std::string(robot) + "/" + table[index].symbol + "/" + suffix;
        benchmark::RegisterBenchmark(label.c_str(),
                                     [robot = std::string(robot), index, lanes = lanes](
                                         benchmark::State& s) { run_batch(s, robot, index, lanes); });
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
