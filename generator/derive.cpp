// derive_kernels: every kernel of the kernel table (templates/abi/kernel_abi.h) from the algorithms
// of algorithms.hpp, each in a derivation of its own (a fresh policy, so that a kernel's
// program holds only what it uses).
#include "derive.hpp"

#include "algorithms.hpp"
#include "base_parameters.hpp"
#include "kernel_abi.h"

namespace dhgen {

using GiNaC::ex;

namespace {

std::vector<ex> flatten(const Vec3& p, const Mat3& R) {
  std::vector<ex> out(p.begin(), p.end());
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) out.push_back(R[i][j]);
  return out;
}

std::vector<ex> outputs_fk(Derivation& d) {
  const auto [p, R] = frame_pose(d, joint_poses(d), static_cast<int>(d.chain.frames.size()) - 1);
  return flatten(p, R);
}

std::vector<ex> outputs_frames(Derivation& d) {
  const Poses poses = joint_poses(d);
  std::vector<ex> all;
  for (std::size_t f = 0; f < d.chain.frames.size(); ++f) {
    const auto [p, R] = frame_pose(d, poses, static_cast<int>(f));
    const auto flat = flatten(p, R);
    all.insert(all.end(), flat.begin(), flat.end());
  }
  return all;
}

std::vector<ex> outputs_jacobian(Derivation& d) { return task_jacobian(d, joint_poses(d)); }

std::vector<ex> outputs_jacobian_geometric(Derivation& d) {
  std::vector<ex> all;
  for (const auto& col : geometric_jacobian(d, joint_poses(d)))
    all.insert(all.end(), col.begin(), col.end());
  return all;
}

/// dJ/dt = sum_k dJ/dq_k qd_k, by forward differentiation of J's program.
std::vector<ex> outputs_jacobian_dot(Derivation& d) {
  const Program J = d.alg.policy().program(outputs_jacobian(d));
  GiNaC::exmap seeds;
  for (int k = 0; k < d.n(); ++k) seeds[d.in().q[k]] = d.in().qd[k];
  return differentiate(J, seeds, d.alg.policy());
}

std::vector<ex> outputs_coriolis(Derivation& d) { return coriolis_matrix(d); }

/// Newton-Euler's rigid-body torques plus G^2 Jm qdd and the friction of each joint, on the
/// grouped parameters (grouped_chain): the same torques, fewer operations (docs/methods.md §8).
std::vector<ex> outputs_inverse_dynamics(Derivation& d) { return inverse_dynamics(d); }

std::vector<ex> outputs_mass_matrix(Derivation& d) { return mass_matrix(d); }
std::vector<ex> outputs_gravity(Derivation& d) { return gravity_torque(d); }
std::vector<ex> outputs_kinetic_energy(Derivation& d) { return {kinetic_energy(d)}; }
std::vector<ex> outputs_potential_energy(Derivation& d) {
  return {potential_energy(d, joint_poses(d))};
}
std::vector<ex> outputs_friction(Derivation& d) { return joint_friction(d); }

std::vector<ex> outputs_forward_dynamics(Derivation& d) { return forward_dynamics(d); }
std::vector<ex> outputs_mass_matrix_inverse(Derivation& d) { return mass_matrix_inverse(d); }

/// [dtau/dq, dtau/dqd] (docs/methods.md §4).
std::vector<ex> outputs_inverse_dynamics_derivatives(Derivation& d) {
  return inverse_dynamics_derivatives(d);
}

std::vector<ex> outputs_regressor(Derivation& d) { return regressor(d); }

/// The regressor's columns that lead the base parameters (chain_base_parameters).
std::vector<ex> outputs_regressor_base(Derivation& d) {
  const std::vector<ex> Y = regressor(d);
  const auto n = static_cast<std::size_t>(d.n());
  std::vector<ex> out;
  for (int c : chain_base_parameters(d.chain).columns)
    out.insert(out.end(), Y.begin() + c * n, Y.begin() + (c + 1) * n);
  return out;
}

std::vector<ex> outputs_jacobian_hessian(Derivation& d) { return jacobian_hessian(d); }
std::vector<ex> outputs_manipulability_gradient(Derivation& d) {
  return manipulability_gradient(d);
}

/// A row of the kernel table and the function that derives its outputs.
struct Recipe {
  const char* name;
  int inputs;  // 1: q; 2: q, qd; 3: q, qd, qdd
  int rows, cols;
  const char* symbol;
  const char* tex;
  const char* summary;
  std::vector<ex> (*outputs)(Derivation&);
};

// The kernel table's codes (kernel_abi.h) in this file's terms.
constexpr int Q = 1, QD = 2, QDD = 3;
constexpr int DOF = -1, TASK = -2, FRAMES = -3, DOF2 = -4, STANDARD = -5, BASE = -6, DOFSQ = -7;

/// Every kernel of the table, in its order; a kernel without an outputs_<name> above fails
/// to compile.
const std::vector<Recipe>& recipes() {
#define DHGEN_RECIPE(name, inputs, rows, cols, symbol, tex, summary) \
  Recipe{#name, inputs, rows, cols, symbol, tex, summary, &outputs_##name},
  static const std::vector<Recipe> list = {DHGEN_KERNELS(DHGEN_RECIPE)};
#undef DHGEN_RECIPE
  return list;
}

/// A dimension code's value; BASE is the output's size over the other dimension.
int dimension(int code, const Chain& chain, std::size_t size, int other) {
  switch (code) {
    case DOF: return static_cast<int>(chain.bodies.size());
    case STANDARD: return parameters_per_body * static_cast<int>(chain.bodies.size());
    case BASE: return static_cast<int>(size) / other;
    case TASK: return static_cast<int>(chain.task.size());
    case FRAMES: return static_cast<int>(chain.frames.size());
    case DOF2: return 2 * static_cast<int>(chain.bodies.size());
    case DOFSQ: return static_cast<int>(chain.bodies.size() * chain.bodies.size());
    default: return code;
  }
}

KernelProgram derive(const Chain& chain, const Recipe& r, Policy policy) {
  Derivation d(chain, policy);
  std::vector<ex> outputs;
  try {
    outputs = r.outputs(d);
  } catch (const ExpressionTooLarge& e) {
    throw ExpressionTooLarge("deriving kernel '" + std::string(r.name) + "': " + e.what());
  }
  KernelProgram k;
  k.name = r.name;
  k.summary = r.summary;
  k.symbol = r.symbol;
  k.tex = r.tex;
  k.uses_qd = r.inputs >= QD;
  k.uses_qdd = r.inputs == QDD;
  k.rows = dimension(r.rows, chain, outputs.size(), 1);
  k.cols = dimension(r.cols, chain, outputs.size(), k.rows);
  k.program = policy.program(outputs);
  return k;
}

}  // namespace

std::vector<KernelProgram> derive_kernels(const Chain& chain, const Budget& budget) {
  std::vector<KernelProgram> out;
  for (const Recipe& r : recipes()) out.push_back(derive(chain, r, Policy::cse_trig(budget)));
  return out;
}

KernelProgram derive_kernel(const Chain& chain, const std::string& name, const Budget& budget) {
  for (const Recipe& r : recipes())
    if (name == r.name) return derive(chain, r, Policy::cse_trig(budget));
  throw std::invalid_argument("derive_kernel: no kernel named '" + name + "'");
}

ClosedForms derive_closed_forms(const Chain& chain, std::size_t max_size) {
  ClosedForms out;
  for (const Recipe& r : recipes()) {
    try {
      out.kernels.push_back(derive(chain, r, Policy::closed_form(max_size)));
    } catch (const ClosedFormTooLarge&) {
      out.too_large.push_back(r.name);
    } catch (const ExpressionTooLarge&) {  // beyond the budget: far beyond max_size too
      out.too_large.push_back(r.name);
    }
  }
  return out;
}

}  // namespace dhgen
