// Each of the three derivations of [dtau/dq, dtau/dqd] (generator/newton_euler_derivatives.cpp,
// docs/methods.md §4), not only the one a kernel keeps, against the numeric reference's dual
// numbers (runtime/) at random states: on every bundled arm, on iiwa14 (standard DH) and on a
// modified-DH chain with generic twists, a prismatic joint, full inertias and motors.
#include <gtest/gtest.h>

#include <memory>

#include "algorithms.hpp"
#include "backends.hpp"
#include "kernels.hpp"
#include "model.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

/// [dtau/dq, dtau/dqd] at one state by one derivation, in a derivation of its own.
Eigen::MatrixXd derivatives_at(const Chain& chain, TauDerivatives form, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
  Policy policy = Policy::cse_trig();
  Derivation d(chain, policy);
  const Program program = policy.program(inverse_dynamics_derivatives(d, form));
  SymbolValues values;
  for (std::size_t i = 0; i < chain.in.params.size(); ++i)
    values[chain.in.params[i]] = chain.in.param_values[i];
  const int n = d.n();
  for (int i = 0; i < n; ++i) {
    values[chain.in.q[i]] = q[i];
    values[chain.in.qd[i]] = qd[i];
    values[chain.in.qdd[i]] = qdd[i];
  }
  const std::vector<double> out = evaluate(program, values);
  return Eigen::Map<const Eigen::MatrixXd>(out.data(), n, 2 * n);
}

void expect_every_derivation_exact(const Model& model) {
  SCOPED_TRACE(model.name);
  const Chain chain = build_chain(model);
  const int n = static_cast<int>(chain.bodies.size());
  const std::unique_ptr<Kernels> numeric = make_kernels(model, "numeric");
  test::RandomStates random(23);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = random.vector(n), qd = random.vector(n, 2.0),
                          qdd = random.vector(n, 5.0);
    const Eigen::MatrixXd reference = numeric->tau_derivatives(q, qd, qdd);
    // Not a matrix of zeros: the state moves the arm's torques.
    EXPECT_GT(reference.cwiseAbs().maxCoeff(), 1e-2);
    for (TauDerivatives form :
         {TauDerivatives::forward, TauDerivatives::christoffel, TauDerivatives::recursive}) {
      SCOPED_TRACE("derivation " + std::to_string(static_cast<int>(form)));
      EXPECT_MATRIX_NEAR(derivatives_at(chain, form, q, qd, qdd), reference, 1e-12);
    }
  }
}

TEST(TauDerivatives, EveryDerivationOnEveryBundledArm) {
  for (const std::string& name : test::bundled_model_names())
    expect_every_derivation_exact(load_model(test::robot_path(name)));
}

TEST(TauDerivatives, EveryDerivationOnIiwa14) {
  expect_every_derivation_exact(load_model(std::string(DHGEN_SOURCE_DIR) + "/tests/models/iiwa14.yaml"));
}

// Twists that are not multiples of pi/2, offsets along both a and d, a prismatic joint,
// products of inertia and motors (rotor inertia, viscous and Coulomb friction).
TEST(TauDerivatives, EveryDerivationOnAGenericChain) {
  const std::string text =
      "name: generic\nconvention: modified\ngravity: [0, -3, -9]\nlinks:\n"
      "  - {joint: revolute, a: 0, alpha: 0, d: 0.3, theta: 0, mass: 3,\n"
      "     com: [0.02, 0.01, -0.1], inertia: [0.04, 0.05, 0.03, 0.002, -0.001, 0.003],\n"
      "     Jm: 1e-4, G: 50, B: 2e-3, Tc: [0.2, -0.3]}\n"
      "  - {joint: revolute, a: 0.2, alpha: 0.6, d: 0.05, theta: 0.2, mass: 2,\n"
      "     com: [0.1, -0.02, 0.03], inertia: [0.02, 0.03, 0.025, -0.001, 0.002, 0.0015]}\n"
      "  - {joint: prismatic, a: 0.1, alpha: -1.2, d: 0, theta: 0.4, mass: 1.2,\n"
      "     com: [0, 0.03, -0.05], inertia: [0.01, 0.012, 0.008, 0.0005, 0, -0.0004],\n"
      "     Jm: 5e-5, G: -20, B: 1e-3, Tc: [0.1, -0.1]}\n"
      "  - {joint: revolute, a: 0.15, alpha: pi/2, d: 0.1, theta: 0, mass: 0.7,\n"
      "     com: [0.03, 0, 0.02], inertia: [0.003, 0.004, 0.005, 0.0002, 0.0001, 0]}\n";
  expect_every_derivation_exact(load_model_text(text, "generic.yaml"));
}

}  // namespace
}  // namespace dhgen
