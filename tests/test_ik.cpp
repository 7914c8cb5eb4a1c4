// Tests of inverse kinematics (analysis/ik.hpp): round trips fk(ik(x)) = x at random reachable
// targets for every closed-form branch and every bundled robot, the branch definitions checked
// against geometry computed independently from the kernels, closed form against damped least
// squares, the exact distance of unreachable targets, singular boundaries, malformed input, and
// the inverse velocity and acceleration identities J qd = ud, J qdd + Jdot qd = udd.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "analysis/ik.hpp"
#include "backends.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;
using test::RandomStates;

constexpr int targets = 1000;
constexpr double pi = 3.14159265358979323846;
constexpr double position_tol = 1e-9;  // m, fk(ik(x)) = x

double wrap(double a) {
  const double w = std::remainder(a, 2 * pi);
  return w <= -pi ? w + 2 * pi : w;
}

double angle_distance(const VectorXd& a, const VectorXd& b) {
  double d = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) d = std::max(d, std::abs(wrap(a[i] - b[i])));
  return d;
}

/// The end point's task rows, straight from the kernels.
VectorXd task_point(const Kernels& k, const Model& model, const VectorXd& q) {
  const VectorXd p = k.position(q);
  VectorXd u(model.task.size());
  for (std::size_t i = 0; i < model.task.size(); ++i) u[i] = p[model.task[i]];
  return u;
}

/// A uniformly random configuration within the limits (within ±pi where there are none).
VectorXd random_within(RandomStates& rs, const JointLimits& limits) {
  const VectorXd v = rs.vector(static_cast<int>(limits.lower.size()), 1.0);
  VectorXd q(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const bool finite = std::isfinite(limits.lower[i]) && std::isfinite(limits.upper[i]);
    q[i] =
        finite ? limits.lower[i] + (v[i] + 1) / 2 * (limits.upper[i] - limits.lower[i]) : pi * v[i];
  }
  return q;
}

struct Robot {
  explicit Robot(const std::string& name)
      : model(load_model(test::robot_path(name))),
        numeric(evaluate_model(model)),
        kernels(make_kernels(model, "generated")) {}
  Model model;
  NumericModel numeric;
  std::unique_ptr<Kernels> kernels;
};

// ---------------------------------------------------------------------------------------------
// Branch names

TEST(IkBranchNames, NamesRoundTripAndUnknownNamesAreRejected) {
  for (Branch2R b : {Branch2R::elbow_down, Branch2R::elbow_up})
    EXPECT_EQ(parse_branch2r(to_string(b)), b);
  for (Puma3Branch b : {Puma3Branch::left_up, Puma3Branch::left_down, Puma3Branch::right_up,
                        Puma3Branch::right_down})
    EXPECT_EQ(parse_puma3_branch(to_string(b)), b);
  EXPECT_EQ(parse_branch2r("elbow_down"), std::nullopt);
  EXPECT_EQ(parse_puma3_branch("left"), std::nullopt);
  EXPECT_EQ(parse_branch2r(""), std::nullopt);
}

TEST(IkBranchNames, EachModelListsTheBranchesThatFitIt) {
  using Names = std::vector<std::string>;
  EXPECT_EQ(ik_branch_names(load_model(test::robot_path("planar2r"))),
            (Names{"elbow-down", "elbow-up", "numeric"}));
  EXPECT_EQ(ik_branch_names(load_model(test::robot_path("puma3"))),
            (Names{"left-up", "left-down", "right-up", "right-down", "numeric"}));
  for (const char* name : {"puma560", "stanford", "panda"})
    EXPECT_EQ(ik_branch_names(load_model(test::robot_path(name))), Names{"numeric"}) << name;
}

// ---------------------------------------------------------------------------------------------
// Planar 2R closed form

TEST(IkPlanar2R, RoundTripsOnBothBranchesWithTheSignOfQ2) {
  const Robot robot("planar2r");
  RandomStates rs(11);
  for (int s = 0; s < targets; ++s) {
    const VectorXd q_true = rs.vector(2);
    const Vector2d x = task_point(*robot.kernels, robot.model, q_true);
    for (Branch2R b : {Branch2R::elbow_down, Branch2R::elbow_up}) {
      SCOPED_TRACE("target " + std::to_string(s) + ", " + to_string(b));
      const IkSolution sol = ik_planar2r(robot.numeric, x, b);
      ASSERT_TRUE(sol.q.allFinite());
      EXPECT_LE((task_point(*robot.kernels, robot.model, sol.q) - x).norm(), position_tol);
      EXPECT_LE(sol.residual, position_tol);
      EXPECT_TRUE(sol.converged);
      EXPECT_EQ(sol.iterations, 0);
      EXPECT_EQ(sol.branch, to_string(b));
      EXPECT_TRUE(b == Branch2R::elbow_down ? sol.q[1] > 0 : sol.q[1] < 0) << sol.q.transpose();
      if ((q_true[1] > 0) == (b == Branch2R::elbow_down)) {  // the branch q_true lies on
        EXPECT_LE(angle_distance(sol.q, q_true), 1e-7) << sol.q.transpose();
      }
      if (HasFailure()) return;
    }
  }
}

TEST(IkPlanar2R, UnreachableTargetsGiveTheExactDistance) {
  const Robot robot("planar2r");
  const Vector3d direction(std::cos(0.7), std::sin(0.7), 0);
  try {
    ik_planar2r(robot.numeric, (0.5 + 0.0312) * direction.head<2>(), Branch2R::elbow_down);
    FAIL() << "expected UnreachableTarget";
  } catch (const UnreachableTarget& e) {
    EXPECT_NEAR(e.distance, 0.0312, 1e-12);
    EXPECT_NE(std::string(e.what()).find("0.0312 m beyond the outer boundary r = 0.5"),
              std::string::npos)
        << e.what();
  }
  // Unequal links leave a hole of radius |a1 - a2| about the base.
  NumericModel unequal = robot.numeric;
  unequal.links[1].a = 0.15;
  try {
    ik_planar2r(unequal, Vector2d(0, 0.04), Branch2R::elbow_up);
    FAIL() << "expected UnreachableTarget";
  } catch (const UnreachableTarget& e) {
    EXPECT_NEAR(e.distance, 0.06, 1e-12);
    EXPECT_NE(std::string(e.what()).find("0.06 m inside the inner boundary r = 0.1"),
              std::string::npos)
        << e.what();
  }
}

TEST(IkPlanar2R, SingularBoundariesAreFlaggedAndFinite) {
  const Robot robot("planar2r");
  for (Branch2R b : {Branch2R::elbow_down, Branch2R::elbow_up}) {
    SCOPED_TRACE(to_string(b));
    // Outer boundary r = a1 + a2 exactly: arm stretched, q2 = 0.
    IkSolution sol = ik_planar2r(robot.numeric, Vector2d(0.5, 0), b);
    EXPECT_TRUE(sol.q.allFinite());
    EXPECT_EQ(sol.q[1], 0.0);
    EXPECT_TRUE(sol.on_boundary);
    EXPECT_TRUE(sol.near_singular);
    ASSERT_TRUE(sol.boundary_distance.has_value());
    EXPECT_EQ(*sol.boundary_distance, 0.0);
    EXPECT_LE(sol.min_singular_value, 1e-15);
    EXPECT_LE(sol.residual, 1e-15);
    // Just outside, within the tolerance: projected onto the boundary.
    sol = ik_planar2r(robot.numeric, Vector2d(0, 0.5 + 1e-12), b);
    EXPECT_TRUE(sol.q.allFinite());
    EXPECT_TRUE(sol.on_boundary);
    EXPECT_NEAR(*sol.boundary_distance, 1e-12, 1e-15);
    EXPECT_LE(sol.residual, 2e-12);
    // The base (inner boundary r = |a1 - a2| = 0): arm folded, q1 arbitrary.
    sol = ik_planar2r(robot.numeric, Vector2d(0, 0), b);
    EXPECT_TRUE(sol.q.allFinite());
    EXPECT_NEAR(std::abs(sol.q[1]), pi, 1e-15);
    EXPECT_TRUE(sol.on_boundary);
    EXPECT_LE(sol.residual, 1e-15);
    // Inside, away from both boundaries: not flagged.
    sol = ik_planar2r(robot.numeric, Vector2d(0.25, 0), b);
    EXPECT_FALSE(sol.on_boundary);
    EXPECT_FALSE(sol.near_singular);
    EXPECT_NEAR(*sol.boundary_distance, 0.25, 1e-15);
  }
}

// ---------------------------------------------------------------------------------------------
// PUMA first three joints

/// The branch a configuration lies on, from geometry computed by the kernels alone:
/// right arm <=> a positive q2 raises the wrist centre (dz/dq2 > 0); elbow up <=> the elbow
/// (origin of frame 2) lies above the line from the shoulder (origin of frame 1) to the wrist
/// centre, in the arm's vertical plane.
Puma3Branch puma3_branch_of(const Kernels& k, const VectorXd& q) {
  const bool right = k.J(q)(2, 1) > 0;
  VectorXd frames(12 * k.frame_count());
  k.frames(q.data(), frames.data());
  const Vector3d shoulder = frames.segment<3>(0), elbow = frames.segment<3>(12);
  const Vector3d wrist = k.position(q);
  const Vector3d x1 = Eigen::Map<const Eigen::Matrix3d>(frames.data() + 3).col(0);
  // In-plane coordinates: horizontal along x1, vertical along z0.
  const double rho_w = x1.dot(wrist - shoulder), zeta_w = wrist.z() - shoulder.z();
  const double rho_e = x1.dot(elbow - shoulder), zeta_e = elbow.z() - shoulder.z();
  const bool up = zeta_e > zeta_w * rho_e / rho_w;
  if (right) return up ? Puma3Branch::right_up : Puma3Branch::right_down;
  return up ? Puma3Branch::left_up : Puma3Branch::left_down;
}

TEST(IkPuma3, TheThesisPoseIsLeftArm) {
  const Robot robot("puma3");
  EXPECT_EQ(to_string(puma3_branch_of(*robot.kernels, VectorXd::Zero(3))),
            std::string("left-down"));
  const IkSolution sol =
      ik_puma3(robot.numeric, Vector3d(0.864, 0.14909, 0.68072), Puma3Branch::left_down);
  EXPECT_LE(angle_distance(sol.q, VectorXd::Zero(3)), 1e-9) << sol.q.transpose();
}

TEST(IkPuma3, RoundTripsOnAllFourBranchesWithTheirGeometricDefinitions) {
  const Robot robot("puma3");
  RandomStates rs(12);
  int own_branch_checked = 0;
  for (int s = 0; s < targets; ++s) {
    const VectorXd q_true = rs.vector(3);
    const Vector3d x = robot.kernels->position(q_true);
    const Puma3Branch true_branch = puma3_branch_of(*robot.kernels, q_true);
    for (Puma3Branch b : {Puma3Branch::left_up, Puma3Branch::left_down, Puma3Branch::right_up,
                          Puma3Branch::right_down}) {
      SCOPED_TRACE("target " + std::to_string(s) + ", " + to_string(b));
      const IkSolution sol = ik_puma3(robot.numeric, x, b);
      ASSERT_TRUE(sol.q.allFinite());
      EXPECT_LE((robot.kernels->position(sol.q) - x).norm(), position_tol);
      EXPECT_LE(sol.residual, position_tol);
      EXPECT_TRUE(sol.converged);
      EXPECT_EQ(sol.branch, to_string(b));
      if (!sol.near_singular) {
        EXPECT_EQ(puma3_branch_of(*robot.kernels, sol.q), b);
      }
      if (b == true_branch && !sol.near_singular) {
        EXPECT_LE(angle_distance(sol.q, q_true), 1e-7) << sol.q.transpose();
        ++own_branch_checked;
      }
      if (HasFailure()) return;
    }
  }
  EXPECT_GE(own_branch_checked, targets * 99 / 100);
}

TEST(IkPuma3, UnreachableTargetsGiveTheExactDistance) {
  const Robot robot("puma3");
  const auto& l = robot.numeric.links;
  const double h = l[0].d, g = l[1].d, k = l[1].a, L = std::hypot(l[2].a, l[3].d);
  const double outer = std::hypot(g, k + L), inner = std::hypot(g, k - L);
  struct Case {
    Vector3d target;
    double distance;
    const char* words;
  };
  const Case cases[] = {
      {{1.5 * std::cos(1.0), 1.5 * std::sin(1.0), h}, 1.5 - outer, "beyond the outer boundary"},
      {{0, 0, h + 0.3}, g, "inside the cylinder of radius |g| = 0.14909 m"},
      {{-(g + 2e-7), 0, h}, inner - (g + 2e-7), "inside the inner boundary"},
  };
  for (const Case& c : cases) {
    try {
      ik_puma3(robot.numeric, c.target, Puma3Branch::left_up);
      ADD_FAILURE() << "expected UnreachableTarget for " << c.target.transpose();
    } catch (const UnreachableTarget& e) {
      EXPECT_NEAR(e.distance, c.distance, 1e-12) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.words), std::string::npos) << e.what();
    }
  }
  // Above the outer sphere and inside the cylinder: nearest is their intersection circle.
  const Vector3d top(0, 0, h + 1.0);
  try {
    ik_puma3(robot.numeric, top, Puma3Branch::right_down);
    ADD_FAILURE() << "expected UnreachableTarget";
  } catch (const UnreachableTarget& e) {
    EXPECT_NEAR(e.distance, std::hypot(g, 1.0 - (k + L)), 1e-12) << e.what();
  }
}

TEST(IkPuma3, SingularBoundariesAreFlaggedAndFinite) {
  const Robot robot("puma3");
  const auto& l = robot.numeric.links;
  const double h = l[0].d, g = l[1].d;
  // Elbow stretched (f sin q3 - l cos q3 = 0: on the outer sphere) and on the cylinder
  // x² + y² = g² (rho = 0: the arms meet).
  const VectorXd stretched = Vector3d(0.4, -0.9, std::atan2(l[2].a, l[3].d));
  const Vector3d targets_on_boundary[] = {robot.kernels->position(stretched),
                                          Vector3d(g * std::cos(0.3), g * std::sin(0.3), h + 0.5)};
  for (const Vector3d& x : targets_on_boundary)
    for (Puma3Branch b : {Puma3Branch::left_up, Puma3Branch::left_down, Puma3Branch::right_up,
                          Puma3Branch::right_down}) {
      SCOPED_TRACE(std::string(to_string(b)) + " at " + std::to_string(x.x()));
      const IkSolution sol = ik_puma3(robot.numeric, x, b);
      EXPECT_TRUE(sol.q.allFinite());
      EXPECT_TRUE(sol.on_boundary);
      EXPECT_TRUE(sol.near_singular);
      EXPECT_LE(*sol.boundary_distance, 1e-9);
      EXPECT_LE(sol.residual, 1e-9);
    }
}

TEST(IkPuma3, RejectsModelsOfAnotherStructure) {
  const Robot planar("planar2r"), puma("puma3");
  EXPECT_THROW(ik_puma3(planar.numeric, Vector3d(0.3, 0.2, 0.1), Puma3Branch::left_up),
               std::invalid_argument);
  EXPECT_THROW(ik_planar2r(puma.numeric, Vector2d(0.3, 0.2), Branch2R::elbow_up),
               std::invalid_argument);
  NumericModel twisted = puma.numeric;
  twisted.links[1].alpha = 0.1;
  try {
    ik_puma3(twisted, Vector3d(0.5, 0.2, 0.7), Puma3Branch::left_up);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("row 2: expected alpha = 0, got 0.1"), std::string::npos)
        << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Damped least squares on every bundled robot

class IkNumeric : public ::testing::TestWithParam<std::string> {};

TEST_P(IkNumeric, RoundTripsFromANearbyStartWithinTheJointLimits) {
  const Robot robot(GetParam());
  IkOptions options;
  options.limits = joint_limits(robot.model);
  const int n = robot.kernels->dof();
  RandomStates rs(13);
  int total_iterations = 0;
  for (int s = 0; s < targets; ++s) {
    SCOPED_TRACE("target " + std::to_string(s));
    const VectorXd q_true = random_within(rs, options.limits);
    const VectorXd x = task_point(*robot.kernels, robot.model, q_true);
    const VectorXd q0 = q_true + rs.vector(n, 0.2);
    const IkSolution sol = ik_numeric(*robot.kernels, robot.model.task, x, q0, options);
    ASSERT_TRUE(sol.q.allFinite());
    EXPECT_TRUE(sol.converged);
    EXPECT_LE(sol.residual, options.tolerance);
    EXPECT_LE((task_point(*robot.kernels, robot.model, sol.q) - x).norm(), position_tol);
    EXPECT_TRUE((sol.q.array() >= options.limits.lower.array()).all() &&
                (sol.q.array() <= options.limits.upper.array()).all())
        << sol.q.transpose();
    EXPECT_EQ(sol.branch, "numeric");
    total_iterations += sol.iterations;
    if (HasFailure()) return;
  }
  EXPECT_LE(total_iterations, 20 * targets);  // a few per solve from a nearby start
}

INSTANTIATE_TEST_SUITE_P(Bundled, IkNumeric, ::testing::ValuesIn(test::bundled_model_names()));

TEST(IkNumeric, AgreesWithTheClosedFormsFromANearbyStart) {
  const Robot planar("planar2r"), puma("puma3");
  RandomStates rs(14);
  int checked2 = 0, checked3 = 0;
  for (int s = 0; s < targets; ++s) {
    SCOPED_TRACE("target " + std::to_string(s));
    const Vector2d x2 = task_point(*planar.kernels, planar.model, rs.vector(2));
    const Vector3d x3 = puma.kernels->position(rs.vector(3));
    const Branch2R b2 = s % 2 ? Branch2R::elbow_up : Branch2R::elbow_down;
    const Puma3Branch b3 = static_cast<Puma3Branch>(s % 4);
    const IkSolution closed2 = ik_planar2r(planar.numeric, x2, b2);
    const IkSolution closed3 = ik_puma3(puma.numeric, x3, b3);
    // Away from singularities the solutions are isolated and far apart: DLS started near
    // one finds it. (Close to a boundary the branches meet, and a start 0.01 rad away may be
    // nearer the other one.)
    if (closed2.min_singular_value > 5e-3) {
      const IkSolution dls =
          ik_numeric(*planar.kernels, planar.model.task, x2, closed2.q + rs.vector(2, 0.01));
      EXPECT_LE(angle_distance(dls.q, closed2.q), 1e-9) << dls.q.transpose();
      ++checked2;
    }
    if (closed3.min_singular_value > 5e-3) {
      const IkSolution dls =
          ik_numeric(*puma.kernels, puma.model.task, x3, closed3.q + rs.vector(3, 0.01));
      EXPECT_LE(angle_distance(dls.q, closed3.q), 1e-9) << dls.q.transpose();
      ++checked3;
    }
    if (HasFailure()) return;
  }
  EXPECT_GE(checked2, targets * 95 / 100);
  EXPECT_GE(checked3, targets * 95 / 100);
}

TEST(IkNumeric, ProjectsOntoTheLimitsAndFindsTheBranchTheyAllow) {
  const Robot robot("planar2r");
  IkOptions options;
  options.limits = {Vector2d(-pi, 0.1), Vector2d(pi, 3.0)};  // elbow-down only
  const Vector2d x(0.3, 0.2);
  const IkSolution sol = ik_numeric(*robot.kernels, robot.model.task, x, Vector2d(0, -1), options);
  EXPECT_TRUE(sol.converged);
  EXPECT_LE(angle_distance(sol.q, ik_planar2r(robot.numeric, x, Branch2R::elbow_down).q), 1e-8)
      << sol.q.transpose();
}

TEST(IkNumeric, UnreachableTargetsReportTheBestResidual) {
  const Robot robot("panda");
  IkOptions options;
  options.limits = joint_limits(robot.model);
  // Panda reaches at most the sum of its link offsets from the base.
  double reach = 0;
  for (const NumericLink& l : robot.numeric.links) reach += std::hypot(l.a, l.d);
  const VectorXd target = Vector3d(5, 0, 0.3);
  try {
    ik_numeric(*robot.kernels, robot.model.task, target, VectorXd::Zero(7), options);
    FAIL() << "expected UnreachableTarget";
  } catch (const UnreachableTarget& e) {
    EXPECT_GE(e.distance, target.norm() - reach);
    const std::string what = e.what();
    EXPECT_NE(what.find("not reached by damped least squares from 9 starts"), std::string::npos)
        << what;
    EXPECT_NE(what.find("best residual " + std::to_string(e.distance).substr(0, 4)),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("(the target may be outside the workspace or beyond the joint limits)"),
              std::string::npos)
        << what;
  }
  options.require_convergence = false;
  const IkSolution sol =
      ik_numeric(*robot.kernels, robot.model.task, target, VectorXd::Zero(7), options);
  EXPECT_FALSE(sol.converged);
  EXPECT_TRUE(sol.q.allFinite());
  EXPECT_GE(sol.residual, target.norm() - reach);
  EXPECT_TRUE((sol.q.array() >= options.limits.lower.array()).all() &&
              (sol.q.array() <= options.limits.upper.array()).all())
      << sol.q.transpose();
  // Deterministic: the restarts come from a fixed seed.
  const IkSolution again =
      ik_numeric(*robot.kernels, robot.model.task, target, VectorXd::Zero(7), options);
  EXPECT_EQ(again.q, sol.q);
  EXPECT_EQ(again.iterations, sol.iterations);
}

// Targets on which the limited descent from ik_solve's default start used to stall with q1 at
// its 160 degree limit (the first step, at the near-singular mid-range elbow, was huge) and
// report them as possibly outside the workspace; an unconstrained descent from the same start
// reaches each within the limits.
TEST(IkNumeric, ReachesPuma560TargetsThatUsedToStallAtAJointLimit) {
  const Robot robot("puma560");
  const JointLimits limits = joint_limits(robot.model);
  const Vector3d points[] = {
      {0.5, 0.1, 0.3}, {0.4, 0.1, 0.5}, {0.3, 0.3, 0.3}, {0.4, 0.2, 0.2}, {0.6, -0.15, 0.1}};
  for (const Vector3d& x : points) {
    SCOPED_TRACE("target " + std::to_string(x.x()) + ", " + std::to_string(x.y()) + ", " +
                 std::to_string(x.z()));
    const IkSolution sol = ik_solve(robot.model, *robot.kernels, x, "numeric");
    EXPECT_TRUE(sol.converged);
    EXPECT_LE(sol.residual, IkOptions{}.tolerance);
    EXPECT_LE((robot.kernels->position(sol.q) - x).norm(), position_tol);
    EXPECT_TRUE((sol.q.array() >= limits.lower.array()).all() &&
                (sol.q.array() <= limits.upper.array()).all())
        << sol.q.transpose();
    EXPECT_EQ(sol.branch, "numeric");
  }
}

// fk of random configurations within the limits, solved from ik_solve's default start (the
// middle of each joint's range): every converged solution is exact and within the limits, and
// at most 0.5 % of the targets are missed.
class IkDefaultStart : public ::testing::TestWithParam<std::string> {};

TEST_P(IkDefaultStart, ReachesRandomReachableTargetsWithinTheLimits) {
  const Robot robot(GetParam());
  const JointLimits limits = joint_limits(robot.model);
  IkOptions options;
  options.require_convergence = false;
  RandomStates rs(16);
  int converged = 0, total_iterations = 0;
  for (int s = 0; s < targets; ++s) {
    SCOPED_TRACE("target " + std::to_string(s));
    const VectorXd q_true = random_within(rs, limits);
    const VectorXd x = task_point(*robot.kernels, robot.model, q_true);
    const IkSolution sol = ik_solve(robot.model, *robot.kernels, x, "numeric", {}, options);
    ASSERT_TRUE(sol.q.allFinite());
    EXPECT_TRUE((sol.q.array() >= limits.lower.array()).all() &&
                (sol.q.array() <= limits.upper.array()).all())
        << sol.q.transpose();
    if (sol.converged) {
      ++converged;
      EXPECT_LE((task_point(*robot.kernels, robot.model, sol.q) - x).norm(), position_tol);
    }
    total_iterations += sol.iterations;
    if (HasFailure()) return;
  }
  const double rate = static_cast<double>(converged) / targets;
  std::cout << "[ rate     ] " << GetParam() << ": " << converged << "/" << targets
            << " targets reached from the default start, " << total_iterations / targets
            << " iterations per solve on average\n";
  RecordProperty("converged", converged);
  EXPECT_GE(rate, 0.995);
}

INSTANTIATE_TEST_SUITE_P(Bundled, IkDefaultStart, ::testing::Values("puma560", "panda"));

// ---------------------------------------------------------------------------------------------
// Dispatcher and malformed input

TEST(IkSolve, DispatchesByBranchName) {
  const Robot robot("planar2r");
  const VectorXd x = Vector2d(0.2, 0.3);
  const IkSolution closed = ik_solve(robot.model, *robot.kernels, x, "elbow-up");
  EXPECT_EQ(closed.branch, "elbow-up");
  EXPECT_EQ(closed.iterations, 0);
  EXPECT_LT(closed.q[1], 0);
  const IkSolution numeric =
      ik_solve(robot.model, *robot.kernels, x, "numeric", closed.q + Vector2d(0.1, -0.1));
  EXPECT_EQ(numeric.branch, "numeric");
  EXPECT_GT(numeric.iterations, 0);
  EXPECT_LE(angle_distance(numeric.q, closed.q), 1e-8);
  const Robot panda("panda");
  const IkSolution from_default_start =
      ik_solve(panda.model, *panda.kernels, Vector3d(0.4, 0.2, 0.5), "numeric");
  EXPECT_TRUE(from_default_start.converged);
}

TEST(IkSolve, MalformedInputGivesTheDocumentedErrors) {
  const Robot robot("planar2r"), panda("panda");
  const auto message = [](auto&& call) {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("<no std::invalid_argument>");
  };
  const auto contains = [](const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  };
  const double nan = std::nan("");
  EXPECT_PRED2(contains, message([&] {
                 ik_solve(robot.model, *robot.kernels, Vector3d(0.1, 0.2, 0), "elbow-up");
               }),
               "target has 3 entries, expected 2");
  EXPECT_PRED2(contains, message([&] {
                 ik_solve(robot.model, *robot.kernels, Vector2d(0.1, nan), "elbow-up");
               }),
               "target[1] is nan, expected a finite number");
  EXPECT_PRED2(contains, message([&] {
                 ik_solve(robot.model, *robot.kernels, Vector2d(nan, 0.1), "numeric");
               }),
               "target[0] is nan");
  EXPECT_PRED2(contains, message([&] {
                 ik_solve(robot.model, *robot.kernels, Vector2d(0.1, 0.2), "elbow-sideways");
               }),
               "unknown IK branch 'elbow-sideways' for model 'planar2r'; expected one of: "
               "elbow-down, elbow-up, numeric");
  EXPECT_PRED2(contains, message([&] {
                 ik_solve(panda.model, *panda.kernels, Vector3d(0.4, 0.2, 0.5), "left-up");
               }),
               "the PUMA first-three-joint closed form does not fit model 'panda' (expected "
               "standard DH); use "
               "the numeric branch");
  EXPECT_PRED2(contains, message([&] {
                 ik_solve(robot.model, *robot.kernels, Vector2d(0.1, 0.2), "numeric",
                          Vector3d(0, 0, 0));
               }),
               "q0 has 3 entries, expected 2");
  EXPECT_PRED2(contains, message([&] {
                 inverse_velocity(*robot.kernels, Vector2d(0.1, 0.2), Vector3d(1, 2, 3));
               }),
               "ud has 3 entries, expected 2");
  EXPECT_PRED2(contains, message([&] {
                 inverse_acceleration(*robot.kernels, Vector2d(0.1, 0.2), Vector2d(nan, 0),
                                      Vector2d(1, 2));
               }),
               "qd[0] is nan");
}

TEST(IkSolve, AClosedFormSolutionOutsideTheFileLimitsIsAnError) {
  const std::string text = R"(name: limited2r
gravity: [0, -9.81, 0]
task: [x, y]
links:
  - {joint: revolute, a: 0.25, alpha: 0, d: 0, theta: 0, mass: 1, com: [-0.125, 0, 0],
     inertia: [0, 0.005, 0.005], limits: [-3, 3]}
  - {joint: revolute, a: 0.25, alpha: 0, d: 0, theta: 0, mass: 1, com: [-0.125, 0, 0],
     inertia: [0, 0.005, 0.005], limits: [0, 3]}
)";
  const Model model = load_model_text(text, "limited2r.yaml");
  const auto kernels = make_kernels(model, "numeric");
  const VectorXd x = Vector2d(0.2, 0.3);
  EXPECT_GT(ik_solve(model, *kernels, x, "elbow-down").q[1], 0);
  EXPECT_THROW(ik_solve(model, *kernels, x, "elbow-up"), std::out_of_range);
  EXPECT_GT(ik_solve(model, *kernels, x, "numeric", Vector2d(0.5, -0.5)).q[1], 0);
}

// ---------------------------------------------------------------------------------------------
// Inverse velocity and acceleration

class IkRates : public ::testing::TestWithParam<std::string> {};

TEST_P(IkRates, SatisfyTheVelocityAndAccelerationIdentities) {
  const Robot robot(GetParam());
  const Kernels& k = *robot.kernels;
  const int n = k.dof(), m = k.task_rows();
  RandomStates rs(15);
  int checked = 0;
  for (int s = 0; s < 200; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    const VectorXd q = rs.vector(n), ud = rs.vector(m, 1.0), udd = rs.vector(m, 5.0);
    const JointRates v = inverse_velocity(k, q, ud);
    const JointRates a = inverse_acceleration(k, q, v.rates, udd);
    ASSERT_TRUE(v.rates.allFinite() && a.rates.allFinite());
    EXPECT_EQ(v.pseudo_inverse, m != n);
    EXPECT_EQ(a.pseudo_inverse, m != n);
    EXPECT_EQ(v.near_singular, v.min_singular_value < RateOptions{}.singular_threshold);
    if (v.near_singular) continue;  // damped: the identities hold only approximately
    EXPECT_EQ(v.damping, 0.0);
    EXPECT_MATRIX_NEAR(k.J(q) * v.rates, ud, 1e-9);
    EXPECT_MATRIX_NEAR(k.J(q) * a.rates, udd - k.Jdot(q, v.rates) * v.rates, 1e-9);
    ++checked;
    if (HasFailure()) return;
  }
  EXPECT_GE(checked, 190);
}

INSTANTIATE_TEST_SUITE_P(Bundled, IkRates, ::testing::ValuesIn(test::bundled_model_names()));

TEST(IkRates, PandaUsesTheMinimumNormPseudoInverse) {
  const Robot robot("panda");
  const VectorXd q = (VectorXd(7) << 0.1, -0.4, 0.2, -2.0, 0.3, 1.6, 0.5).finished();
  const VectorXd ud = Vector3d(0.1, -0.2, 0.05);
  const JointRates v = inverse_velocity(*robot.kernels, q, ud);
  EXPECT_TRUE(v.pseudo_inverse);
  EXPECT_FALSE(v.near_singular);
  const MatrixXd J = robot.kernels->J(q);
  // Minimum norm: qd lies in the row space of J, qd = Jᵀ (J Jᵀ)⁻¹ ud.
  EXPECT_MATRIX_NEAR(v.rates, J.transpose() * (J * J.transpose()).ldlt().solve(ud), 1e-9);
}

TEST(IkRates, ASingularJacobianIsFlaggedAndDampedNotNaN) {
  const Robot robot("planar2r");
  const VectorXd stretched = Vector2d(0.3, 0.0);  // q2 = 0: det J = 0
  const JointRates v = inverse_velocity(*robot.kernels, stretched, Vector2d(1, 1));
  EXPECT_TRUE(v.rates.allFinite());
  EXPECT_TRUE(v.near_singular);
  EXPECT_LE(v.min_singular_value, 1e-15);
  EXPECT_GT(v.damping, 0);
  const JointRates a =
      inverse_acceleration(*robot.kernels, stretched, Vector2d(1, -1), Vector2d(0, 1));
  EXPECT_TRUE(a.rates.allFinite());
  EXPECT_TRUE(a.near_singular);
}

}  // namespace
}  // namespace dhgen
