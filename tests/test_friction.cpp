// Motors, gears and friction (docs/methods.md §4, Actuation and friction): the loader's fields
// (its checks are in test_model.cpp, RejectedInput.ActuationBounds), the rotor inertia and friction of the generated kernels against hand-computed values
// and the numeric reference, KDL's joint inertia, and the energy balance with friction (§7).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "analysis/energy.hpp"
#include "analysis/trajectory.hpp"
#include "backends.hpp"
#include "kernels/kdl_backend.hpp"
#include "kernels/numeric_reference.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

// The planar 2R of docs/methods.md §2 (1 kg rods of 0.25 m) with a motor on each joint.
// Joint 1: G = -10 (a negative ratio, as PUMA joints 1 and 3), Jm = 0.002, B = 0.001,
// Tc = [0.2, -0.1]; joint 2: G = 5, Jm = 0.004, B = 0.003, Tc = [0.05, -0.05].
const std::string actuated_2r = R"(name: actuated2r
gravity: [0, -9.81, 0]
task: [x, y]
COULOMB
links:
  - joint: revolute
    a: 0.25
    alpha: 0
    d: 0
    theta: 0
    mass: 1
    com: [-0.125, 0, 0]
    inertia: [0, 0.25^2/12, 0.25^2/12]
    Jm: 0.002
    G: -10
    B: 0.001
    Tc: [0.2, -0.1]
  - joint: revolute
    a: 0.25
    alpha: 0
    d: 0
    theta: 0
    mass: 1
    com: [-0.125, 0, 0]
    inertia: [0, 0.25^2/12, 0.25^2/12]
    Jm: 0.004
    G: 5
    B: 0.003
    Tc: [0.05, -0.05]
)";

std::string with_coulomb(const std::string& lines) {
  std::string text = actuated_2r;
  return text.replace(text.find("COULOMB\n"), 8, lines);
}

Model actuated(const std::string& coulomb_lines = "") {
  return load_model_text(with_coulomb(coulomb_lines), "actuated2r.yaml");
}

/// Hand-computed friction of the model above, Corke's form with the sign of qd.
Eigen::Vector2d hand_friction(const Eigen::Vector2d& qd) {
  const auto level = [](double v, double plus, double minus) {
    return v > 0 ? plus : v < 0 ? minus : 0.0;
  };
  return {100 * 0.001 * qd[0] + 10 * level(qd[0], 0.2, -0.1),
          25 * 0.003 * qd[1] + 5 * level(qd[1], 0.05, -0.05)};
}

TEST(Actuation, LoaderReadsTheFields) {
  const Model m = actuated();
  const NumericModel n = evaluate_model(m);
  EXPECT_EQ(n.coulomb, Coulomb::sign);
  EXPECT_DOUBLE_EQ(n.links[0].G, -10);
  EXPECT_DOUBLE_EQ(n.links[0].Jm, 0.002);
  EXPECT_DOUBLE_EQ(n.links[1].B, 0.003);
  EXPECT_DOUBLE_EQ(n.links[0].Tc[0], 0.2);
  EXPECT_DOUBLE_EQ(n.links[0].Tc[1], -0.1);
  const NumericModel smooth = evaluate_model(actuated("coulomb: tanh\ncoulomb_velocity: 0.01\n"));
  EXPECT_EQ(smooth.coulomb, Coulomb::tanh);
  EXPECT_DOUBLE_EQ(smooth.coulomb_velocity, 0.01);
  // Without the fields a joint is rigid and frictionless.
  const NumericModel rigid = evaluate_model(load_model(test::robot_path("planar2r")));
  EXPECT_DOUBLE_EQ(rigid.links[0].G, 1);
  EXPECT_DOUBLE_EQ(rigid.links[0].Jm, 0);
}

TEST(Actuation, RotorInertiaAndFrictionMatchHandValues) {
  const Model model = actuated();
  const auto generated = make_kernels(model, "generated");
  const auto numeric = make_kernels(model, "numeric");
  test::RandomStates rs(11);
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = rs.vector(2), qd = rs.vector(2, 2.0), qdd = rs.vector(2, 5.0);
    SCOPED_TRACE("state " + std::to_string(s));
    const test::Planar2RClosedForm cf = test::planar2r_closed_form(q, qd);
    Eigen::Matrix2d rotor = Eigen::Vector2d(100 * 0.002, 25 * 0.004).asDiagonal();
    const Eigen::Vector2d f = hand_friction(qd);
    for (const Kernels* k : {generated.get(), numeric.get()}) {
      SCOPED_TRACE(k->backend());
      EXPECT_MATRIX_NEAR(k->M(q), cf.M + rotor, 1e-12);
      EXPECT_MATRIX_NEAR(k->C(q, qd), cf.C, 1e-12);  // G^2 Jm is constant: C unchanged
      EXPECT_MATRIX_NEAR(k->g(q), cf.g, 1e-12);
      EXPECT_MATRIX_NEAR(k->tau_f(q, qd), f, 1e-12);
      EXPECT_MATRIX_NEAR(k->tau(q, qd, qdd), (cf.M + rotor) * qdd + cf.Cqd + cf.g + f, 1e-12);
      EXPECT_NEAR(k->T(q, qd), 0.5 * qd.dot((cf.M + rotor) * qd), 1e-12);
    }
  }
  // At rest the sign's Coulomb term is 0, as in the toolbox; a joint at rest has only viscous
  // friction of the other (zero here).
  const Eigen::Vector2d q(0.3, 0.7), rest(0, 0), half(0, -0.5);
  EXPECT_MATRIX_NEAR(generated->tau_f(q, rest), Eigen::Vector2d::Zero(), 0);
  EXPECT_MATRIX_NEAR(generated->tau_f(q, half), Eigen::Vector2d(0, 25 * 0.003 * -0.5 - 0.25), 1e-14);
}

TEST(Actuation, SmoothCoulombBlendsTheLevels) {
  const Model model = actuated("coulomb: tanh\ncoulomb_velocity: 0.01\n");
  const auto generated = make_kernels(model, "generated");
  const auto numeric = make_kernels(model, "numeric");
  const Eigen::Vector2d q(0.3, 0.7);
  // 0 at rest, continuous through it.
  EXPECT_MATRIX_NEAR(generated->tau_f(q, Eigen::Vector2d::Zero()), Eigen::Vector2d::Zero(), 0);
  const Eigen::Vector2d tiny(1e-9, -1e-9);
  EXPECT_LT(generated->tau_f(q, tiny).cwiseAbs().maxCoeff(), 1e-6);
  // Far from rest (|qd| = 100 v) the sign's values.
  for (const Eigen::Vector2d& qd : {Eigen::Vector2d(1, -1), Eigen::Vector2d(-1, 1)})
    EXPECT_MATRIX_NEAR(generated->tau_f(q, qd), hand_friction(qd), 1e-12);
  // At qd = v: s = tanh(1), Tc = Tc_d s + Tc_o s^2 with Tc_d = 0.15, Tc_o = 0.05 (joint 1).
  const double s = std::tanh(1.0);
  EXPECT_NEAR(generated->tau_f(q, Eigen::Vector2d(0.01, 0))[0],
              100 * 0.001 * 0.01 + 10 * (0.15 * s + 0.05 * s * s), 1e-14);
  test::RandomStates rs(5);
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd qd = rs.vector(2, 0.05);
    EXPECT_MATRIX_NEAR(generated->tau_f(q, qd), numeric->tau_f(q, qd), 1e-12);
    EXPECT_GE(generated->tau_f(q, qd).dot(qd), 0.0);  // never supplies energy
  }
}

TEST(Actuation, Puma560CarriesCorkesValues) {
  const NumericModel puma = evaluate_model(load_model(test::robot_path("puma560")));
  // mdl_puma560.m (Corke & Armstrong-Helouvry 1994), transcribed independently of the file.
  const double G[] = {-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686};
  const double Jm[] = {200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6};
  for (int j = 0; j < 6; ++j) {
    EXPECT_DOUBLE_EQ(puma.links[j].G, G[j]);
    EXPECT_DOUBLE_EQ(puma.links[j].Jm, Jm[j]);
  }
  EXPECT_DOUBLE_EQ(puma.links[0].Tc[0], 0.395);
  EXPECT_DOUBLE_EQ(puma.links[0].Tc[1], -0.435);
  // Joint 1's rotor inertia G^2 Jm = 0.784 kg m^2 and friction at qd1 = 1 rad/s,
  // G^2 B + |G| Tc+ = 3920.15 * 1.48e-3 + 62.6111 * 0.395 = 30.5337 N m.
  const auto k = make_kernels(load_model(test::robot_path("puma560")), "generated");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(6);
  qd[0] = 1;
  EXPECT_NEAR(k->tau_f(q, qd)[0], 62.6111 * 62.6111 * 1.48e-3 + 62.6111 * 0.395, 1e-12);
  // M minus the same arm without motors is diag(G^2 Jm).
  NumericModel rigid = puma;
  for (NumericLink& link : rigid.links) link.Jm = 0;
  const Eigen::MatrixXd rotors = k->M(q) - NumericReference(rigid).M(q);
  Eigen::VectorXd expected(6);
  for (int j = 0; j < 6; ++j) expected[j] = G[j] * G[j] * Jm[j];
  EXPECT_MATRIX_NEAR(rotors, Eigen::MatrixXd(expected.asDiagonal()), 1e-12);
  EXPECT_NEAR(expected[0], 0.784, 1e-4);
}

TEST(Actuation, KdlJointInertiaIsTheRotor) {
  const Model model = actuated();
  const auto numeric = make_kernels(model, "numeric");
  const auto kdl = make_kernels(model, "kdl");
  test::RandomStates rs(3);
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = rs.vector(2), qd = rs.vector(2, 2.0), qdd = rs.vector(2, 5.0);
    EXPECT_MATRIX_NEAR(kdl->M(q), numeric->M(q), 1e-12);
    EXPECT_MATRIX_NEAR(kdl->tau(q, qd, qdd), numeric->tau(q, qd, qdd), 1e-12);
    EXPECT_NEAR(kdl->T(q, qd), numeric->T(q, qd), 1e-12);
  }
}

TEST(Actuation, EnergyBalanceCountsTheFrictionLoss) {
  for (const std::string coulomb : {"", "coulomb: tanh\ncoulomb_velocity: 0.05\n"}) {
    SCOPED_TRACE(coulomb);
    const Model model = actuated(coulomb);
    const auto kernels = make_kernels(model, "generated");
    Motion motion;
    motion.path.from = Eigen::Vector2d(0.35, 0.05);
    motion.path.to = Eigen::Vector2d(0.15, 0.3);
    motion.duration = 1;
    motion.samples = 2000;
    TrajectoryOptions options;
    options.branch = "elbow-down";
    const Trajectory tr = trajectory(model, *kernels, motion, options);
    for (int i = 0; i <= tr.samples(); i += 250) {
      const Eigen::VectorXd q = tr.q.col(i), qd = tr.qd.col(i), qdd = tr.qdd.col(i);
      EXPECT_MATRIX_NEAR(tr.tau_friction.col(i), kernels->tau_f(q, qd), 1e-14);
      EXPECT_MATRIX_NEAR(tr.tau_inertial.col(i), kernels->M(q) * qdd + kernels->C(q, qd) * qd,
                         1e-10);
    }
    EnergyOptions signed_power;
    signed_power.power = PowerModel::signed_power;
    const EnergyReport e = energy(tr, signed_power);
    // Friction dissipates a good part of the work here (tens of percent of E_signed).
    EXPECT_GT(e.friction_loss, 0.1 * std::abs(e.E_signed));
    EXPECT_NEAR(e.friction_loss, e.friction_loss_joint.sum(), 1e-12);
    // Work-energy balance with the loss; the sign's Coulomb term jumps where a joint reverses,
    // which Simpson's rule resolves to about h times the jump.
    const double jump = 10 * 0.3 + 5 * 0.1, h = tr.step();
    EXPECT_NEAR(e.energy_balance_residual, 0, coulomb.empty() ? 2 * h * jump : 1e-6);
    EXPECT_GT(std::abs(e.E_signed - e.delta_T - e.delta_V), 100 * std::abs(e.energy_balance_residual));
  }
}

}  // namespace
}  // namespace dhgen
