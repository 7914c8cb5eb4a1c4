// Tests of the numeric reference model (runtime/kernels/numeric_reference.hpp) on its own: every
// kernel against finite differences of another kernel, the identities of docs/methods.md §3–4, the
// planar 2R closed form of docs/methods.md §2, and standard vs modified DH on the same arm.
//
// Hand-built models run before the model loader exists; every bundled model file joins the
// same property tests once robots/*.yaml are there.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "kernels/numeric_reference.hpp"
#include "model.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using test::RandomStates;

constexpr int samples = 200;
constexpr double pi = 3.14159265358979323846;
constexpr double fd_tol = 1e-6;      // finite-difference comparisons
constexpr double exact_tol = 1e-10;  // identities that hold to rounding

NumericLink link(JointType joint, double a, double alpha, double d, double theta, double mass,
                 Eigen::Vector3d com, Eigen::Matrix3d inertia) {
  return {joint, a, alpha, d, theta, mass, com, inertia};
}

Eigen::Matrix3d inertia(double xx, double yy, double zz, double xy, double yz, double xz) {
  Eigen::Matrix3d I;
  I << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return I;
}

/// docs/methods.md §2: uniform rods a = 0.25, m = 1, gravity (0, -9.81, 0).
NumericModel planar2r() {
  const double a = 0.25, m = 1.0, I = m * a * a / 12;
  NumericModel model;
  model.name = "planar2r";
  model.convention = Convention::standard;
  model.gravity = {0, -9.81, 0};
  model.task = {0, 1};
  model.dof = 2;
  for (int i = 0; i < 2; ++i)
    model.links.push_back(
        link(JointType::revolute, a, 0, 0, 0, m, {-a / 2, 0, 0}, inertia(0, I, I, 0, 0, 0)));
  return model;
}

/// A spatial arm with a prismatic joint, a fixed tool row, off-axis COMs and non-diagonal
/// inertias, in standard DH.
NumericModel spatial_standard() {
  NumericModel model;
  model.name = "spatial_standard";
  model.convention = Convention::standard;
  model.gravity = {0.4, -0.7, -9.7};
  model.task = {0, 1, 2};
  model.dof = 3;
  model.links = {link(JointType::revolute, 0.12, pi / 2, 0.35, 0.1, 3.0, {0.02, -0.05, 0.03},
                      inertia(0.05, 0.04, 0.03, 0.004, 0.002, -0.003)),
                 link(JointType::prismatic, 0.08, -pi / 2, 0.2, 0.4, 2.0, {-0.03, 0.01, -0.1},
                      inertia(0.03, 0.025, 0.02, -0.002, 0.001, 0.003)),
                 link(JointType::revolute, 0.3, 0.7, -0.05, -0.3, 1.5, {-0.15, 0.02, 0.01},
                      inertia(0.004, 0.02, 0.021, 0.001, -0.0015, 0.0005)),
                 link(JointType::fixed, 0.05, pi / 2, 0.1, 0.6, 0.4, {0.01, 0.0, -0.02},
                      inertia(0.001, 0.0012, 0.0008, 0.0001, 0.0, -0.0002))};
  return model;
}

/// The same arm in modified DH. Standard rows T_i = [Rz Tz]_i [Tx Rx]_i regroup as modified
/// rows (a_{i-1}, alpha_{i-1}, d_i, theta_i) plus a fixed row (a_n, alpha_n, 0, 0); standard
/// frame i is modified frame i followed by Tx(a_i) Rx(alpha_i), so each body's COM and inertia
/// move by that transform. Every base-frame quantity must be unchanged.
NumericModel to_modified(const NumericModel& standard) {
  NumericModel model = standard;
  model.name += "_as_modified";
  model.convention = Convention::modified;
  model.links.clear();
  double a = 0, alpha = 0;
  for (const NumericLink& l : standard.links) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(l.alpha, Eigen::Vector3d::UnitX()).matrix();
    model.links.push_back(link(l.joint, a, alpha, l.d, l.theta, l.mass,
                               Eigen::Vector3d(l.a, 0, 0) + R * l.com,
                               R * l.inertia * R.transpose()));
    a = l.a;
    alpha = l.alpha;
  }
  model.links.push_back(
      link(JointType::fixed, a, alpha, 0, 0, 0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()));
  return model;
}

/// docs/methods.md §2, PUMA first three joints and the wrist-centre row. The COMs are assumed
/// (mid-link), as the thesis gives them only in a figure.
NumericModel puma3() {
  const double h = 0.6604, g = 0.14909, k = 0.432, f = 0.432, l = 0.02032;
  NumericModel model;
  model.name = "puma3";
  model.convention = Convention::standard;
  model.gravity = {0, 0, -9.81};
  model.task = {0, 1, 2};
  model.dof = 3;
  model.links = {link(JointType::revolute, 0, pi / 2, h, pi, 2.27, {0, -h / 2, 0},
                      inertia(0.00376, 0.0169, 0.00376, 0, 0, 0)),
                 link(JointType::revolute, k, 0, g, pi, 15.91, {-k / 2, 0, 0},
                      inertia(0.1237, 0.9897, 0.9897, 0, 0, 0)),
                 link(JointType::revolute, l, -pi / 2, 0, -pi / 2, 11.36, {0, 0, 0.1},
                      inertia(0.7067, 0.7067, 0.0074, 0, 0, 0)),
                 link(JointType::fixed, 0, pi / 2, f, 0, 0, {0, 0, 0}, Eigen::Matrix3d::Zero())};
  return model;
}

NumericModel model_named(const std::string& name) {
  if (name == "hand_planar2r") return planar2r();
  if (name == "hand_spatial_standard") return spatial_standard();
  if (name == "hand_spatial_modified") return to_modified(spatial_standard());
  if (name == "hand_puma3") return puma3();
  return evaluate_model(load_model(test::robot_path(name)));
}

/// Elementary homogeneous transforms, multiplied out as docs/methods.md §1 writes them.
Eigen::Matrix4d rot_x(double t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<3, 3>(0, 0) = Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).matrix();
  return T;
}
Eigen::Matrix4d rot_z(double t) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.block<3, 3>(0, 0) = Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()).matrix();
  return T;
}
Eigen::Matrix4d trans(int axis, double s) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T(axis, 3) = s;
  return T;
}

/// Base poses of frames 1..L as 4x4 matrices, from the elementary transforms.
std::vector<Eigen::Matrix4d> elementary_frames(const NumericModel& model, const VectorXd& q) {
  std::vector<Eigen::Matrix4d> out;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  int j = 0;
  for (const NumericLink& l : model.links) {
    double theta = l.theta, d = l.d;
    if (l.joint == JointType::revolute) theta += q[j++];
    if (l.joint == JointType::prismatic) d += q[j++];
    T = T * (model.convention == Convention::standard
                 ? Eigen::Matrix4d(rot_z(theta) * trans(2, d) * trans(0, l.a) * rot_x(l.alpha))
                 : Eigen::Matrix4d(rot_x(l.alpha) * trans(0, l.a) * rot_z(theta) * trans(2, d)));
    out.push_back(T);
  }
  return out;
}

/// Central difference of f along direction dir at x, step h.
template <class F>
MatrixXd central_difference(F f, const VectorXd& x, const VectorXd& dir, double h = 1e-5) {
  return (f(VectorXd(x + h * dir)) - f(VectorXd(x - h * dir))) / (2 * h);
}

VectorXd unit(int n, int j) { return VectorXd::Unit(n, j); }

/// Angular velocity w from Ṗ P^T = [w]x.
Eigen::Vector3d angular_velocity(const Eigen::Matrix3d& Pdot, const Eigen::Matrix3d& P) {
  const Eigen::Matrix3d W = Pdot * P.transpose();
  return {W(2, 1), W(0, 2), W(1, 0)};
}

class NumericProperties : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { model_ = model_named(GetParam()); }
  NumericReference ref() const { return NumericReference(model_); }
  int n() const { return model_.dof; }
  NumericModel model_;
  RandomStates random_{2024};
};

TEST_P(NumericProperties, FramesAreProductsOfElementaryTransforms) {
  const NumericReference k = ref();
  const int L = k.frame_count();
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random_.vector(n());
    const std::vector<Eigen::Matrix4d> expected = elementary_frames(model_, q);
    VectorXd frames(12 * L);
    k.frames(q.data(), frames.data());
    for (int i = 0; i < L; ++i) {
      EXPECT_MATRIX_NEAR(frames.segment(12 * i, 3), expected[i].block(0, 3, 3, 1), exact_tol);
      EXPECT_MATRIX_NEAR(frames.segment(12 * i + 3, 9).reshaped(3, 3),
                         expected[i].block(0, 0, 3, 3), exact_tol);
    }
    EXPECT_MATRIX_NEAR(k.position(q), expected.back().block(0, 3, 3, 1), exact_tol);
    EXPECT_MATRIX_NEAR(k.orientation(q), expected.back().block(0, 0, 3, 3), exact_tol);
  }
}

TEST_P(NumericProperties, JacobianIsDerivativeOfFk) {
  const NumericReference k = ref();
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random_.vector(n());
    const MatrixXd J = k.Jgeo(q);
    MatrixXd expected(6, n());
    for (int j = 0; j < n(); ++j) {
      expected.col(j).head<3>() = central_difference(
          [&](const VectorXd& x) { return MatrixXd(k.position(x)); }, q, unit(n(), j));
      const MatrixXd Pdot = central_difference(
          [&](const VectorXd& x) { return MatrixXd(k.orientation(x)); }, q, unit(n(), j));
      expected.col(j).tail<3>() = angular_velocity(Pdot, k.orientation(q));
    }
    EXPECT_MATRIX_NEAR(J, expected, fd_tol);
    MatrixXd task(k.task_rows(), n());
    for (int r = 0; r < k.task_rows(); ++r) task.row(r) = J.row(model_.task[r]);
    EXPECT_MATRIX_NEAR(k.J(q), task, exact_tol);
  }
}

TEST_P(NumericProperties, JacobianDotIsDerivativeOfJacobianAlongRate) {
  const NumericReference k = ref();
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random_.vector(n()), qd = random_.vector(n(), 2.0);
    EXPECT_MATRIX_NEAR(k.Jdot(q, qd),
                       central_difference([&](const VectorXd& x) { return k.J(x); }, q, qd),
                       fd_tol);
  }
}

TEST_P(NumericProperties, GravityIsGradientOfPotential) {
  const NumericReference k = ref();
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random_.vector(n());
    VectorXd expected(n());
    for (int j = 0; j < n(); ++j)
      expected[j] =
          central_difference([&](const VectorXd& x) { return MatrixXd::Constant(1, 1, k.V(x)); }, q,
                             unit(n(), j))(0, 0);
    EXPECT_MATRIX_NEAR(k.g(q), expected, fd_tol);
  }
}

// T = 1/2 qd^T M qd is quadratic in qd, so the polarisation
// M_ij = (T(e_i + e_j) - T(e_i - e_j)) / 2 is exact up to rounding.
TEST_P(NumericProperties, MassMatrixIsHessianOfKineticEnergy) {
  const NumericReference k = ref();
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random_.vector(n());
    MatrixXd expected(n(), n());
    for (int i = 0; i < n(); ++i)
      for (int j = 0; j < n(); ++j)
        expected(i, j) =
            (k.T(q, unit(n(), i) + unit(n(), j)) - k.T(q, unit(n(), i) - unit(n(), j))) / 2;
    EXPECT_MATRIX_NEAR(k.M(q), expected, exact_tol);
  }
}

TEST_P(NumericProperties, MassMatrixIsSymmetricPositiveDefinite) {
  const NumericReference k = ref();
  for (int s = 0; s < samples; ++s) {
    const MatrixXd M = k.M(random_.vector(n()));
    EXPECT_MATRIX_NEAR(M, M.transpose(), 1e-14);
    EXPECT_EQ(Eigen::LLT<MatrixXd>(M).info(), Eigen::Success) << M;
  }
}

TEST_P(NumericProperties, InverseDynamicsIsLagrangeForm) {
  const NumericReference k = ref();
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random_.vector(n()), qd = random_.vector(n(), 2.0),
                   qdd = random_.vector(n(), 5.0);
    EXPECT_MATRIX_NEAR(k.tau(q, qd, qdd),
                       k.M(q) * qdd + k.C(q, qd) * qd + k.g(q) + k.tau_f(q, qd), exact_tol);
  }
}

TEST_P(NumericProperties, CoriolisTimesRateIsVelocityProductOfNewtonEuler) {
  const NumericReference k = ref();
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random_.vector(n()), qd = random_.vector(n(), 2.0);
    EXPECT_MATRIX_NEAR(k.C(q, qd) * qd,
                       k.tau(q, qd, VectorXd::Zero(n())) - k.g(q) - k.tau_f(q, qd), exact_tol);
  }
}

// docs/methods.md §4: C_kj = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) qd_i, here with
// dM/dq_i by central differences.
TEST_P(NumericProperties, CoriolisIsChristoffelForm) {
  const NumericReference k = ref();
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random_.vector(n()), qd = random_.vector(n(), 2.0);
    std::vector<MatrixXd> dM;
    for (int i = 0; i < n(); ++i)
      dM.push_back(central_difference([&](const VectorXd& x) { return k.M(x); }, q, unit(n(), i)));
    MatrixXd expected = MatrixXd::Zero(n(), n());
    for (int kk = 0; kk < n(); ++kk)
      for (int j = 0; j < n(); ++j)
        for (int i = 0; i < n(); ++i)
          expected(kk, j) += 0.5 * (dM[i](kk, j) + dM[j](kk, i) - dM[kk](i, j)) * qd[i];
    EXPECT_MATRIX_NEAR(k.C(q, qd), expected, fd_tol);
  }
}

TEST_P(NumericProperties, MdotMinusTwoCIsSkewSymmetric) {
  const NumericReference k = ref();
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random_.vector(n()), qd = random_.vector(n(), 2.0);
    const MatrixXd Mdot = central_difference([&](const VectorXd& x) { return k.M(x); }, q, qd);
    const MatrixXd N = Mdot - 2 * k.C(q, qd);
    // Relative to the size of Ṁ, since N itself may vanish (one joint).
    const double scale = std::max(Mdot.cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((N + N.transpose()).cwiseAbs().maxCoeff() / scale, fd_tol) << N;
  }
}

// d/dt (T + V) = qd . (tau - tau_f) along q(t) = q + t qd + t^2/2 qdd: friction dissipates the
// rest (docs/methods.md §7).
TEST_P(NumericProperties, PowerIsRateOfEnergy) {
  const NumericReference k = ref();
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random_.vector(n()), qd = random_.vector(n(), 2.0),
                   qdd = random_.vector(n(), 5.0);
    const auto energy = [&](double t) {
      const VectorXd qt = q + t * qd + 0.5 * t * t * qdd, qdt = qd + t * qdd;
      return k.T(qt, qdt) + k.V(qt);
    };
    const double h = 1e-5;
    const double rate = (energy(h) - energy(-h)) / (2 * h);
    const VectorXd tau = k.tau(q, qd, qdd) - k.tau_f(q, qd);
    const double power = qd.dot(tau);
    const double scale = std::max(qd.cwiseProduct(tau).cwiseAbs().sum(), 1e-12);
    EXPECT_LE(std::abs(rate - power) / scale, fd_tol) << rate << " vs " << power;
  }
}

TEST_P(NumericProperties, KernelsDoNotAllocate) {
  if (!DHGEN_COUNTS_ALLOCATIONS)
    GTEST_SKIP() << "malloc is not glibc's or belongs to the sanitizer";
  const NumericReference k = ref();
  const VectorXd q = random_.vector(n()), qd = random_.vector(n()), qdd = random_.vector(n());
  std::vector<double> out(12 * k.frame_count() + 6 * n() + n() * n());
  test::allocations = 0;
  test::counting_allocations = true;
  k.fk(q.data(), out.data());
  k.frames(q.data(), out.data());
  k.jacobian(q.data(), out.data());
  k.jacobian_geometric(q.data(), out.data());
  k.jacobian_dot(q.data(), qd.data(), out.data());
  k.mass_matrix(q.data(), out.data());
  k.coriolis(q.data(), qd.data(), out.data());
  k.gravity(q.data(), out.data());
  k.inverse_dynamics(q.data(), qd.data(), qdd.data(), out.data());
  k.kinetic_energy(q.data(), qd.data(), out.data());
  k.potential_energy(q.data(), out.data());
  test::counting_allocations = false;
  EXPECT_EQ(test::allocations, 0);
}

INSTANTIATE_TEST_SUITE_P(HandBuilt, NumericProperties,
                         ::testing::Values("hand_planar2r", "hand_spatial_standard",
                                           "hand_spatial_modified", "hand_puma3"));
INSTANTIATE_TEST_SUITE_P(Bundled, NumericProperties,
                         ::testing::ValuesIn(test::bundled_model_names()));
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(NumericProperties);

// docs/methods.md §2: the planar 2R closed form, to rounding.
TEST(NumericReference, Planar2RClosedForm) {
  const NumericReference k(planar2r());
  RandomStates random(7);
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random.vector(2), qd = random.vector(2, 2.0);
    const test::Planar2RClosedForm f = test::planar2r_closed_form(q, qd);
    EXPECT_MATRIX_NEAR(k.M(q), f.M, 1e-12);
    EXPECT_MATRIX_NEAR(k.C(q, qd) * qd, f.Cqd, 1e-12);
    EXPECT_MATRIX_NEAR(k.C(q, qd), f.C, 1e-12);
    EXPECT_MATRIX_NEAR(k.g(q), f.g, 1e-12);
    EXPECT_NEAR(k.J(q).determinant(), 0.25 * 0.25 * std::sin(q[1]), 1e-14);
  }
}

// docs/methods.md §2: the PUMA's end point at q = 0 and det J = k (f s3 - l c3)(k c2 + f c23 + l
// s23).
TEST(NumericReference, Puma3EndPointAndJacobianDeterminant) {
  const NumericReference k(puma3());
  EXPECT_MATRIX_NEAR(k.position(VectorXd::Zero(3)), Eigen::Vector3d(0.864, 0.14909, 0.68072),
                     1e-12);
  RandomStates random(11);
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random.vector(3);
    EXPECT_NEAR(k.J(q).determinant(), test::puma3_det_J(q), 1e-12);
  }
}

// Standard and modified DH descriptions of one arm give the same base-frame quantities.
TEST(NumericReference, ModifiedConventionMatchesStandard) {
  const NumericReference standard(spatial_standard()), modified(to_modified(spatial_standard()));
  RandomStates random(3);
  for (int s = 0; s < samples; ++s) {
    const VectorXd q = random.vector(3), qd = random.vector(3, 2.0), qdd = random.vector(3, 5.0);
    EXPECT_MATRIX_NEAR(modified.position(q), standard.position(q), exact_tol);
    EXPECT_MATRIX_NEAR(modified.orientation(q), standard.orientation(q), exact_tol);
    EXPECT_MATRIX_NEAR(modified.Jgeo(q), standard.Jgeo(q), exact_tol);
    EXPECT_MATRIX_NEAR(modified.Jdot(q, qd), standard.Jdot(q, qd), exact_tol);
    EXPECT_MATRIX_NEAR(modified.M(q), standard.M(q), exact_tol);
    EXPECT_MATRIX_NEAR(modified.C(q, qd), standard.C(q, qd), exact_tol);
    EXPECT_MATRIX_NEAR(modified.g(q), standard.g(q), exact_tol);
    EXPECT_MATRIX_NEAR(modified.tau(q, qd, qdd), standard.tau(q, qd, qdd), exact_tol);
    EXPECT_NEAR(modified.T(q, qd), standard.T(q, qd), exact_tol * (1 + standard.T(q, qd)));
    EXPECT_NEAR(modified.V(q), standard.V(q), exact_tol * (1 + std::abs(standard.V(q))));
  }
}

TEST(NumericReference, DescribesItself) {
  const NumericReference k(spatial_standard());
  EXPECT_EQ(k.backend(), "numeric");
  EXPECT_EQ(k.dof(), 3);
  EXPECT_EQ(k.task_rows(), 3);
  EXPECT_EQ(k.frame_count(), 4);
}

TEST(NumericReference, BuildsFromModelAndParameters) {
  const std::vector<std::string> names = test::bundled_model_names();
  if (names.empty()) GTEST_SKIP() << "no bundled models";
  const Model model = load_model(test::robot_path(names.front()));
  const NumericReference from_model(model, model.default_parameters());
  const NumericReference from_numeric(evaluate_model(model));
  const VectorXd q = RandomStates(5).vector(from_model.dof());
  EXPECT_EQ(from_model.model().name, model.name);
  EXPECT_MATRIX_NEAR(from_model.M(q), from_numeric.M(q), 0.0);
}

TEST(NumericReference, RejectsModelsItCannotHold) {
  NumericModel too_many = planar2r();
  too_many.links.assign(max_joints + 1, too_many.links[0]);
  too_many.dof = max_joints + 1;
  EXPECT_THROW(NumericReference{too_many}, std::invalid_argument);

  NumericModel bad_task = planar2r();
  bad_task.task = {0, 6};  // rows 0-5 are x, y, z, wx, wy, wz
  EXPECT_THROW(NumericReference{bad_task}, std::invalid_argument);

  NumericModel bad_dof = planar2r();
  bad_dof.dof = 3;
  EXPECT_THROW(NumericReference{bad_dof}, std::invalid_argument);
}

}  // namespace
}  // namespace dhgen
