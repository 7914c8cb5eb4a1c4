// The KDL peer (runtime/kernels/kdl_backend.hpp) against closed forms, published values and
// identities that need no other dhgen backend: the 2R closed form (docs/methods.md §2), the
// PUMA 560 gravity load and pose from Corke's toolbox, finite differences (J = dfk/dq,
// J̇ = dJ/dt, g = dV/dq, Ṁ = C + Cᵀ), tau = M qdd + C qd + g, and a standard-DH arm
// against the same arm written in modified DH. Last, KDL against the numeric reference on
// every bundled model.
#include <Eigen/Geometry>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "allocation_counter.hpp"
#include "kernels/kdl_backend.hpp"
#include "kernels/numeric_reference.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using test::RandomStates;

constexpr double pi = 3.14159265358979323846;

NumericLink revolute_link(double a, double alpha, double d, double theta, double mass,
                          const Eigen::Vector3d& com, const Eigen::Matrix3d& inertia) {
  return NumericLink{JointType::revolute, a, alpha, d, theta, mass, com, inertia};
}

/// docs/methods.md §2: two uniform 0.25 m rods of 1 kg in a vertical plane.
NumericModel planar2r() {
  const double a = 0.25, m = 1.0;
  const Eigen::Matrix3d I = Eigen::Vector3d(0.0, m * a * a / 12, m * a * a / 12).asDiagonal();
  const Eigen::Vector3d com(-a / 2, 0.0, 0.0);
  NumericModel model{"planar2r", Convention::standard, Eigen::Vector3d(0.0, -9.81, 0.0), {0, 1}, {},
                     2};
  model.links = {revolute_link(a, 0, 0, 0, m, com, I), revolute_link(a, 0, 0, 0, m, com, I)};
  return model;
}

/// PUMA 560 with the Armstrong, Khatib & Burdick parameters as in Corke's toolbox.
NumericModel puma560() {
  const double a[] = {0, 0.4318, 0.0203, 0, 0, 0};
  const double d[] = {0, 0, 0.15005, 0.4318, 0, 0};
  const double alpha[] = {pi / 2, 0, -pi / 2, pi / 2, -pi / 2, 0};
  const double mass[] = {0, 17.4, 4.8, 0.82, 0.34, 0.09};
  const double com[][3] = {
      {0, 0, 0},    {-0.3638, 0.006, 0.2275}, {-0.0203, -0.0141, 0.070}, {0, 0.019, 0}, {0, 0, 0},
      {0, 0, 0.032}};
  const double inertia[][3] = {{0, 0.35, 0},
                               {0.13, 0.524, 0.539},
                               {0.066, 0.086, 0.0125},
                               {1.8e-3, 1.3e-3, 1.8e-3},
                               {0.3e-3, 0.4e-3, 0.3e-3},
                               {0.15e-3, 0.15e-3, 0.04e-3}};
  NumericModel model{"puma560", Convention::standard, Eigen::Vector3d(0, 0, -9.81), {0, 1, 2}, {},
                     6};
  for (int i = 0; i < 6; ++i)
    model.links.push_back(revolute_link(
        a[i], alpha[i], d[i], 0.0, mass[i], Eigen::Vector3d(com[i][0], com[i][1], com[i][2]),
        Eigen::Vector3d(inertia[i][0], inertia[i][1], inertia[i][2]).asDiagonal()));
  return model;
}

/// A symmetric positive definite inertia with products of inertia.
Eigen::Matrix3d full_inertia(double scale) {
  Eigen::Matrix3d I;
  I << 3.0, 0.4, -0.2,  //
      0.4, 2.5, 0.3,    //
      -0.2, 0.3, 1.5;
  return scale * I;
}

/// Every row kind: joint offsets, a prismatic row, a fixed row with mass, general twists,
/// a gravity off the axes and a two-row task.
NumericModel mixed_arm() {
  NumericModel model{"mixed", Convention::standard, Eigen::Vector3d(0.3, -1.2, -9.7), {0, 2}, {},
                     4};
  model.links = {
      {JointType::revolute, 0.1, pi / 2, 0.3, 0.2, 2.0, {0.02, -0.1, 0.03}, full_inertia(0.01)},
      {JointType::prismatic,
       0.05,
       -pi / 2,
       0.4,
       pi / 2,
       1.5,
       {0.0, 0.05, -0.2},
       full_inertia(0.02)},
      {JointType::revolute, 0.3, 0.3, 0.05, -0.1, 1.2, {-0.15, 0.01, 0.02}, full_inertia(0.005)},
      {JointType::fixed, 0.02, pi / 2, 0.1, 0.3, 0.5, {0.01, 0.0, -0.03}, full_inertia(0.001)},
      {JointType::revolute, 0.0, -pi / 2, 0.12, 0.0, 0.3, {0.0, 0.02, 0.04}, full_inertia(0.0005)},
  };
  return model;
}

Eigen::Matrix3d rot_x(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

/// The same arm in modified DH (docs/methods.md §1): row i takes (a, alpha) of standard row
/// i-1, a massless fixed row (a_n, alpha_n) closes the chain, and link i's inertial data
/// moves from standard frame i to modified frame i = standard frame i (Tx(a_i) Rx(alpha_i))^-1.
NumericModel to_modified(const NumericModel& standard) {
  NumericModel model = standard;
  model.convention = Convention::modified;
  model.links.clear();
  double a = 0.0, alpha = 0.0;
  for (const NumericLink& link : standard.links) {
    NumericLink row = link;
    row.a = a;
    row.alpha = alpha;
    const Eigen::Matrix3d R = rot_x(link.alpha);
    row.com = R * link.com + Eigen::Vector3d(link.a, 0.0, 0.0);
    row.inertia = R * link.inertia * R.transpose();
    model.links.push_back(row);
    a = link.a;
    alpha = link.alpha;
  }
  model.links.push_back({JointType::fixed, a, alpha, 0.0, 0.0, 0.0, Eigen::Vector3d::Zero(),
                         Eigen::Matrix3d::Zero()});
  return model;
}

/// Frames after each DH row by direct products of the elementary transforms.
std::vector<Eigen::Isometry3d> dh_frames(const NumericModel& model, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> frames;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  int j = 0;
  for (const NumericLink& link : model.links) {
    double theta = link.theta, d = link.d;
    if (link.joint == JointType::revolute) theta += q[j++];
    if (link.joint == JointType::prismatic) d += q[j++];
    const Eigen::Isometry3d rz(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
    const Eigen::Isometry3d rx(Eigen::AngleAxisd(link.alpha, Eigen::Vector3d::UnitX()));
    const Eigen::Isometry3d tz(Eigen::Translation3d(0, 0, d));
    const Eigen::Isometry3d tx(Eigen::Translation3d(link.a, 0, 0));
    T = T * (model.convention == Convention::standard ? rz * tz * tx * rx : rx * tx * rz * tz);
    frames.push_back(T);
  }
  return frames;
}

Eigen::VectorXd coriolis_vector(const KdlKernels& k, const Eigen::VectorXd& q,
                                const Eigen::VectorXd& qd) {
  Eigen::VectorXd out(k.dof());
  k.coriolis_vector(q.data(), qd.data(), out.data());
  return out;
}

Eigen::VectorXd position_and_axes(const Kernels& k, const Eigen::VectorXd& q) {
  Eigen::VectorXd out(12);
  k.fk(q.data(), out.data());
  return out;
}

/// Central difference of f along direction `dir` at q.
template <class F>
Eigen::MatrixXd directional_difference(F f, const Eigen::VectorXd& q, const Eigen::VectorXd& dir,
                                       double h = 1e-6) {
  return (f(q + h * dir) - f(q - h * dir)) / (2 * h);
}

Eigen::VectorXd unit(int n, int j) { return Eigen::VectorXd::Unit(n, j); }

TEST(KdlBackend, Planar2rMatchesClosedForm) {
  const KdlKernels kdl(planar2r());
  RandomStates states;
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = states.vector(2), qd = states.vector(2), qdd = states.vector(2);
    const test::Planar2RClosedForm f = test::planar2r_closed_form(q, qd);
    EXPECT_MATRIX_NEAR(kdl.M(q), f.M, 1e-10);
    EXPECT_MATRIX_NEAR(coriolis_vector(kdl, q, qd), f.Cqd, 1e-10);
    EXPECT_MATRIX_NEAR(kdl.C(q, qd), f.C, 1e-10);
    EXPECT_MATRIX_NEAR(kdl.g(q), f.g, 1e-10);
    EXPECT_MATRIX_NEAR(kdl.tau(q, qd, qdd), f.M * qdd + f.Cqd + f.g, 1e-10);
    EXPECT_MATRIX_NEAR(kdl.J(q), f.J, 1e-10);
    EXPECT_NEAR(kdl.T(q, qd), 0.5 * qd.dot(f.M * qd), 1e-10 * qd.squaredNorm());
    EXPECT_NEAR(kdl.V(q), f.V, 1e-10 * 9.81);
  }
}

TEST(KdlBackend, Puma560MatchesPublishedValues) {
  const KdlKernels kdl(puma560());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd qn(6);
  qn << 0, pi / 4, pi, 0, pi / 4, 0;
  Eigen::VectorXd g_zero(6), g_qn(6);
  g_zero << 0, 37.4837, 0.2489, 0, 0, 0;
  g_qn << 0, 31.6399, 6.0351, 0, 0.0283, 0;
  const Eigen::VectorXd g0 = kdl.g(zero), g1 = kdl.g(qn);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(g0[i], g_zero[i], 5e-5) << "joint " << i + 1;
    EXPECT_NEAR(g1[i], g_qn[i], 5e-5) << "joint " << i + 1;
  }
  const Eigen::Vector3d p = kdl.position(zero);
  EXPECT_NEAR(p.x(), 0.4521, 5e-5);
  EXPECT_NEAR(p.y(), -0.15005, 5e-6);
  EXPECT_NEAR(p.z(), 0.4318, 5e-5);
}

/// The models the identity tests run on: both conventions, every row kind.
std::vector<NumericModel> identity_models() {
  return {puma560(), mixed_arm(), to_modified(puma560()), to_modified(mixed_arm())};
}

TEST(KdlBackend, FramesAreTheDhProducts) {
  RandomStates states;
  for (const NumericModel& model : identity_models()) {
    SCOPED_TRACE(model.name + (model.convention == Convention::modified ? " (modified)" : ""));
    const KdlKernels kdl(model);
    ASSERT_EQ(kdl.frame_count(), static_cast<int>(model.links.size()));
    for (int s = 0; s < 20; ++s) {
      const Eigen::VectorXd q = states.vector(model.dof);
      const std::vector<Eigen::Isometry3d> expected = dh_frames(model, q);
      Eigen::VectorXd frames(12 * expected.size());
      kdl.frames(q.data(), frames.data());
      for (std::size_t i = 0; i < expected.size(); ++i) {
        EXPECT_MATRIX_NEAR(frames.segment<3>(12 * i), expected[i].translation(), 1e-12);
        EXPECT_MATRIX_NEAR(Eigen::Map<const Eigen::Matrix3d>(frames.data() + 12 * i + 3),
                           expected[i].linear(), 1e-12);
      }
      EXPECT_MATRIX_NEAR(position_and_axes(kdl, q), frames.tail<12>(), 0.0);
    }
  }
}

TEST(KdlBackend, JacobiansAreDerivatives) {
  RandomStates states;
  for (const NumericModel& model : identity_models()) {
    SCOPED_TRACE(model.name + (model.convention == Convention::modified ? " (modified)" : ""));
    const KdlKernels kdl(model);
    const int n = model.dof;
    const auto fk = [&](const Eigen::VectorXd& q) { return position_and_axes(kdl, q); };
    const auto J = [&](const Eigen::VectorXd& q) { return kdl.J(q); };
    for (int s = 0; s < 20; ++s) {
      const Eigen::VectorXd q = states.vector(n), qd = states.vector(n);
      const Eigen::MatrixXd Jgeo = kdl.Jgeo(q);
      const Eigen::Matrix3d R = kdl.orientation(q);
      Eigen::MatrixXd differences(6, n);
      for (int j = 0; j < n; ++j) {
        const Eigen::VectorXd dfk = directional_difference(fk, q, unit(n, j));
        // dR/dq_j = [w_j]x R, with w_j the angular column.
        const Eigen::Matrix3d W = Eigen::Map<const Eigen::Matrix3d>(dfk.data() + 3) * R.transpose();
        differences.col(j) << dfk.head<3>(), W(2, 1), W(0, 2), W(1, 0);
      }
      EXPECT_MATRIX_NEAR(Jgeo, differences, 1e-7);
      Eigen::MatrixXd task(model.task.size(), n);
      for (std::size_t r = 0; r < model.task.size(); ++r) task.row(r) = Jgeo.row(model.task[r]);
      EXPECT_MATRIX_NEAR(kdl.J(q), task, 0.0);
      EXPECT_MATRIX_NEAR(kdl.Jdot(q, qd), directional_difference(J, q, qd), 1e-7);
    }
  }
}

TEST(KdlBackend, DynamicsIdentities) {
  RandomStates states;
  for (const NumericModel& model : identity_models()) {
    SCOPED_TRACE(model.name + (model.convention == Convention::modified ? " (modified)" : ""));
    const KdlKernels kdl(model);
    const int n = model.dof;
    const auto M = [&](const Eigen::VectorXd& q) { return kdl.M(q); };
    const auto V = [&](const Eigen::VectorXd& q) { return Eigen::VectorXd::Constant(1, kdl.V(q)); };
    for (int s = 0; s < 20; ++s) {
      const Eigen::VectorXd q = states.vector(n), qd = states.vector(n), qdd = states.vector(n);
      const Eigen::MatrixXd Mq = kdl.M(q), C = kdl.C(q, qd);
      const Eigen::VectorXd Cqd = coriolis_vector(kdl, q, qd), g = kdl.g(q);
      EXPECT_MATRIX_NEAR(Mq, Mq.transpose(), 1e-14);
      EXPECT_MATRIX_NEAR(kdl.tau(q, qd, qdd), Mq * qdd + Cqd + g, 1e-10);
      EXPECT_MATRIX_NEAR(C * qd, Cqd, 1e-10);
      // Christoffel form: Ṁ = C + Cᵀ, so Ṁ - 2C is skew-symmetric (docs/methods.md §4).
      EXPECT_MATRIX_NEAR(directional_difference(M, q, qd), C + C.transpose(), 1e-7);
      EXPECT_NEAR(kdl.T(q, qd), 0.5 * qd.dot(Mq * qd), 1e-10 * kdl.T(q, qd));
      Eigen::VectorXd dV(n);
      for (int j = 0; j < n; ++j) dV[j] = directional_difference(V, q, unit(n, j))(0, 0);
      EXPECT_MATRIX_NEAR(g, dV, 1e-7);
    }
    EXPECT_MATRIX_NEAR(kdl.C(states.vector(n), Eigen::VectorXd::Zero(n)),
                       Eigen::MatrixXd::Zero(n, n), 0.0);
  }
}

TEST(KdlBackend, ModifiedDhMatchesStandardDh) {
  RandomStates states;
  for (const NumericModel& standard : {puma560(), mixed_arm()}) {
    SCOPED_TRACE(standard.name);
    const KdlKernels a(standard), b(to_modified(standard));
    const int n = standard.dof;
    for (int s = 0; s < 50; ++s) {
      const Eigen::VectorXd q = states.vector(n), qd = states.vector(n), qdd = states.vector(n);
      EXPECT_MATRIX_NEAR(position_and_axes(a, q), position_and_axes(b, q), 1e-12);
      EXPECT_MATRIX_NEAR(a.Jgeo(q), b.Jgeo(q), 1e-12);
      EXPECT_MATRIX_NEAR(a.Jdot(q, qd), b.Jdot(q, qd), 1e-12);
      EXPECT_MATRIX_NEAR(a.M(q), b.M(q), 1e-12);
      EXPECT_MATRIX_NEAR(a.C(q, qd), b.C(q, qd), 1e-12);
      EXPECT_MATRIX_NEAR(a.g(q), b.g(q), 1e-12);
      EXPECT_MATRIX_NEAR(a.tau(q, qd, qdd), b.tau(q, qd, qdd), 1e-12);
      EXPECT_NEAR(a.T(q, qd), b.T(q, qd), 1e-12 * a.T(q, qd));
      EXPECT_NEAR(a.V(q), b.V(q), 1e-12 * (1.0 + std::abs(a.V(q))));
    }
  }
}

TEST(KdlBackend, RejectsWhatItCannotRepresent) {
  std::string why;
  EXPECT_TRUE(KdlKernels::can_represent(puma560(), &why)) << why;
  EXPECT_TRUE(why.empty());

  NumericModel no_joints = mixed_arm();
  for (NumericLink& link : no_joints.links) link.joint = JointType::fixed;
  no_joints.dof = 0;
  EXPECT_FALSE(KdlKernels::can_represent(no_joints, &why));
  EXPECT_NE(why.find("no joint variable"), std::string::npos) << why;

  NumericModel wrong_dof = puma560();
  wrong_dof.dof = 5;
  EXPECT_FALSE(KdlKernels::can_represent(wrong_dof, &why));
  EXPECT_NE(why.find("dof is 5"), std::string::npos) << why;

  NumericModel bad_task = planar2r();
  bad_task.task = {0, 6};  // rows 0-5 are x, y, z, wx, wy, wz
  EXPECT_FALSE(KdlKernels::can_represent(bad_task, &why));
  EXPECT_NE(why.find("task row 6"), std::string::npos) << why;

  NumericModel nan_row = planar2r();
  nan_row.links[1].a = std::nan("");
  EXPECT_FALSE(KdlKernels::can_represent(nan_row, &why));
  EXPECT_NE(why.find("row 2"), std::string::npos) << why;
  EXPECT_THROW(KdlKernels{nan_row}, std::runtime_error);
}

TEST(KdlBackend, KernelsDoNotAllocate) {
  if (!DHGEN_COUNTS_ALLOCATIONS) GTEST_SKIP() << "malloc belongs to the sanitizer";
  const KdlKernels kdl(mixed_arm());
  const int n = kdl.dof(), L = kdl.frame_count();
  RandomStates states;
  const Eigen::VectorXd q = states.vector(n), qd = states.vector(n), qdd = states.vector(n);
  std::vector<double> out(12 * L + 6 * n + n * n);
  test::allocations = 0;
  test::counting_allocations = true;
  const Eigen::MatrixXd probe = kdl.M(q);  // the convenience wrappers do allocate
  test::counting_allocations = false;
  ASSERT_GT(test::allocations, 0) << "allocation counting does not work here";
  EXPECT_EQ(probe.rows(), n);

  test::allocations = 0;
  test::counting_allocations = true;
  kdl.fk(q.data(), out.data());
  kdl.frames(q.data(), out.data());
  kdl.jacobian(q.data(), out.data());
  kdl.jacobian_geometric(q.data(), out.data());
  kdl.jacobian_dot(q.data(), qd.data(), out.data());
  kdl.mass_matrix(q.data(), out.data());
  kdl.coriolis(q.data(), qd.data(), out.data());
  kdl.coriolis_vector(q.data(), qd.data(), out.data());
  kdl.gravity(q.data(), out.data());
  kdl.inverse_dynamics(q.data(), qd.data(), qdd.data(), out.data());
  kdl.kinetic_energy(q.data(), qd.data(), out.data());
  kdl.potential_energy(q.data(), out.data());
  test::counting_allocations = false;
  EXPECT_EQ(test::allocations, 0);
}

TEST(KdlBackend, MatchesNumericReferenceOnBundledModels) {
  const std::vector<std::string> names = test::bundled_model_names();
  ASSERT_FALSE(names.empty());
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const NumericModel model = evaluate_model(load_model(test::robot_path(name)));
    std::string why;
    ASSERT_TRUE(KdlKernels::can_represent(model, &why)) << why;
    const KdlKernels kdl(model);
    const NumericReference reference(model);
    const int n = model.dof;
    RandomStates states;
    for (int s = 0; s < 200; ++s) {
      const Eigen::VectorXd q = states.vector(n), qd = states.vector(n), qdd = states.vector(n);
      EXPECT_MATRIX_NEAR(position_and_axes(kdl, q), position_and_axes(reference, q), 1e-9);
      EXPECT_MATRIX_NEAR(kdl.J(q), reference.J(q), 1e-9);
      EXPECT_MATRIX_NEAR(kdl.Jgeo(q), reference.Jgeo(q), 1e-9);
      EXPECT_MATRIX_NEAR(kdl.Jdot(q, qd), reference.Jdot(q, qd), 1e-9);
      EXPECT_MATRIX_NEAR(kdl.M(q), reference.M(q), 1e-9);
      EXPECT_MATRIX_NEAR(kdl.g(q), reference.g(q), 1e-9);
      EXPECT_MATRIX_NEAR(kdl.tau(q, qd, qdd), reference.tau(q, qd, qdd), 1e-9);
      EXPECT_MATRIX_NEAR(coriolis_vector(kdl, q, qd), reference.C(q, qd) * qd, 1e-9);
      EXPECT_MATRIX_NEAR(kdl.C(q, qd), reference.C(q, qd), 1e-9);
      EXPECT_NEAR(kdl.T(q, qd), reference.T(q, qd), 1e-9 * reference.T(q, qd));
      EXPECT_NEAR(kdl.V(q), reference.V(q), 1e-9 * (1.0 + std::abs(reference.V(q))));
    }
  }
}

TEST(KdlBackend, ReportsItsShape) {
  const KdlKernels kdl(mixed_arm());
  EXPECT_EQ(kdl.backend(), "kdl");
  EXPECT_EQ(kdl.dof(), 4);
  EXPECT_EQ(kdl.task_rows(), 2);
  EXPECT_EQ(kdl.frame_count(), 5);
}

}  // namespace
}  // namespace dhgen
