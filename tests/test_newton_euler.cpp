// The customised Newton-Euler of the inverse_dynamics kernel (generator/newton_euler.cpp,
// grouped_chain; docs/methods.md §8) on arms built to reach its special cases: a last body
// symmetric about its axis (taken at angle 0), a full inertia whose Ixx and Izz agree after
// grouping (one term of its moment from the angular acceleration alone), named parameters in
// the quantities those choices test. Each program is evaluated as derived and held against
// the numeric reference's spatial Newton-Euler on the standard parameters.
#include <gtest/gtest.h>

#include <string>

#include "backends.hpp"
#include "chain.hpp"
#include "derive.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

const char* const kArm = R"(
name: rotor_tip
convention: standard
gravity: [0.3, -1.2, -9.81]
parameters: {tip_mass: 0.4, tip_offset: 0, tip_izz: 0.002}
links:
  - {joint: revolute, a: 0, alpha: pi/2, d: 0.3, theta: 0, mass: 2.0, com: [0, -0.1, 0.02],
     inertia: [0.05, 0.04, 0.03]}
  - {joint: revolute, a: 0.4, alpha: 0, d: 0.1, theta: 0.2, mass: 3.0, com: [-0.2, 0.01, 0.03],
     inertia: [0.02, 0.06, 0.05, 0.001, 0.002, -0.003]}
  - {joint: revolute, a: 0, alpha: 0, d: 0, theta: 0, mass: 1.0, com: [0, 0, 0],
     inertia: [0.02, 0.02, 0.03, 0.002, 0.001, 0.003]}
  - {joint: revolute, a: 0, alpha: 0, d: 0.15, theta: 0, mass: tip_mass, com: [TIP_X, 0, 0.05],
     inertia: [0.001, 0.001, tip_izz]}
)";

/// The largest relative difference between the derived tau program, evaluated, and the
/// numeric reference, over random states.
double worst_torque_error(const Model& model) {
  const Chain chain = build_chain(model);
  const KernelProgram tau = derive_kernel(chain, "inverse_dynamics");
  const auto numeric = make_kernels(model, "numeric");
  const int n = static_cast<int>(chain.bodies.size());
  test::RandomStates rs(41);
  double worst = 0;
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    SymbolValues values;
    for (std::size_t i = 0; i < chain.in.params.size(); ++i)
      values[chain.in.params[i]] = chain.in.param_values[i];
    for (int i = 0; i < n; ++i) {
      values[chain.in.q[i]] = q[i];
      values[chain.in.qd[i]] = qd[i];
      values[chain.in.qdd[i]] = qdd[i];
    }
    const std::vector<double> got = evaluate(tau.program, values);
    const Eigen::VectorXd want = numeric->tau(q, qd, qdd);
    double scale = 0, error = 0;
    for (int i = 0; i < n; ++i) {
      scale = std::max(scale, std::abs(want[i]));
      error = std::max(error, std::abs(got[i] - want[i]));
    }
    worst = std::max(worst, error / scale);
  }
  return worst;
}

/// The arm with the last body's centre of mass at x = `tip_x` (a number or a parameter).
Model arm(const std::string& tip_x,
          const std::vector<std::pair<std::string, double>>& parameters = {}) {
  std::string text = kArm;
  text.replace(text.find("TIP_X"), 5, tip_x);
  return with_parameters(load_model_text(text, "rotor_tip.yaml"), parameters);
}

// The last body is symmetric about its axis (its first moment is on the axis, Ixx = Iyy): the
// grouped chain takes its angle as 0, and the torques are those of the standard parameters.
TEST(NewtonEuler, SymmetricLastBodyIsTakenAtAngleZero) {
  const Model model = arm("0");
  const Chain grouped = grouped_chain(build_chain(model));
  EXPECT_TRUE(grouped.bodies.back().s.is_zero());
  EXPECT_TRUE((grouped.bodies.back().c - 1).is_zero());
  EXPECT_FALSE(grouped.bodies[2].s.is_zero());  // not the others
  EXPECT_LE(worst_torque_error(model), 1e-12);
  // Another mass and spin inertia: still symmetric, still the standard torques.
  EXPECT_LE(worst_torque_error(arm("0", {{"tip_mass", 1.3}, {"tip_izz", 0.0015}})), 1e-12);
}

// A named offset off the axis makes the last body unsymmetric for every value but 0: the
// angle stays, and the torques follow the offset's value.
TEST(NewtonEuler, LastBodyWithANamedOffsetKeepsItsAngle) {
  const Model model = arm("tip_offset");
  const Chain grouped = grouped_chain(build_chain(model));
  EXPECT_FALSE(grouped.bodies.back().s.is_zero());
  EXPECT_LE(worst_torque_error(model), 1e-12);
  EXPECT_LE(worst_torque_error(with_parameters(model, {{"tip_offset", 0.07}})), 1e-12);
}

// Body 3's inertia has all three products and, after grouping (Iyy moves to body 2 and
// leaves Ixx - Iyy), Ixx = Iyy = 0: the moment's z component takes 2 J_xx wd_z for
// U_yx J_xx - U_xy J_yy.
TEST(NewtonEuler, FullInertiaWithEqualMomentsAfterGrouping) {
  const Chain grouped = grouped_chain(build_chain(arm("0")));
  const Mat3& I = grouped.bodies[2].inertia.I;
  EXPECT_TRUE(I[0][0].is_zero());
  EXPECT_TRUE(I[1][1].is_zero());
  EXPECT_FALSE(I[2][2].is_zero());
  EXPECT_FALSE(I[0][1].is_zero());
  EXPECT_LE(worst_torque_error(arm("0")), 1e-12);
  EXPECT_LE(worst_torque_error(arm("0", {{"tip_mass", 0.9}})), 1e-12);
}

// The PUMA 560's wrist ends in a body symmetric about joint 6 (its torques, compiled, are
// checked against the numeric reference and KDL in test_generated).
TEST(NewtonEuler, Puma560TipIsTakenAtAngleZero) {
  const Chain grouped = grouped_chain(build_chain(load_model(test::robot_path("puma560"))));
  EXPECT_TRUE(grouped.bodies.back().s.is_zero());
  EXPECT_FALSE(grouped.bodies[4].s.is_zero());
}

}  // namespace
}  // namespace dhgen
