// dhgen's generated kernels beside Pinocchio's algorithms, in one run, on the PUMA 560 (with
// its motors) and the Panda: τ against RNEA, M against CRBA, forward dynamics against ABA and
// [∂τ/∂q, ∂τ/∂q̇] against computeRNEADerivatives (docs/benchmarks.md, Pinocchio side by side).
// Built only when CMake is given a Pinocchio (DHGEN_PINOCCHIO_INCLUDE_DIR or an installed
// package); Debian 12 packages none, and nothing else in dhgen needs it.
//
// The Pinocchio model is made from the same model file as dhgen's kernels, row by row
// (pinocchio_model): each DH row's joint about its z axis, the link's mass, centre of mass and
// inertia about it in the row's frame, and the rotor inertia G² Jm as Pinocchio's armature,
// which is dhgen's rotor model exactly (docs/methods.md §4: a diagonal term of M, nothing in
// C). Pinocchio has no friction in its algorithms: dhgen's τ_f (its friction kernel) is
// subtracted before comparing, and ∂τ_f/∂q̇ = diag(G² B) (sign Coulomb term) likewise. Before
// anything is timed, both are compared at 256 random states (check_arms); the program stops with
// a message if any output differs by more than 1e-9 of its largest entry. Run:
//   ./build/bench_pinocchio --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// or bench/pinocchio_table.py, which runs it and prints docs/benchmarks.md's table.
// Names: pinocchio/<arm>/<kernel> (-world: Convention::WORLD instead of Pinocchio's default
// LOCAL) beside <arm>/<kernel>/generated (both one state a call, 64 states in turn; dhgen's
// through dhgen::Kernels as in bench_kernels) and <arm>/<kernel>/batch (1024 states a call on one
// thread; the counter per_state is the time per state).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <memory>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea-derivatives.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/model.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "backends.hpp"
#include "model.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

pinocchio::SE3 rot_x(double angle) {
  return pinocchio::SE3(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                        Eigen::Vector3d::Zero());
}
pinocchio::SE3 rot_z(double angle) {
  return pinocchio::SE3(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                        Eigen::Vector3d::Zero());
}
pinocchio::SE3 trans(double x, double z) {
  return pinocchio::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0, z));
}

/// A DH row at q = 0 as before * joint * after, the joint a rotation about (or a translation
/// along) the z axis between them (docs/methods.md §1). Standard: Rz(θ) Tz(d) · joint ·
/// Tx(a) Rx(α), since Rz(q) commutes with Tz(d) and Tz(q) with Rz(θ); modified: Rx(α) Tx(a)
/// Rz(θ) Tz(d) · joint. θ and d are the row's offsets.
std::pair<pinocchio::SE3, pinocchio::SE3> split_row(const dhgen::NumericLink& link,
                                                    dhgen::Convention convention) {
  if (convention == dhgen::Convention::standard)
    return {rot_z(link.theta) * trans(0, link.d), trans(link.a, 0) * rot_x(link.alpha)};
  return {rot_x(link.alpha) * trans(link.a, 0) * rot_z(link.theta) * trans(0, link.d),
          pinocchio::SE3::Identity()};
}

/// The arm as a Pinocchio model: one joint per moving DH row (RZ or PZ in the row's joint
/// frame), each link's body in its row's frame, G² Jm as armature, the model's gravity.
pinocchio::Model pinocchio_model(const dhgen::NumericModel& arm) {
  pinocchio::Model model;
  pinocchio::JointIndex parent = 0;
  // From joint `parent`'s frame to the frame the last row ended in.
  pinocchio::SE3 pending = pinocchio::SE3::Identity();
  for (std::size_t i = 0; i < arm.links.size(); ++i) {
    const dhgen::NumericLink& link = arm.links[i];
    const auto [before, after] = split_row(link, arm.convention);
    const std::string name = "joint" + std::to_string(i + 1);
    if (link.joint == dhgen::JointType::fixed) {
      pending = pending * before * after;
    } else {
      parent = link.joint == dhgen::JointType::revolute
                   ? model.addJoint(parent, pinocchio::JointModelRZ(), pending * before, name)
                   : model.addJoint(parent, pinocchio::JointModelPZ(), pending * before, name);
      model.armature[model.joints[parent].idx_v()] = link.G * link.G * link.Jm;
      pending = after;
    }
    model.appendBodyToJoint(parent, pinocchio::Inertia(link.mass, link.com, link.inertia), pending);
  }
  model.gravity = pinocchio::Motion(arm.gravity, Eigen::Vector3d::Zero());
  return model;
}

struct Arm {
  dhgen::NumericModel numeric;
  std::unique_ptr<dhgen::Kernels> kernels;  // "generated"
  pinocchio::Model model;
  // 1024 random states, one a column (so count x n row-major, a batch's layout); qdd stands
  // for τ in forward dynamics.
  MatrixXd q, qd, qdd;
};

const char* const arm_names[] = {"puma560", "panda"};

Arm& arm(const std::string& name) {
  static std::map<std::string, Arm> arms;
  Arm& a = arms[name];
  if (a.kernels) return a;
  const dhgen::Model model = dhgen::load_model(dhgen::resolve_model_path(name));
  a.numeric = dhgen::evaluate_model(model);
  a.kernels = dhgen::make_kernels(model, "generated");
  a.model = pinocchio_model(a.numeric);
  const int n = a.kernels->dof();
  if (a.model.nv != n) throw std::logic_error(name + ": the Pinocchio model has another dof");
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-3, 3);
  a.q.resize(n, 1024), a.qd.resize(n, 1024), a.qdd.resize(n, 1024);
  for (int i = 0; i < 1024; ++i)
    for (int j = 0; j < n; ++j) a.q(j, i) = u(rng), a.qd(j, i) = u(rng), a.qdd(j, i) = u(rng);
  return a;
}

/// max |x - y| over the largest |y|: the agreement of x with the reference y.
double relative_difference(const MatrixXd& x, const MatrixXd& y) {
  return (x - y).cwiseAbs().maxCoeff() / std::max(y.cwiseAbs().maxCoeff(), 1e-300);
}

/// The worst relative differences of dhgen's τ, M, q̈ and ∂τ from Pinocchio's over 256
/// states, in that order.
std::array<double, 4> compare(Arm& a) {
  const dhgen::Kernels& k = *a.kernels;
  const int n = k.dof();
  pinocchio::Data data(a.model);
  std::array<double, 4> worst{};
  VectorXd out(n), friction(n), viscous(n);
  MatrixXd M(n, n), dtau(n, 2 * n);
  for (int j = 0, i = 0; j < n; ++i)
    if (a.numeric.links[i].joint != dhgen::JointType::fixed) {
      const dhgen::NumericLink& link = a.numeric.links[i];
      viscous[j++] = link.G * link.G * link.B;
    }
  for (int s = 0; s < 256; ++s) {
    const VectorXd q = a.q.col(s), qd = a.qd.col(s), qdd = a.qdd.col(s);
    k.friction(q.data(), qd.data(), friction.data());
    k.inverse_dynamics(q.data(), qd.data(), qdd.data(), out.data());
    worst[0] = std::max(
        worst[0], relative_difference(out - friction, pinocchio::rnea(a.model, data, q, qd, qdd)));
    k.mass_matrix(q.data(), M.data());
    pinocchio::crba(a.model, data, q);
    data.M.triangularView<Eigen::StrictlyLower>() =
        data.M.transpose().triangularView<Eigen::StrictlyLower>();
    worst[1] = std::max(worst[1], relative_difference(M, data.M));
    k.forward_dynamics(q.data(), qd.data(), qdd.data(), out.data());  // qdd stands for τ
    worst[2] = std::max(
        worst[2],
        relative_difference(out, pinocchio::aba(a.model, data, q, qd, VectorXd(qdd - friction))));
    k.inverse_dynamics_derivatives(q.data(), qd.data(), qdd.data(), dtau.data());
    pinocchio::computeRNEADerivatives(a.model, data, q, qd, qdd);
    MatrixXd reference(n, 2 * n);
    reference << data.dtau_dq, data.dtau_dv;
    reference.rightCols(n).diagonal() += viscous;
    worst[3] = std::max(worst[3], relative_difference(dtau, reference));
  }
  return worst;
}

/// Compares every arm; false (with the differences printed) when one differs by more than
/// 1e-9 relative.
bool check_arms() {
  static const char* const kernels[] = {"tau (RNEA)", "M (CRBA)", "qdd (ABA)",
                                        "dtau (computeRNEADerivatives)"};
  bool agree = true;
  for (const char* name : arm_names) {
    Arm& a = arm(name);
    if (a.numeric.coulomb != dhgen::Coulomb::sign) {
      std::fprintf(stderr, "%s: only the sign Coulomb term is compared\n", name);
      return false;
    }
    const std::array<double, 4> worst = compare(a);
    for (int i = 0; i < 4; ++i) {
      std::fprintf(stderr, "%s %s: dhgen and Pinocchio differ by %.2e relative\n", name, kernels[i],
                   worst[i]);
      if (!(worst[i] <= 1e-9)) agree = false;
    }
  }
  return agree;
}

enum class Kernel { tau, M, qdd, dtau };

/// The one-state benchmarks cycle through this many states, as bench_kernels does.
constexpr std::size_t one_state_cycle = 64;

const std::pair<const char*, Kernel> timed_kernels[] = {
    {"tau", Kernel::tau}, {"M", Kernel::M}, {"qdd", Kernel::qdd}, {"dtau", Kernel::dtau}};

/// One state a call, the first one_state_cycle states in turn (Convention::WORLD when `world`).
void run_pinocchio(benchmark::State& state, const std::string& name, Kernel what, bool world) {
  Arm& a = arm(name);
  pinocchio::Data data(a.model);
  const pinocchio::Convention convention =
      world ? pinocchio::Convention::WORLD : pinocchio::Convention::LOCAL;
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t j = i++ % one_state_cycle;
    switch (what) {
      case Kernel::tau:
        pinocchio::rnea(a.model, data, a.q.col(j), a.qd.col(j), a.qdd.col(j));
        break;
      case Kernel::M: pinocchio::crba(a.model, data, a.q.col(j), convention); break;
      case Kernel::qdd:
        pinocchio::aba(a.model, data, a.q.col(j), a.qd.col(j), a.qdd.col(j), convention);
        break;
      case Kernel::dtau:
        pinocchio::computeRNEADerivatives(a.model, data, a.q.col(j), a.qd.col(j), a.qdd.col(j));
        break;
    }
    benchmark::DoNotOptimize(data.tau.data());
    benchmark::DoNotOptimize(data.M.data());
    benchmark::DoNotOptimize(data.ddq.data());
    benchmark::ClobberMemory();
  }
}

std::size_t table_index(Kernel what) {
  switch (what) {
    case Kernel::tau: return dhgen::kernel_index("inverse_dynamics");
    case Kernel::M: return dhgen::kernel_index("mass_matrix");
    case Kernel::qdd: return dhgen::kernel_index("forward_dynamics");
    case Kernel::dtau: break;
  }
  return dhgen::kernel_index("inverse_dynamics_derivatives");
}

/// dhgen's kernel at one state a call, the first one_state_cycle states in turn.
void run_generated(benchmark::State& state, const std::string& name, Kernel what) {
  Arm& a = arm(name);
  const std::size_t index = table_index(what);
  std::vector<double> out(static_cast<std::size_t>(a.kernels->output_size(index)));
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t j = i++ % one_state_cycle;
    a.kernels->call(index, a.q.col(j).data(), a.qd.col(j).data(), a.qdd.col(j).data(), out.data());
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}

/// dhgen's kernel at the 1024 states in one call of its batch entry point, on one thread;
/// per_state is the time per state.
void run_batch(benchmark::State& state, const std::string& name, Kernel what) {
  Arm& a = arm(name);
  const std::size_t index = table_index(what);
  const auto count = static_cast<std::ptrdiff_t>(a.q.cols());
  std::vector<double> out(static_cast<std::size_t>(count) * a.kernels->output_size(index));
  for (auto _ : state) {
    a.kernels->call_batch(index, count, a.q.data(), a.qd.data(), a.qdd.data(), out.data(), 1);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["per_state"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * count,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

/// For every arm and kernel, Pinocchio's then dhgen's, next to each other in the output.
void register_all() {
  for (const char* name : arm_names)
    for (const auto& [kernel, what] : timed_kernels) {
      const std::string arm_name = name, label = arm_name + "/" + kernel;
      benchmark::RegisterBenchmark(("pinocchio/" + label).c_str(), [=](benchmark::State& s) {
        run_pinocchio(s, arm_name, what, false);
      });
      if (what == Kernel::M || what == Kernel::qdd)
        benchmark::RegisterBenchmark(
            ("pinocchio/" + label + "-world").c_str(),
            [=](benchmark::State& s) { run_pinocchio(s, arm_name, what, true); });
      benchmark::RegisterBenchmark((label + "/generated").c_str(),
                                   [=](benchmark::State& s) { run_generated(s, arm_name, what); });
      benchmark::RegisterBenchmark((label + "/batch").c_str(),
                                   [=](benchmark::State& s) { run_batch(s, arm_name, what); });
    }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (!check_arms()) {
      std::fprintf(stderr,
                   "bench_pinocchio: dhgen's kernels and Pinocchio disagree (more than 1e-9 "
                   "relative); nothing timed\n");
      return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pinocchio: %s\n", e.what());
    return 1;
  }
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
