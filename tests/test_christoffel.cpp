// The two formulations of the Coriolis matrix (generator/christoffel.cpp): the recursive
// algorithm of Echeandia & Wensing and the Christoffel sum over the derivatives of M's
// program are derived independently and must give the same matrix at random states, on every
// bundled arm and on chains with prismatic joints, generic twists and full inertias, and the
// same as the numeric reference (automatic differentiation of M, runtime/).
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

#include "algorithms.hpp"
#include "backends.hpp"
#include "kernels.hpp"
#include "model.hpp"
#include "printer.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using GiNaC::ex;

enum class Formulation { recursive, from_mass_matrix, chosen };

/// The program of C by one of the formulations, in a derivation of its own.
Program coriolis_program(const Chain& chain, Formulation f) {
  Policy policy = Policy::cse_trig();
  Derivation d(chain, policy);
  const std::vector<ex> C =
      f == Formulation::recursive          ? coriolis_recursive(d)
      : f == Formulation::from_mass_matrix ? coriolis_from_mass_matrix(d, policy.program(mass_matrix(d)))
                                           : coriolis_matrix(d);
  return policy.program(C);
}

/// C at (q, qd) by one of the formulations.
Eigen::MatrixXd coriolis_at(const Chain& chain, Formulation f, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& qd) {
  SymbolValues values;
  for (std::size_t i = 0; i < chain.in.params.size(); ++i)
    values[chain.in.params[i]] = chain.in.param_values[i];
  const int n = static_cast<int>(chain.bodies.size());
  for (int i = 0; i < n; ++i) {
    values[chain.in.q[i]] = q[i];
    values[chain.in.qd[i]] = qd[i];
  }
  const std::vector<double> out = evaluate(coriolis_program(chain, f), values);
  return Eigen::Map<const Eigen::MatrixXd>(out.data(), n, n);
}

/// The recursive C against the Christoffel sum over dM/dq (to 1e-12) and against the
/// numeric reference (to 1e-10) at random states.
void expect_same_coriolis(const Model& model, Formulation f = Formulation::recursive) {
  const Chain chain = build_chain(model);
  const int n = static_cast<int>(chain.bodies.size());
  const std::unique_ptr<Kernels> numeric = make_kernels(model, "numeric");
  test::RandomStates random(7);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = random.vector(n), qd = random.vector(n, 2.0);
    const Eigen::MatrixXd C = coriolis_at(chain, f, q, qd);
    SCOPED_TRACE(model.name);
    if (n <= 8) EXPECT_MATRIX_NEAR(C, coriolis_at(chain, Formulation::from_mass_matrix, q, qd), 1e-12);
    EXPECT_MATRIX_NEAR(C, numeric->C(q, qd), 1e-10);
    // Not a product of zeros: the arm's C is a matrix of size.
    EXPECT_GT(C.cwiseAbs().maxCoeff(), 1e-3);
  }
}

const char* const mixed_rows =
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

/// A chain of the five mixed rows repeated `copies` times.
Model mixed_chain(const std::string& convention, int copies) {
  std::string text = "name: mixed\nconvention: " + convention + "\ngravity: [0, 0, -9.81]\nlinks:\n";
  for (int i = 0; i < copies; ++i) text += mixed_rows;
  return load_model_text(text, "mixed.yaml");
}

TEST(Coriolis, RecursiveIsTheChristoffelMatrixOnEveryBundledArm) {
  for (const std::string& name : test::bundled_model_names())
    expect_same_coriolis(load_model(test::robot_path(name)));
}

TEST(Coriolis, RecursiveIsTheChristoffelMatrixWithPrismaticJointsAndFullInertias) {
  for (const char* convention : {"standard", "modified"}) expect_same_coriolis(mixed_chain(convention, 1));
}

TEST(Coriolis, LongChainsTakeTheRecursiveFormulation) {
  // 15 joints: above the size up to which the two are compared, so coriolis_matrix derives
  // the recursive one only; it is the Christoffel matrix still.
  const Model model = mixed_chain("standard", 3);
  expect_same_coriolis(model, Formulation::chosen);
  const Chain chain = build_chain(model);
  const auto flops = [&](Formulation f) {
    return operation_count(coriolis_program(chain, f), chain.in.q).flops();
  };
  EXPECT_EQ(flops(Formulation::chosen), flops(Formulation::recursive));
  // O(n^2) as M is: 3.3 times M's operations here, where the O(n^3) form from dM/dq is 6.5
  // times (and the ratio grows with n, docs/benchmarks.md, Scaling).
  Policy policy = Policy::cse_trig();
  Derivation d(chain, policy);
  const int M = operation_count(policy.program(mass_matrix(d)), chain.in.q).flops();
  EXPECT_LE(flops(Formulation::chosen), 4 * M);
  EXPECT_GT(flops(Formulation::from_mass_matrix), 4 * M);
}

TEST(Coriolis, TheBundledArmsTakeTheSmallerFormulation) {
  for (const std::string& name : test::bundled_model_names()) {
    const Chain chain = build_chain(load_model(test::robot_path(name)));
    const auto flops = [&](Formulation f) {
      return operation_count(coriolis_program(chain, f), chain.in.q).flops();
    };
    EXPECT_EQ(flops(Formulation::chosen),
              std::min(flops(Formulation::recursive), flops(Formulation::from_mass_matrix)))
        << name;
  }
}

}  // namespace
}  // namespace dhgen
