// The generated kernels against the numeric reference (an independent evaluation of the
// same model: DH products, CRBA, RNEA, exact dM/dq), and against identities they must meet.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "backends.hpp"
#include "kernels/bundled.hpp"
#include "kernels/kdl_backend.hpp"
#include "kernels/numeric_reference.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

constexpr int kStates = 200;
constexpr double kTol = 1e-10;

class Generated : public test::GeneratedAndNumeric {};

TEST_P(Generated, MatchesNumericReferenceAtRandomStates) {
  test::RandomStates rs(2024);
  const int n = generated->dof();
  ASSERT_EQ(n, numeric->dof());
  ASSERT_EQ(generated->task_rows(), numeric->task_rows());
  ASSERT_EQ(generated->frame_count(), numeric->frame_count());
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    SCOPED_TRACE("state " + std::to_string(s));
    Eigen::VectorXd fg(12 * generated->frame_count()), fn(12 * numeric->frame_count());
    generated->frames(q.data(), fg.data());
    numeric->frames(q.data(), fn.data());
    EXPECT_MATRIX_NEAR(fg, fn, kTol);
    EXPECT_MATRIX_NEAR(generated->position(q), numeric->position(q), kTol);
    EXPECT_MATRIX_NEAR(generated->orientation(q), numeric->orientation(q), kTol);
    EXPECT_MATRIX_NEAR(generated->J(q), numeric->J(q), kTol);
    EXPECT_MATRIX_NEAR(generated->Jgeo(q), numeric->Jgeo(q), kTol);
    EXPECT_MATRIX_NEAR(generated->Jdot(q, qd), numeric->Jdot(q, qd), kTol);
    EXPECT_MATRIX_NEAR(generated->M(q), numeric->M(q), kTol);
    EXPECT_MATRIX_NEAR(generated->C(q, qd), numeric->C(q, qd), kTol);
    EXPECT_MATRIX_NEAR(generated->g(q), numeric->g(q), kTol);
    EXPECT_MATRIX_NEAR(generated->tau(q, qd, qdd), numeric->tau(q, qd, qdd), kTol);
    EXPECT_MATRIX_NEAR(generated->tau_f(q, qd), numeric->tau_f(q, qd), kTol);
    EXPECT_NEAR(generated->T(q, qd), numeric->T(q, qd),
                kTol * std::max(1.0, std::abs(numeric->T(q, qd))));
    EXPECT_NEAR(generated->V(q), numeric->V(q), kTol * std::max(1.0, std::abs(numeric->V(q))));
    if (HasFailure()) return;
  }
}

TEST_P(Generated, DynamicsIdentities) {
  test::RandomStates rs(7);
  const int n = generated->dof();
  const double h = 1e-6;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    SCOPED_TRACE("state " + std::to_string(s));
    const Eigen::MatrixXd M = generated->M(q), C = generated->C(q, qd);
    // tau = M qdd + C qd + g + tau_f (Newton-Euler against the Lagrangian terms; M holds the
    // rotor inertias, tau_f the motors' friction, docs/methods.md §4).
    EXPECT_MATRIX_NEAR(generated->tau(q, qd, qdd),
                       M * qdd + C * qd + generated->g(q) + generated->tau_f(q, qd), 1e-10);
    // Friction dissipates: tau_f . qd >= 0.
    EXPECT_GE(generated->tau_f(q, qd).dot(qd), 0.0);
    // M symmetric positive definite.
    EXPECT_MATRIX_NEAR(M, M.transpose(), 1e-14);
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(M).info(), Eigen::Success);
    // Mdot - 2C skew-symmetric, Mdot by central differences along qd.
    const Eigen::MatrixXd Mdot = (generated->M(q + h * qd) - generated->M(q - h * qd)) / (2 * h);
    const Eigen::MatrixXd S = Mdot - 2 * C;
    EXPECT_MATRIX_NEAR(S, -S.transpose(), 1e-6);
    // T = 1/2 qd^T M qd.
    EXPECT_NEAR(generated->T(q, qd), 0.5 * qd.dot(M * qd), 1e-10 * (1 + generated->T(q, qd)));
    // g = dV/dq and J = dfk/dq by central differences.
    Eigen::VectorXd dV(n);
    Eigen::MatrixXd dfk(3, n);
    for (int i = 0; i < n; ++i) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, i) * h;
      dV[i] = (generated->V(q + e) - generated->V(q - e)) / (2 * h);
      dfk.col(i) = (generated->position(q + e) - generated->position(q - e)) / (2 * h);
    }
    EXPECT_MATRIX_NEAR(dV, generated->g(q), 1e-6);
    EXPECT_MATRIX_NEAR(dfk, generated->Jgeo(q).topRows(3), 1e-6);
    // Jdot by central differences of J along qd.
    const Eigen::MatrixXd dJ = (generated->J(q + h * qd) - generated->J(q - h * qd)) / (2 * h);
    EXPECT_MATRIX_NEAR(dJ, generated->Jdot(q, qd), 1e-6);
    if (HasFailure()) return;
  }
}

// KDL is an independent library: every bundled arm against its solvers (Jacobian, JntToMass,
// JntToCoriolis, JntToGravity, RNE). Modified-DH rows become KDL joints about an axis of
// the previous frame (kdl_backend.cpp).
TEST_P(Generated, MatchesKdl) {
  const KdlKernels kdl(evaluate_model(model));
  test::RandomStates rs(99);
  const int n = generated->dof();
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    SCOPED_TRACE("state " + std::to_string(s));
    EXPECT_MATRIX_NEAR(generated->Jgeo(q), kdl.Jgeo(q), 1e-9);
    EXPECT_MATRIX_NEAR(generated->Jdot(q, qd), kdl.Jdot(q, qd), 1e-9);
    EXPECT_MATRIX_NEAR(generated->M(q), kdl.M(q), 1e-9);
    Eigen::VectorXd c(n);
    kdl.coriolis_vector(q.data(), qd.data(), c.data());
    EXPECT_MATRIX_NEAR(generated->C(q, qd) * qd, c, 1e-9);
    EXPECT_MATRIX_NEAR(generated->g(q), kdl.g(q), 1e-9);
    EXPECT_MATRIX_NEAR(generated->tau(q, qd, qdd), kdl.tau(q, qd, qdd), 1e-9);
    if (HasFailure()) return;
  }
}

/// max |a - b| over max |b|: the relative error of a vector of torques.
double relative_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / std::max(1e-300, b.lpNorm<Eigen::Infinity>());
}

/// tau from `generated` against the numeric reference's spatial Newton-Euler and KDL's RNE,
/// both on the standard parameters, at random states (friction and rotors included).
void expect_standard_torques(const Model& model, const Kernels& generated, unsigned seed) {
  const auto numeric = make_kernels(model, "numeric");
  const KdlKernels kdl(evaluate_model(model));
  test::RandomStates rs(seed);
  const int n = generated.dof();
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    SCOPED_TRACE("state " + std::to_string(s));
    const Eigen::VectorXd tau = generated.tau(q, qd, qdd);
    EXPECT_LE(relative_error(tau, numeric->tau(q, qd, qdd)), 1e-12);
    EXPECT_LE(relative_error(tau, kdl.tau(q, qd, qdd)), 1e-12);
    if (::testing::Test::HasFailure()) return;
  }
}

// The generated tau runs Newton-Euler on the grouped inertial parameters (docs/methods.md
// §8), many of them zero: the torques of the standard ones to rounding.
TEST_P(Generated, TorqueOnGroupedParametersIsTheStandardOne) {
  expect_standard_torques(model, *generated, 314);
}

// The grouped values are computed from the named parameters the kernel is given, not folded
// at the file's: the planar 2R with other lengths and masses still gives the standard torques.
TEST(GeneratedPlanar2R, GroupedParametersFollowTheParams) {
  const Model model = with_parameters(load_model(test::robot_path("planar2r")),
                                      {{"l1", 0.4}, {"l2", 0.3}, {"m1", 2.5}, {"m2", 0.7}});
  expect_standard_torques(model, *make_kernels(model, "generated"), 315);
}

// The entry points from sines and cosines (kernel_abi.h): every kernel of the table gives the
// plain kernel's values to rounding; it reads sin_q and cos_q, not q, for the revolute joints
// (given those of q' = q + 0.3 there it gives the plain kernel's values at q'); the numeric
// backend's fallback is the plain kernel itself.
TEST_P(Generated, SincosEntryPointsAgreeWithThePlainOnes) {
  test::RandomStates rs(77);
  const int n = generated->dof(), m = generated->task_rows(), L = generated->frame_count();
  std::vector<bool> revolute;
  for (const Link& link : model.links)
    if (link.joint != JointType::fixed) revolute.push_back(link.joint == JointType::revolute);
  ASSERT_EQ(static_cast<int>(revolute.size()), n);
  for (int s = 0; s < 20; ++s) {
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    Eigen::VectorXd shifted = q;
    for (int i = 0; i < n; ++i) shifted[i] += revolute[i] ? 0.3 : 0.0;
    const Eigen::VectorXd sin_q = q.array().sin(), cos_q = q.array().cos();
    const Eigen::VectorXd sin_s = shifted.array().sin(), cos_s = shifted.array().cos();
    for (std::size_t k = 0; k < kernel_table().size(); ++k) {
      SCOPED_TRACE(std::string(kernel_table()[k].name) + ", state " + std::to_string(s));
      const int size = kernel_table()[k].size(n, m, L, static_cast<int>(generated->base_columns().size()));
      Eigen::VectorXd plain(size), from_sincos(size), at_shifted(size), from_shifted(size);
      generated->call(k, q.data(), qd.data(), qdd.data(), plain.data());
      generated->call_sincos(k, q.data(), sin_q.data(), cos_q.data(), qd.data(), qdd.data(),
                             from_sincos.data());
      const double scale = std::max(1.0, plain.lpNorm<Eigen::Infinity>());
      EXPECT_MATRIX_NEAR(from_sincos, plain, 1e-14 * scale);
      generated->call(k, shifted.data(), qd.data(), qdd.data(), at_shifted.data());
      generated->call_sincos(k, q.data(), sin_s.data(), cos_s.data(), qd.data(), qdd.data(),
                             from_shifted.data());
      // manipulability_gradient solves with J J^T: its rounding grows with cond(J)^2.
      double conditioning = 1;
      if (std::string(kernel_table()[k].name) == "manipulability_gradient") {
        const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(generated->J(shifted)).singularValues();
        conditioning = std::max(1.0, std::pow(sv[0] / sv[sv.size() - 1], 2) / 100);
      }
      EXPECT_MATRIX_NEAR(from_shifted, at_shifted,
                         1e-14 * conditioning * std::max(1.0, at_shifted.lpNorm<Eigen::Infinity>()));
      numeric->call(k, q.data(), qd.data(), qdd.data(), plain.data());
      numeric->call_sincos(k, q.data(), sin_s.data(), cos_s.data(), qd.data(), qdd.data(),
                           from_sincos.data());
      EXPECT_MATRIX_NEAR(from_sincos, plain, 0.0);
    }
    if (HasFailure()) return;
  }
}

INSTANTIATE_TEST_SUITE_P(Bundled, Generated, ::testing::ValuesIn(test::bundled_model_names()),
                         [](const auto& info) { return info.param; });

// docs/methods.md §2: the planar 2R's closed form.
TEST(GeneratedPlanar2R, ClosedForm) {
  const auto k = make_kernels(load_model(test::robot_path("planar2r")), "generated");
  test::RandomStates rs(5);
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.vector(2), qd = rs.vector(2, 2.0);
    const test::Planar2RClosedForm f = test::planar2r_closed_form(q, qd);
    EXPECT_MATRIX_NEAR(k->M(q), f.M, 1e-12);
    EXPECT_MATRIX_NEAR(k->C(q, qd), f.C, 1e-12);
    EXPECT_MATRIX_NEAR(k->C(q, qd) * qd, f.Cqd, 1e-12);
    EXPECT_MATRIX_NEAR(k->g(q), f.g, 1e-12);
    EXPECT_MATRIX_NEAR(k->J(q), f.J, 1e-12);
    EXPECT_NEAR(k->V(q), f.V, 1e-12);
    EXPECT_NEAR(k->J(q).determinant(), 0.25 * 0.25 * std::sin(q[1]), 1e-15);
  }
}

// Published values for the PUMA 560 (Corke's toolbox, Armstrong-Khatib-Burdick parameters).
TEST(GeneratedPuma560, KnownValues) {
  const auto k = make_kernels(load_model(test::robot_path("puma560")), "generated");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  EXPECT_MATRIX_NEAR(k->position(q), Eigen::Vector3d(0.4521, -0.15005, 0.4318), 1e-12);
  Eigen::VectorXd g0(6), g1(6);
  g0 << 0, 37.4837, 0.2489, 0, 0, 0;
  g1 << 0, 31.6399, 6.0351, 0, 0.0283, 0;
  EXPECT_LT((k->g(q) - g0).cwiseAbs().maxCoeff(), 5e-5);
  q << 0, M_PI / 4, M_PI, 0, M_PI / 4, 0;
  EXPECT_LT((k->g(q) - g1).cwiseAbs().maxCoeff(), 5e-5);
}

// docs/methods.md §2: the thesis's PUMA (first three joints).
TEST(GeneratedPuma3, EndPointAndJacobianDeterminant) {
  const auto k = make_kernels(load_model(test::robot_path("puma3")), "generated");
  EXPECT_MATRIX_NEAR(k->position(Eigen::Vector3d::Zero()), Eigen::Vector3d(0.864, 0.14909, 0.68072),
                     1e-12);
  test::RandomStates rs(11);
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.vector(3);
    EXPECT_NEAR(std::abs(k->J(q).determinant()), std::abs(test::puma3_det_J(q)), 1e-12);
  }
}

}  // namespace
}  // namespace dhgen
