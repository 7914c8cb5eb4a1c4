// Numeric inverse kinematics to a full pose and multi-start branch enumeration (analysis/ik.hpp
// ik_goal, ik_branches; docs/methods.md §3).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "analysis/ik.hpp"
#include "backends.hpp"
#include "kernels/numeric_reference.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double pi = 3.14159265358979323846;

Matrix3d rot(int axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Matrix3d R = Matrix3d::Identity();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  R(i, i) = c, R(i, j) = -s, R(j, i) = s, R(j, j) = c;
  return R;
}

TEST(PoseFormat, RollPitchYawAboutFixedAxes) {
  test::RandomStates random(3);
  for (int trial = 0; trial < 20; ++trial) {
    const VectorXd a = random.vector(3);
    const double roll = a[0], pitch = a[1] / 2, yaw = a[2];  // pitch within [-pi/2, pi/2]
    const Matrix3d R = rpy_rotation(roll, pitch, yaw);
    EXPECT_MATRIX_NEAR(R, rot(2, yaw) * rot(1, pitch) * rot(0, roll), 1e-15);
    EXPECT_MATRIX_NEAR(rpy_angles(R), Vector3d(roll, pitch, yaw), 1e-12);
  }
  // The rotation vector: axis times angle, here 2.5 rad about a unit axis.
  const Vector3d axis = Vector3d(1, -2, 0.5).normalized();
  EXPECT_MATRIX_NEAR(rotation_vector(Eigen::AngleAxisd(2.5, axis).toRotationMatrix()), 2.5 * axis,
                     1e-14);
  EXPECT_MATRIX_NEAR(rotation_vector(Matrix3d::Identity()), Vector3d::Zero(), 1e-15);
}

/// |p - p_target| and the angle between R and R_target, measured on the numeric reference.
std::pair<double, double> pose_error(const Kernels& reference, const VectorXd& q,
                                     const Vector3d& p, const Matrix3d& R) {
  const Eigen::AngleAxisd difference(R * reference.orientation(q).transpose());
  return {(reference.position(q) - p).norm(), std::abs(difference.angle())};
}

// PUMA 560 poses fk(q) at random q within the joint limits: every solution found reaches the
// pose to 1e-9 (checked on the numeric reference, not on the backend that solved it), and more
// than one branch is found (the arm has up to 8).
TEST(IkBranches, Puma560FullPoseFromRandomConfigurations) {
  const Model model = load_model(test::robot_path("puma560"));
  const auto kernels = make_kernels(model, "generated");
  const NumericReference reference(model);
  const JointLimits limits = joint_limits(model);
  test::RandomStates random(560);
  for (int trial = 0; trial < 4; ++trial) {
    const VectorXd u = (random.vector(6, 1.0).array() + 1) / 2;  // in [0, 1]
    const VectorXd q = limits.lower.array() + u.array() * (limits.upper - limits.lower).array();
    const Vector3d p = reference.position(q);
    const Matrix3d R = reference.orientation(q);
    const IkBranches b = ik_branches(model, *kernels, pose_goal(p, R));
    EXPECT_GT(b.solutions.size(), 1u) << "q = " << q.transpose();
    EXPECT_LE(b.solutions.size(), 8u);
    bool found_q = false;
    for (const IkSolution& s : b.solutions) {
      EXPECT_TRUE(s.converged);
      const auto [position_error, angle] = pose_error(reference, s.q, p, R);
      EXPECT_LT(position_error, 1e-9);
      EXPECT_LT(angle, 1e-9);
      EXPECT_LE(s.residual, 1e-9);
      EXPECT_LE(s.rotation_error, 1e-9);
      for (int j = 0; j < 6; ++j) {
        EXPECT_GE(s.q[j], limits.lower[j]);
        EXPECT_LE(s.q[j], limits.upper[j]);
      }
      bool same = true;
      for (int j = 0; j < 6; ++j) same = same && std::abs(std::remainder(s.q[j] - q[j], 2 * pi)) < 1e-6;
      found_q = found_q || same;
    }
    EXPECT_TRUE(found_q) << "the configuration the pose came from is among the branches";
    for (std::size_t i = 0; i < b.solutions.size(); ++i)  // pairwise distinct modulo 2 pi
      for (std::size_t k = i + 1; k < b.solutions.size(); ++k) {
        double distance = 0;
        for (int j = 0; j < 6; ++j)
          distance = std::max(distance, std::abs(std::remainder(
                                            b.solutions[i].q[j] - b.solutions[k].q[j], 2 * pi)));
        EXPECT_GT(distance, 1e-6);
      }
  }
}

// A pose beyond the arm's reach: no solution, the best point found reported, finite.
TEST(IkBranches, UnreachablePoseReportsNoSolution) {
  const Model model = load_model(test::robot_path("puma560"));
  const auto kernels = make_kernels(model, "generated");
  const IkBranches b = ik_branches(model, *kernels, pose_goal(Vector3d(3, 0, 0), Matrix3d::Identity()), 16);
  EXPECT_TRUE(b.solutions.empty());
  EXPECT_FALSE(b.best.converged);
  EXPECT_TRUE(b.best.q.allFinite());
  // The reach of the PUMA 560 is under 1 m, so the position error is over 2 m.
  EXPECT_GT(b.best.residual, 2.0);
  EXPECT_TRUE(std::isfinite(b.best.rotation_error));
  EXPECT_THROW(ik_goal(*kernels, pose_goal(Vector3d(3, 0, 0), Matrix3d::Identity()),
                       VectorXd::Zero(6)),
               UnreachableTarget);
}

// A target so far away that its squared distance overflows (issue #24: it crashed): no
// solution, and the best point's residual is the distance itself, finite.
TEST(IkBranches, TargetBeyondDoubleRangeReportsNoSolution) {
  for (const double x : {2e154, 1e300}) {
    const Model model = load_model(test::robot_path("planar2r"));
    const auto kernels = make_kernels(model, "generated");
    const IkBranches b = ik_branches(model, *kernels, point_goal(model, Eigen::Vector2d(x, 0)), 4);
    EXPECT_TRUE(b.solutions.empty());
    ASSERT_EQ(b.best.q.size(), 2);
    EXPECT_TRUE(b.best.q.allFinite());
    EXPECT_NEAR(b.best.residual, x, 1e-9 * x);
    const Model puma = load_model(test::robot_path("puma560"));
    const auto pk = make_kernels(puma, "generated");
    const IkBranches p = ik_branches(puma, *pk, pose_goal(Vector3d(x, 0, 0), Matrix3d::Identity()), 4);
    EXPECT_TRUE(p.solutions.empty());
    EXPECT_NEAR(p.best.residual, x, 1e-9 * x);
    EXPECT_TRUE(std::isfinite(p.best.rotation_error));
  }
}

// A point on the planar 2R: both elbow branches, equal to the closed forms.
TEST(IkBranches, Planar2RPointGivesBothElbows) {
  const Model model = load_model(test::robot_path("planar2r"));
  const auto kernels = make_kernels(model, "generated");
  const Eigen::Vector2d point(0.3, 0.2);
  const IkBranches b = ik_branches(model, *kernels, point_goal(model, point));
  ASSERT_EQ(b.solutions.size(), 2u);
  const NumericModel numeric = evaluate_model(model);
  const VectorXd down = ik_planar2r(numeric, point, Branch2R::elbow_down).q,
                 up = ik_planar2r(numeric, point, Branch2R::elbow_up).q;
  bool has_down = false, has_up = false;
  for (const IkSolution& s : b.solutions) {
    EXPECT_TRUE(s.converged);
    EXPECT_LE(s.residual, 1e-12);
    EXPECT_MATRIX_NEAR(s.q, s.q[1] > 0 ? down : up, 1e-9);
    (s.q[1] > 0 ? has_down : has_up) = true;
  }
  EXPECT_TRUE(has_down && has_up);  // one of each sign of q2
}

// The pose goal needs the orientation to be a rotation; a point goal needs position task rows.
TEST(IkBranches, RejectsBadGoals) {
  const Model model = load_model(test::robot_path("puma560"));
  const auto kernels = make_kernels(model, "numeric");
  Matrix3d scaled = 2 * Matrix3d::Identity();
  EXPECT_THROW(ik_goal(*kernels, pose_goal(Vector3d(0.5, 0, 0.5), scaled), VectorXd::Zero(6)),
               std::invalid_argument);
  EXPECT_THROW(ik_goal(*kernels, pose_goal(Vector3d(0.5, 0, 0.5), -Matrix3d::Identity()),
                       VectorXd::Zero(6)),
               std::invalid_argument);
  EXPECT_THROW(ik_branches(model, *kernels, pose_goal(Vector3d(0.5, 0, 0.5), Matrix3d::Identity()), 0),
               std::invalid_argument);
  std::string text = test::read_text(test::robot_path("puma560"));
  text.replace(text.find("task: [x, y, z]"), 15, "task: [x, y, z, wz]");
  const Model with_angle = load_model_text(text, "puma560_wz.yaml");
  EXPECT_THROW(point_goal(with_angle, VectorXd::Zero(4)), std::invalid_argument);
  const NumericReference numeric(with_angle);
  EXPECT_THROW(ik_solve(with_angle, numeric, VectorXd::Zero(4), "numeric"), std::invalid_argument);
}

}  // namespace
}  // namespace dhgen
