// derive_kernels: every kernel's outputs from the algorithms of algorithms.hpp, each in a
// derivation of its own (a fresh policy, so that a kernel's program holds only what it uses).
#include "derive.hpp"

#include <functional>

#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

std::vector<ex> flatten(const Vec3& p, const Mat3& R) {
  std::vector<ex> out(p.begin(), p.end());
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) out.push_back(R[i][j]);
  return out;
}

std::vector<ex> fk(Derivation& d) {
  const auto [p, R] = frame_pose(d, joint_poses(d), static_cast<int>(d.chain.frames.size()) - 1);
  return flatten(p, R);
}

std::vector<ex> frames(Derivation& d) {
  const Poses poses = joint_poses(d);
  std::vector<ex> all;
  for (std::size_t f = 0; f < d.chain.frames.size(); ++f) {
    const auto [p, R] = frame_pose(d, poses, static_cast<int>(f));
    const auto flat = flatten(p, R);
    all.insert(all.end(), flat.begin(), flat.end());
  }
  return all;
}

std::vector<ex> jacobian(Derivation& d) { return task_jacobian(d, joint_poses(d)); }

std::vector<ex> jacobian_geometric(Derivation& d) {
  std::vector<ex> all;
  for (const auto& col : geometric_jacobian(d, joint_poses(d))) all.insert(all.end(), col.begin(), col.end());
  return all;
}

/// dJ/dt = sum_k dJ/dq_k qd_k, by forward differentiation of J's program.
std::vector<ex> jacobian_dot(Derivation& d) {
  const Program J = d.alg.policy().program(jacobian(d));
  GiNaC::exmap seeds;
  for (int k = 0; k < d.n(); ++k) seeds[d.in().q[k]] = d.in().qd[k];
  return differentiate(J, seeds, d.alg.policy());
}

std::vector<ex> coriolis(Derivation& d) {
  return coriolis_matrix(d, d.alg.policy().program(mass_matrix(d)));
}

std::vector<ex> inverse_dynamics(Derivation& d) { return newton_euler(d, NewtonEulerTerms{}); }

struct Recipe {
  const char* name;
  const char* summary;
  const char* symbol;  // in comments of the generated code (as Kernels' wrappers: M, C, J)
  const char* tex;     // in LaTeX
  bool uses_qd, uses_qdd;
  std::function<std::pair<int, int>(const Chain&)> shape;  // rows, cols
  std::function<std::vector<ex>(Derivation&)> outputs;
};

int dof(const Chain& c) { return static_cast<int>(c.bodies.size()); }
int task(const Chain& c) { return static_cast<int>(c.task.size()); }

const std::vector<Recipe>& recipes() {
  using Shape = std::pair<int, int>;
  const auto scalar = [](const Chain&) { return Shape{1, 1}; };
  const auto vector = [](const Chain& c) { return Shape{dof(c), 1}; };
  const auto square = [](const Chain& c) { return Shape{dof(c), dof(c)}; };
  const auto task_by_dof = [](const Chain& c) { return Shape{task(c), dof(c)}; };
  static const std::vector<Recipe> list = {
      {"fk", "end point position (3) and orientation (3x3)", "fk", "\\mathrm{fk}", false, false,
       [](const Chain&) { return Shape{12, 1}; }, fk},
      {"frames", "every DH frame: position (3) and rotation (3x3)", "frames", "F", false, false,
       [](const Chain& c) { return Shape{12, static_cast<int>(c.frames.size())}; }, frames},
      {"jacobian", "task-row position Jacobian du/dq", "J", "J", false, false, task_by_dof, jacobian},
      {"jacobian_geometric", "geometric Jacobian [v; w] of the end point",
       "Jgeo", "J^{\\mathrm{geo}}", false, false,
       [](const Chain& c) { return Shape{6, dof(c)}; }, jacobian_geometric},
      {"jacobian_dot", "time derivative of the task-row Jacobian", "Jdot", "\\dot J", true, false, task_by_dof,
       jacobian_dot},
      {"mass_matrix", "joint-space inertia matrix M(q)", "M", "M", false, false, square, mass_matrix},
      {"coriolis", "Coriolis matrix C(q, qd), Christoffel form", "C", "C", true, false, square, coriolis},
      {"gravity", "gravity torque g(q) = dV/dq", "g", "g", false, false, vector, gravity_torque},
      {"inverse_dynamics", "tau = M qdd + C qd + g (Newton-Euler)", "tau", "\\tau", true, true, vector,
       inverse_dynamics},
      {"kinetic_energy", "kinetic energy T", "T", "T", true, false, scalar,
       [](Derivation& d) { return std::vector<ex>{kinetic_energy(d)}; }},
      {"potential_energy", "potential energy V", "V", "V", false, false, scalar,
       [](Derivation& d) { return std::vector<ex>{potential_energy(d, joint_poses(d))}; }},
  };
  return list;
}

KernelProgram derive(const Chain& chain, const Recipe& r, Policy policy) {
  Derivation d(chain, policy);
  const std::vector<ex> outputs = r.outputs(d);
  const auto [rows, cols] = r.shape(chain);
  return {r.name, r.summary, r.symbol, r.tex, r.uses_qd, r.uses_qdd, rows, cols, policy.program(outputs)};
}

}  // namespace

std::vector<KernelProgram> derive_kernels(const Chain& chain) {
  std::vector<KernelProgram> out;
  for (const Recipe& r : recipes()) out.push_back(derive(chain, r, Policy::cse_trig()));
  return out;
}

ClosedForms derive_closed_forms(const Chain& chain, std::size_t max_size) {
  ClosedForms out;
  for (const Recipe& r : recipes()) {
    try {
      out.kernels.push_back(derive(chain, r, Policy::closed_form(max_size)));
    } catch (const ClosedFormTooLarge&) {
      out.too_large.push_back(r.name);
    }
  }
  return out;
}

}  // namespace dhgen
