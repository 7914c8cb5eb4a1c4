// Forward dynamics, M^-1 and the derivatives of inverse dynamics (docs/methods.md §4): the
// generated kernels against M qdd = tau - C qd - g solved numerically (Eigen's LDL^T on the
// numeric reference's M, C and g), against KDL's ChainFdSolver_RNE, against tau itself and
// against central differences; a singular M is flagged, never a number.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "backends.hpp"
#include "kernels/kdl_backend.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

constexpr int kStates = 100;

class ForwardDynamics : public test::GeneratedAndNumeric {};

TEST_P(ForwardDynamics, SolvesTheEquationsOfMotion) {
  test::RandomStates rs(77);
  const int n = generated->dof();
  for (int s = 0; s < kStates; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), tau = rs.vector(n, 20.0);
    const Eigen::MatrixXd M = numeric->M(q);
    // The motors' friction tau_f (docs/methods.md §4) is part of tau; M holds their rotors.
    const Eigen::VectorXd expected =
        M.ldlt().solve(tau - numeric->C(q, qd) * qd - numeric->g(q) - numeric->tau_f(q, qd));
    const Eigen::VectorXd qdd = generated->acceleration(q, qd, tau);
    EXPECT_MATRIX_NEAR(qdd, expected, 1e-9);
    EXPECT_MATRIX_NEAR(numeric->acceleration(q, qd, tau), expected, 1e-9);
    // The inverse of inverse dynamics, with no solve in the check.
    EXPECT_MATRIX_NEAR(numeric->tau(q, qd, qdd), tau, 1e-9);
    const Eigen::MatrixXd Minv = generated->M_inverse(q);
    EXPECT_MATRIX_NEAR(Minv * M, Eigen::MatrixXd::Identity(n, n), 1e-9);
    EXPECT_MATRIX_NEAR(Minv, Minv.transpose(), 1e-12);
    EXPECT_MATRIX_NEAR(numeric->M_inverse(q), Minv, 1e-9);
    if (HasFailure()) return;
  }
}

TEST_P(ForwardDynamics, AgreesWithKdl) {
  if (!KdlKernels::can_represent(evaluate_model(model))) GTEST_SKIP() << "KDL cannot hold it";
  const auto kdl = make_kernels(model, "kdl");
  test::RandomStates rs(78);
  const int n = generated->dof();
  for (int s = 0; s < kStates; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), tau = rs.vector(n, 20.0);
    EXPECT_MATRIX_NEAR(kdl->acceleration(q, qd, tau), generated->acceleration(q, qd, tau), 1e-8);
    EXPECT_MATRIX_NEAR(kdl->M_inverse(q), generated->M_inverse(q), 1e-8);
    if (HasFailure()) return;
  }
  const auto& names = kernel_names();
  const auto row = std::find(names.begin(), names.end(), "inverse_dynamics_derivatives");
  ASSERT_NE(row, names.end());
  EXPECT_FALSE(kdl->provides(row - names.begin()));
  EXPECT_TRUE(
      kdl->provides(std::find(names.begin(), names.end(), "forward_dynamics") - names.begin()));
  double out[1];
  EXPECT_THROW(kdl->inverse_dynamics_derivatives(nullptr, nullptr, nullptr, out), std::logic_error);
}

/// dtau/dq and dtau/dqd against the numeric reference's dual numbers (exact to rounding: 1e-12
/// relative, whichever derivation the kernel took, docs/methods.md §4) and
/// against central differences of the generated tau (h = 1e-6: truncation ~1e-12 h^-0,
/// rounding ~1e-16/h, so 1e-6 relative is ample).
TEST_P(ForwardDynamics, DerivativesOfInverseDynamics) {
  test::RandomStates rs(79);
  const int n = generated->dof();
  const double h = 1e-6;
  for (int s = 0; s < 20; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    const Eigen::MatrixXd D = generated->tau_derivatives(q, qd, qdd);
    ASSERT_EQ(D.rows(), n);
    ASSERT_EQ(D.cols(), 2 * n);
    EXPECT_MATRIX_NEAR(D, numeric->tau_derivatives(q, qd, qdd), 1e-12);
    Eigen::MatrixXd central(n, 2 * n);
    for (int j = 0; j < n; ++j) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, j) * h;
      central.col(j) = (generated->tau(q + e, qd, qdd) - generated->tau(q - e, qd, qdd)) / (2 * h);
      central.col(n + j) =
          (generated->tau(q, qd + e, qdd) - generated->tau(q, qd - e, qdd)) / (2 * h);
    }
    EXPECT_MATRIX_NEAR(D, central, 1e-6);
    if (HasFailure()) return;
  }
}

INSTANTIATE_TEST_SUITE_P(Bundled, ForwardDynamics,
                         ::testing::Values("planar2r", "puma3", "puma560", "stanford", "panda"));

/// A link without mass (planar2r with m2 = 0: the elbow moves nothing) makes M singular at
/// every q: every backend flags it with NaN and the wrappers raise an error.
TEST(ForwardDynamicsSingular, ZeroMassChainIsReported) {
  const Model model = with_parameters(load_model(test::robot_path("planar2r")), {{"m2", 0.0}});
  const Eigen::VectorXd q = Eigen::Vector2d(0.3, 1.2), qd = Eigen::Vector2d(0.1, -0.2),
                        tau = Eigen::Vector2d(1.0, 0.5);
  for (const char* backend : {"generated", "numeric", "kdl"}) {
    SCOPED_TRACE(backend);
    const auto k = make_kernels(model, backend);
    Eigen::Vector2d qdd;
    k->forward_dynamics(q.data(), qd.data(), tau.data(), qdd.data());
    EXPECT_TRUE(qdd.array().isNaN().any()) << qdd.transpose();
    Eigen::Matrix2d Minv;
    k->mass_matrix_inverse(q.data(), Minv.data());
    EXPECT_TRUE(Minv.array().isNaN().any()) << Minv;
    try {
      k->acceleration(q, qd, tau);
      ADD_FAILURE() << "accepted";
    } catch (const std::domain_error& e) {
      EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
    }
    EXPECT_THROW(k->M_inverse(q), std::domain_error);
  }
  // With m2 back to 1e-3 kg the same arm is regular again.
  const auto light = make_kernels(
      with_parameters(load_model(test::robot_path("planar2r")), {{"m2", 1e-3}}), "generated");
  EXPECT_TRUE(light->acceleration(q, qd, tau).allFinite());
}

}  // namespace
}  // namespace dhgen
