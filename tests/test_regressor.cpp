// The identification model (docs/methods.md §8): every backend's regressor against its own and
// the reference's torques (tau = Y pi, pi from the model file), the three backends against each
// other, the base parameters against the counts derived by hand, and Y_b pi_b = tau.
#include <gtest/gtest.h>

#include <cctype>

#include "backends.hpp"
#include "base_parameters.hpp"
#include "kernels/kdl_backend.hpp"
#include "kernels/numeric_reference.hpp"
#include "planar2r/planar2r.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

constexpr int kStates = 100;

BaseParameters base_of(const Kernels& k) {
  return find_base_parameters(
      [&](const double* q, const double* qd, const double* qdd, double* Y) {
        k.regressor(q, qd, qdd, Y);
      },
      k.dof());
}

class Regressor : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model = load_model(test::robot_path(GetParam()));
    reference = std::make_unique<NumericReference>(model);
    backends.push_back(make_kernels(model, "generated"));
    backends.push_back(make_kernels(model, "numeric"));
    backends.push_back(make_kernels(model, "kdl"));
  }
  Model model;
  std::unique_ptr<NumericReference> reference;
  std::vector<std::unique_ptr<Kernels>> backends;
};

// tau = Y pi to 1e-12 relative, with pi from the model file (NumericReference::
// standard_parameters moves each link's inertia into its joint frame) and tau from RNE.
TEST_P(Regressor, TimesTheStandardParametersIsTheTorque) {
  const Eigen::VectorXd pi = reference->standard_parameters();
  const int n = reference->dof();
  ASSERT_EQ(pi.size(), 10 * n);
  test::RandomStates rs(11);
  double worst = 0;
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    // The regressor holds the links; the motors (rotor inertia, friction) come on top.
    const Eigen::VectorXd motors = motor_torque(reference->model(), qd, qdd);
    const Eigen::VectorXd tau = reference->tau(q, qd, qdd) - motors;
    for (const auto& k : backends) {
      SCOPED_TRACE(k->backend() + " state " + std::to_string(s));
      const Eigen::VectorXd Ypi = k->Y(q, qd, qdd) * pi;
      worst = std::max(worst, test::relative_error(Ypi, tau));
      EXPECT_MATRIX_NEAR(Ypi, tau, 1e-12);
      EXPECT_MATRIX_NEAR(Ypi, k->tau(q, qd, qdd) - motors, 1e-12);
    }
    if (HasFailure()) return;
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST_P(Regressor, BackendsAgree) {
  const int n = reference->dof();
  test::RandomStates rs(12);
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    SCOPED_TRACE("state " + std::to_string(s));
    const Eigen::MatrixXd Y = backends[0]->Y(q, qd, qdd);
    EXPECT_MATRIX_NEAR(Y, backends[1]->Y(q, qd, qdd), 1e-11);
    EXPECT_MATRIX_NEAR(Y, backends[2]->Y(q, qd, qdd), 1e-11);
    if (HasFailure()) return;
  }
}

// The generator's base parameters (found on its own GiNaC program at generation time) are those
// the numeric reference and KDL find on theirs; Y_b is those columns of Y, and with
// pi_b = K pi, Y_b pi_b = tau.
TEST_P(Regressor, BaseRegressorTimesBaseParametersIsTheTorque) {
  const std::vector<int>& columns = backends[0]->base_columns();
  EXPECT_EQ(backends[1]->base_columns(), columns);
  EXPECT_EQ(backends[2]->base_columns(), columns);
  const BaseParameters base = base_of(*backends[1]);
  ASSERT_EQ(base.columns, columns);
  EXPECT_EQ(base.rank, base.count());
  // K restricted to the kept columns is the identity.
  for (int i = 0; i < base.count(); ++i)
    for (int j = 0; j < base.count(); ++j) EXPECT_EQ(base.map(i, columns[j]), i == j ? 1 : 0);
  const Eigen::VectorXd pi_b = base.map * reference->standard_parameters();
  const int n = reference->dof();
  test::RandomStates rs(13);
  for (int s = 0; s < kStates; ++s) {
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    const Eigen::VectorXd tau =
        reference->tau(q, qd, qdd) - motor_torque(reference->model(), qd, qdd);
    for (const auto& k : backends) {
      SCOPED_TRACE(k->backend() + " state " + std::to_string(s));
      const Eigen::MatrixXd Y = k->Y(q, qd, qdd), Yb = k->Yb(q, qd, qdd);
      ASSERT_EQ(Yb.cols(), base.count());
      for (int i = 0; i < base.count(); ++i) EXPECT_EQ(Yb.col(i), Y.col(columns[i]));
      EXPECT_MATRIX_NEAR(Yb * pi_b, tau, 1e-11);
    }
    if (HasFailure()) return;
  }
}

INSTANTIATE_TEST_SUITE_P(Bundled, Regressor, ::testing::ValuesIn(test::bundled_model_names()),
                         [](const auto& info) { return info.param; });

std::vector<std::string> base_names(const std::string& robot) {
  const auto k = make_kernels(load_model(test::robot_path(robot)), "numeric");
  const std::vector<std::string> names = standard_parameter_names(k->dof());
  std::vector<std::string> out;
  for (int c : k->base_columns()) out.push_back(names[c]);
  return out;
}

// The planar 2R in its vertical plane (docs/methods.md §8): only m, mx, my and Izz of each body
// enter; m1 acts at the fixed joint 1, and m2 acts at the elbow, a point of link 1 at (l1, 0) of
// joint frame 1, where it adds l1^2 m2 to Izz1 and l1 m2 to mx1. So 3 n = 6 base parameters
// (Khalil & Dombre, Modeling, Identification and Control of Robots, 2002, ch. 10: three per link
// of a planar arm), with K's m2 column (l1^2, l1) = (0.0625, 0.25).
TEST(BaseParameters, Planar2rHasSixGroupedAsDerived) {
  EXPECT_EQ(base_names("planar2r"),
            (std::vector<std::string>{"mx1", "my1", "Izz1", "mx2", "my2", "Izz2"}));
  const Model model = load_model(test::robot_path("planar2r"));
  const NumericReference reference(model);
  const BaseParameters base = base_of(reference);
  const Eigen::VectorXd pi = reference.standard_parameters();
  // Uniform rods (docs/methods.md §2): m = 1, l = 0.25, COM at l/2 on joint frame k's x axis.
  Eigen::VectorXd link(10);
  link << 1, 0.125, 0, 0, 0, 0, 0, 1.0 / 48, 0, 1.0 / 48;  // Iyy = Izz = m l^2 / 3
  EXPECT_MATRIX_NEAR(pi.head(10), link, 1e-15);
  EXPECT_MATRIX_NEAR(pi.tail(10), link, 1e-15);
  const int m2 = 10, mx1 = 1, Izz1 = 9;
  EXPECT_NEAR(base.map(0, m2), 0.25, 1e-12);   // row of mx1
  EXPECT_NEAR(base.map(2, m2), 0.0625, 1e-12); // row of Izz1
  EXPECT_EQ(base.columns[0], mx1);
  EXPECT_EQ(base.columns[2], Izz1);
  Eigen::VectorXd expected(6);
  expected << 0.125 + 0.25, 0, 1.0 / 48 + 0.0625, 0.125, 0, 1.0 / 48;
  EXPECT_MATRIX_NEAR(base.map * pi, expected, 1e-12);
  // The generated header holds the same map (emitted by the generator from its own program).
  namespace g = generated::planar2r;
  ASSERT_EQ(g::base_parameter_count, 6);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(6, 20);
  for (const g::BaseTerm& t : g::base_map) K(t.base, t.standard) = t.coefficient;
  EXPECT_MATRIX_NEAR(K, base.map, 1e-12);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(g::base_columns[i], base.columns[i]);
}

// PUMA 560, six joints as bundled: joint 1 is vertical (row 1's alpha = pi/2 leaves z0 along
// gravity), joints 2 and 3 parallel, 4-6 a wrist. Khalil's rules: every revolute joint j groups
// YY_j, MZ_j and M_j into the others (7 of 10 left per body), and body 1, turning about a fixed
// axis along gravity, keeps only ZZR1 of its 7: 7 n - 6 = 36, the value published for the
// 6-joint PUMA without friction and rotor inertia (Gautier & Khalil, "Direct calculation of
// minimum set of inertial parameters of serial robots", IEEE T-RA 6(3), 1990).
TEST(BaseParameters, Puma560HasThirtySix) {
  const std::vector<std::string> names = base_names("puma560");
  EXPECT_EQ(names.size(), 36u);
  // Of body 1 only Izz1 is left.
  EXPECT_EQ(names.front(), "Izz1");
  EXPECT_NE(names[1].back(), '1');
  // Masses are grouped into the bodies before them: none leads a base parameter.
  for (const std::string& name : names) EXPECT_FALSE(name[0] == 'm' && std::isdigit(name[1])) << name;
}

// The thesis's PUMA: three joints like the PUMA 560's first three: 7 * 3 - 6 = 15.
TEST(BaseParameters, Puma3HasFifteen) { EXPECT_EQ(base_names("puma3").size(), 15u); }

TEST(BaseParameters, ANearCopyIsDependentForTheSelectionAndTheRank) {
  // A regressor whose two columns differ by 1e-9 relative: independent for the pivoted QR at
  // its default threshold but not for the selection.
  const auto ambiguous = [](const double* q, const double*, const double*, double* Y) {
    for (int c = 0; c < 10; ++c) Y[c] = c == 1 ? q[0] * (1 + 1e-9 * q[0]) : c == 0 ? q[0] : 0;
  };
  const BaseParameters base = find_base_parameters(ambiguous, 1);
  EXPECT_EQ(base.count(), 1);  // the near-copy counts as dependent, consistently with the rank
  EXPECT_EQ(base.rank, 1);
}

}  // namespace
}  // namespace dhgen
