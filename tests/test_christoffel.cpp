// The two formulations of the Coriolis matrix (generator/christoffel.cpp): the recursive
// algorithm of Echeandia & Wensing and the Christoffel sum over the derivatives of M's
// program are derived independently and must give the same matrix at random states, on every
// bundled arm and on chains with prismatic joints, generic twists and full inertias.
#include <gtest/gtest.h>

#include "algorithms.hpp"
#include "model.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using GiNaC::ex;

/// C at (q, qd) by one of the two formulations, each in a derivation of its own.
Eigen::MatrixXd coriolis_at(const Chain& chain, bool recursive, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& qd) {
  Policy policy = Policy::cse_trig();
  Derivation d(chain, policy);
  const std::vector<ex> C = recursive ? coriolis_recursive(d)
                                      : coriolis_from_mass_matrix(d, policy.program(mass_matrix(d)));
  SymbolValues values;
  for (std::size_t i = 0; i < chain.in.params.size(); ++i)
    values[chain.in.params[i]] = chain.in.param_values[i];
  for (int i = 0; i < d.n(); ++i) {
    values[chain.in.q[i]] = q[i];
    values[chain.in.qd[i]] = qd[i];
  }
  const std::vector<double> out = evaluate(policy.program(C), values);
  return Eigen::Map<const Eigen::MatrixXd>(out.data(), d.n(), d.n());
}

void expect_same_coriolis(const Model& model) {
  const Chain chain = build_chain(model);
  const int n = static_cast<int>(chain.bodies.size());
  test::RandomStates random(7);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = random.vector(n), qd = random.vector(n, 2.0);
    const Eigen::MatrixXd recursive = coriolis_at(chain, true, q, qd);
    SCOPED_TRACE(model.name);
    EXPECT_MATRIX_NEAR(recursive, coriolis_at(chain, false, q, qd), 1e-12);
    // Not a product of zeros: the arm's C is a matrix of size.
    EXPECT_GT(recursive.cwiseAbs().maxCoeff(), 1e-3) << model.name;
  }
}

TEST(Coriolis, RecursiveIsTheChristoffelMatrixOnEveryBundledArm) {
  for (const std::string& name : test::bundled_model_names())
    expect_same_coriolis(load_model(test::robot_path(name)));
}

TEST(Coriolis, RecursiveIsTheChristoffelMatrixWithPrismaticJointsAndFullInertias) {
  for (const char* convention : {"standard", "modified"}) {
    const std::string text = std::string("name: mixed\nconvention: ") + convention +
                             "\n"
                             "gravity: [0, 0, -9.81]\n"
                             "links:\n"
                             "  - {joint: revolute, a: 0.1, alpha: pi/2, d: 0.2, theta: 0.3, mass: 2,\n"
                             "     com: [0.01, -0.02, 0.05], inertia: [0.05, 0.06, 0.07, 0.001, -0.002, 0.003]}\n"
                             "  - {joint: prismatic, a: 0.3, alpha: 0.7, d: 0.1, theta: 0, mass: 1.5,\n"
                             "     com: [0.1, 0.02, -0.03], inertia: [0.02, 0.03, 0.04, -0.001, 0.002, 0.001]}\n"
                             "  - {joint: revolute, a: 0.25, alpha: -pi/2, d: 0, theta: 0, mass: 1,\n"
                             "     com: [0.05, 0.01, 0.02], inertia: [0.01, 0.012, 0.015]}\n"
                             "  - {joint: prismatic, a: 0, alpha: pi/2, d: 0.05, theta: 0, mass: 0.5,\n"
                             "     com: [0, 0.03, 0.1], inertia: [0.004, 0.005, 0.006, 0.0005, 0, -0.0004]}\n"
                             "  - {joint: revolute, a: 0.08, alpha: 1.1, d: 0.12, theta: -0.4, mass: 0.8,\n"
                             "     com: [0.02, 0, 0.01], inertia: [0.003, 0.004, 0.005, 0, 0.0002, 0]}\n";
    expect_same_coriolis(load_model_text(text, "mixed.yaml"));
  }
}

}  // namespace
}  // namespace dhgen
