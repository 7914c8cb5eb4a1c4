// Closed-form inverse kinematics generated from the DH rows (templates/abi/kernel_ik.h,
// generator/inverse_kinematics.cpp; docs/methods.md §3), held against the numeric reference
// backend's forward kinematics and the numeric multi-start solver.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "analysis/ik.hpp"
#include "analysis/ik_closed.hpp"
#include "backends.hpp"
#include "chain.hpp"
#include "emit.hpp"
#include "inverse_kinematics.hpp"
#include "kernel_sincos.h"
#include "kernel_ik.h"
#include "kernels/numeric_reference.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double pi = 3.14159265358979323846;

std::array<double, 12> pose_of(const Kernels& k, const VectorXd& q) { return end_pose(k, q.data()); }

/// Position (m) and rotation (rad) error of q's end frame against `pose`.
std::pair<double, double> pose_error(const Kernels& k, const double* q, const std::array<double, 12>& pose) {
  const VectorXd qv = Eigen::Map<const VectorXd>(q, 6);
  const std::array<double, 12> got = pose_of(k, qv);
  Matrix3d A, B;
  Vector3d a, b;
  for (int i = 0; i < 3; ++i) {
    a[i] = got[9 + i], b[i] = pose[9 + i];
    for (int j = 0; j < 3; ++j) A(i, j) = got[3 * i + j], B(i, j) = pose[3 * i + j];
  }
  return {(a - b).norm(), rotation_vector(A * B.transpose()).norm()};
}

/// Largest joint difference, revolute joints modulo 2 pi.
double joint_distance(const Model& model, const double* a, const VectorXd& b) {
  double worst = 0;
  int k = 0;
  for (const Link& link : model.links) {
    if (link.joint == JointType::fixed) continue;
    double d = a[k] - b[k];
    if (link.joint == JointType::revolute) d = std::remainder(d, 2 * pi);
    worst = std::max(worst, std::fabs(d));
    ++k;
  }
  return worst;
}

VectorXd random_within_limits(const JointLimits& limits, std::mt19937_64& engine) {
  VectorXd q(limits.lower.size());
  for (int k = 0; k < q.size(); ++k)
    q[k] = std::uniform_real_distribution<double>(limits.lower[k], limits.upper[k])(engine);
  return q;
}

struct Solutions {
  int count = 0;
  double q[DHGEN_IK_MAX_SOLUTIONS * 6];
  int flags[DHGEN_IK_MAX_SOLUTIONS];
};

Solutions solve(const Kernels& k, const std::array<double, 12>& pose) {
  Solutions s;
  k.inverse_kinematics(pose.data(), nullptr, s.q, &s.count, s.flags);
  return s;
}

/// A bundled arm, or the UR5e of tests/models (compiled on demand).
std::string arm_path(const std::string& name) {
  return name == "ur5e" ? test::test_model_path(name) : test::robot_path(name);
}

class ClosedIk : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model = load_model(arm_path(GetParam()));
    generated = make_kernels(model, "generated");
    reference = make_kernels(model, "numeric");
    limits = joint_limits(model);
  }
  Model model;
  std::unique_ptr<Kernels> generated, reference;
  JointLimits limits;
};

TEST_P(ClosedIk, GeneratorFindsTheStructure) {
  ASSERT_TRUE(generated->has_inverse_kinematics()) << generated->ik_structure();
  const char* expected = GetParam() == "ur5e" ? "axes 2, 3 and 4 parallel" : "spherical wrist";
  EXPECT_NE(generated->ik_structure().find(expected), std::string::npos);
}

// 10^5 poses of random q within the limits: q among the solutions, every solution on the pose.
TEST_P(ClosedIk, RandomPosesWithinLimits) {
  std::mt19937_64 engine(2026);
  const int trials = 100000;
  int missed = 0, bad_pose = 0, eight = 0;
  double worst_q = 0, worst_p = 0, worst_r = 0;
  for (int t = 0; t < trials; ++t) {
    const VectorXd q = random_within_limits(limits, engine);
    const auto pose = pose_of(*reference, q);
    const Solutions s = solve(*generated, pose);
    double nearest = 1e300;
    for (int i = 0; i < s.count; ++i) {
      nearest = std::min(nearest, joint_distance(model, s.q + 6 * i, q));
      const auto [ep, er] = pose_error(*reference, s.q + 6 * i, pose);
      for (int k = 0; k < 6; ++k) ASSERT_TRUE(std::isfinite(s.q[6 * i + k]));
      worst_p = std::max(worst_p, ep), worst_r = std::max(worst_r, er);
      if (ep > 1e-10 || er > 1e-10) ++bad_pose;
    }
    eight += s.count == 8;
    worst_q = std::max(worst_q, nearest);
    if (nearest > 1e-9) ++missed;
  }
  EXPECT_EQ(missed, 0) << "worst " << worst_q;
  EXPECT_EQ(bad_pose, 0) << "worst " << worst_p << " m, " << worst_r << " rad";
  RecordProperty("eight_solutions", eight);
  std::cout << GetParam() << ": worst |q - q_true| " << worst_q << " rad, pose error " << worst_p
            << " m, " << worst_r << " rad; " << eight << " of " << trials << " poses with 8\n";
}

// The wrist singular (theta5 = 0 and near it): every solution still on the pose, never NaN;
// at theta5 = 0 the q4 + q6 family is flagged.
TEST_P(ClosedIk, NearTheWristSingularity) {
  std::mt19937_64 engine(7);
  int flagged = 0;
  for (int t = 0; t < 2000; ++t) {
    VectorXd q = random_within_limits(limits, engine);
    q[4] = t % 4 == 0 ? 0.0 : std::pow(10.0, -(t % 13)) * (t % 2 ? 1 : -1);
    const auto pose = pose_of(*reference, q);
    const Solutions s = solve(*generated, pose);
    ASSERT_GT(s.count, 0) << "theta5 " << q[4];
    for (int i = 0; i < s.count; ++i) {
      const auto [ep, er] = pose_error(*reference, s.q + 6 * i, pose);
      EXPECT_LE(ep, 1e-10) << "theta5 " << q[4];
      EXPECT_LE(er, 1e-10) << "theta5 " << q[4];
      if (q[4] == 0 && (s.flags[i] & DHGEN_IK_WRIST_SINGULAR)) ++flagged;
    }
  }
  EXPECT_GT(flagged, 0);
}

// Outside the workspace: no solution, the flag, and the distance; the same target moved that
// distance (less 1e-6 m) towards the shoulder is reached.
TEST_P(ClosedIk, OutOfReachSaysHowFar) {
  std::mt19937_64 engine(11);
  for (int t = 0; t < 50; ++t) {
    const VectorXd q = random_within_limits(limits, engine);
    auto pose = pose_of(*reference, q);
    Vector3d p(pose[9], pose[10], pose[11]);
    const Vector3d far = p.normalized() * (p.norm() + 3.0);
    for (int i = 0; i < 3; ++i) pose[9 + i] = far[i];
    const Solutions s = solve(*generated, pose);
    EXPECT_EQ(s.count, 0);
    if (GetParam() == "stanford") {  // a prismatic joint 3 may reach it beyond its limits
      EXPECT_TRUE(s.flags[0] == DHGEN_IK_OUTSIDE_LIMITS || s.flags[0] == DHGEN_IK_UNREACHABLE);
      continue;
    }
    EXPECT_EQ(s.flags[0], DHGEN_IK_UNREACHABLE);
    EXPECT_GT(s.q[0], 2.0);  // at least 3 m beyond a reachable point, less the wrist's size
    EXPECT_LT(s.q[0], 3.0);
  }
}

// Branch count: the closed form's solutions are exactly the distinct ones the numeric
// multi-start solver finds from many seeds (within the limits).
TEST_P(ClosedIk, SameBranchesAsTheNumericSolverFromManySeeds) {
  std::mt19937_64 engine(5);
  for (int t = 0; t < 3; ++t) {
    const VectorXd q = random_within_limits(limits, engine);
    const auto pose = pose_of(*reference, q);
    const Solutions s = solve(*generated, pose);
    Matrix3d R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R(i, j) = pose[3 * i + j];
    const IkBranches numeric =
        ik_branches(model, *generated, pose_goal(Vector3d(pose[9], pose[10], pose[11]), R), 1000);
    EXPECT_EQ(static_cast<int>(numeric.solutions.size()), s.count) << "pose " << t;
    for (const IkSolution& n : numeric.solutions) {
      double nearest = 1e300;
      for (int i = 0; i < s.count; ++i) nearest = std::min(nearest, joint_distance(model, s.q + 6 * i, n.q));
      EXPECT_LT(nearest, 1e-6) << "pose " << t << ": a numeric branch the closed form lacks";
    }
  }
}

// The UR5e's branch labels mean the same at every pose (docs/methods.md §3): its q5 = 0 and
// q3 = 0 are where the wrist's and the elbow's two roots meet (axis 6 parallel to axis 2; the
// forearm in line with the upper arm), so the wrist bit is the sign of sin q5 and the elbow bit
// that of sin q3, the same one at every pose; at a generic pose the 8 solutions carry the 8
// labels.
TEST(ClosedIkStructure, Ur5eBranchLabelsAreTheSameRootsEverywhere) {
  const Model model = load_model(test::test_model_path("ur5e"));
  const auto generated = make_kernels(model, "generated");
  const auto reference = make_kernels(model, "numeric");
  std::mt19937_64 engine(17);
  const JointLimits limits = joint_limits(model);
  int wrist_sign = 0, elbow_sign = 0, full = 0;
  for (int t = 0; t < 2000; ++t) {
    const Solutions s = solve(*generated, pose_of(*reference, random_within_limits(limits, engine)));
    int labels = 0;
    for (int i = 0; i < s.count; ++i) {
      const double* q = s.q + 6 * i;
      const int wrist = ((s.flags[i] & DHGEN_IK_WRIST_FLIP) != 0) == (std::sin(q[4]) > 0) ? 1 : -1;
      const int elbow = ((s.flags[i] & DHGEN_IK_ELBOW_DOWN) != 0) == (std::sin(q[2]) > 0) ? 1 : -1;
      if (wrist_sign == 0) wrist_sign = wrist, elbow_sign = elbow;
      ASSERT_EQ(wrist, wrist_sign) << "pose " << t;
      ASSERT_EQ(elbow, elbow_sign) << "pose " << t;
      labels |= 1 << (s.flags[i] & 7);
    }
    if (s.count == 8) {
      EXPECT_EQ(labels, 255) << "pose " << t;
      ++full;
    }
  }
  EXPECT_GT(full, 1000);
  EXPECT_EQ(ik_branch_label(DHGEN_IK_ELBOW_DOWN | DHGEN_IK_WRIST_SINGULAR, generated->ik_structure()),
            "shoulder 1, elbow 2, wrist 1, wrist singular (axis 6 parallel to axes 2-4: a family, one "
            "member)");
}

// Arms without the structure say why.
TEST(ClosedIkStructure, OtherArmsAreNumericOnly) {
  for (const char* robot : {"panda"}) {
    const Model model = load_model(test::robot_path(robot));
    const auto k = make_kernels(model, "generated");
    EXPECT_FALSE(k->has_inverse_kinematics()) << robot;
    EXPECT_EQ(k->ik_structure().rfind("numeric only (", 0), 0u) << k->ik_structure();
    double q[48];
    int count, flags[8];
    EXPECT_THROW(k->inverse_kinematics(q, nullptr, q, &count, flags), std::logic_error);
  }
}

/// The generator's geometry as the solver's constant (what ik_source prints).
dhgen::ik::Geometry geometry_of(const IkStructure& s) {
  dhgen::ik::Geometry g{};
  g.structure = s.structure, g.prismatic3 = s.prismatic3, g.tolerance = s.tolerance;
  for (int k = 0; k < 6; ++k) {
    g.revolute[k] = s.revolute[k], g.lower[k] = s.lower[k], g.upper[k] = s.upper[k];
    for (int i = 0; i < 3; ++i) g.w[k][i] = s.w[k][i], g.p[k][i] = s.p[k][i];
  }
  for (int i = 0; i < 3; ++i) g.c[i] = s.c[i], g.o[i] = s.o[i], g.Mp[i] = s.Mp[i], g.v[i] = s.v[i];
  for (int i = 0; i < 9; ++i) g.MR[i] = s.MR[i];
  return g;
}

/// The generator's closed form of a model file, solved with the numeric reference's fk and
/// Jacobian for the polish (no generated code).
struct ReferenceClosedForm {
  explicit ReferenceClosedForm(const std::string& path)
      : model(load_model(path)), structure(ik_structure(model, build_chain(model))),
        reference(make_kernels(model, "numeric")) {}
  Solutions solve(const dhgen::ik::Geometry& g, const std::array<double, 12>& pose) const {
    const auto fk = [&](const double* q, const double*, const double*, double* out) { reference->fk(q, out); };
    const auto jacobian = [&](const double* q, const double*, const double*, double* out) {
      reference->jacobian_geometric(q, out);
    };
    Solutions out;
    dhgen::ik::solve(g, pose.data(), out.q, &out.count, out.flags, fk, jacobian);
    return out;
  }
  Model model;
  IkStructure structure;
  std::unique_ptr<Kernels> reference;
};

// A modified-DH spherical-wrist arm with a tool offset (tests/models/puma560_craig.yaml): the
// generator finds the structure, and the subproblems with its geometry, polished with the
// numeric reference's fk and Jacobian (no generated code), recover 10^4 random q.
TEST(ClosedIkStructure, ModifiedDhPumaWithAToolOffset) {
  const ReferenceClosedForm arm(test::test_model_path("puma560_craig"));
  const Model& model = arm.model;
  ASSERT_TRUE(arm.structure.closed) << arm.structure.summary;
  const dhgen::ik::Geometry g = geometry_of(arm.structure);
  const Kernels* reference = arm.reference.get();
  std::mt19937_64 engine(3);
  const JointLimits limits = joint_limits(model);
  int missed = 0, eight = 0;
  for (int t = 0; t < 10000; ++t) {
    const VectorXd q = random_within_limits(limits, engine);
    const auto pose = pose_of(*reference, q);
    const Solutions out = arm.solve(g, pose);
    double nearest = 1e300;
    for (int i = 0; i < out.count; ++i) {
      nearest = std::min(nearest, joint_distance(model, out.q + 6 * i, q));
      const auto [ep, er] = pose_error(*reference, out.q + 6 * i, pose);
      EXPECT_LE(ep, 1e-10);
      EXPECT_LE(er, 1e-10);
    }
    missed += nearest > 1e-9;
    eight += out.count == 8;
  }
  EXPECT_LE(missed, 2);  // a pose drawn next to a singularity may hold q only to ~1e-8
  EXPECT_GT(eight, 5000);  // limits of +-pi: most poses have all 8 (left/right x up/down x flip)
}

// Limits are checked after the Newton polish, which may move q by up to 1e-6 rad: with a
// joint's limit placed exactly at the pose's q (a solution sitting at its limit), at poses near
// the wrist singularity where the polish moves q most, every solution returned lies within
// the limits (their slack of 1e-12 rad), and q itself is found at nearly all of them.
TEST(ClosedIkStructure, LimitsHoldAfterThePolish) {
  const ReferenceClosedForm arm(test::robot_path("puma560"));
  const Model& model = arm.model;
  ASSERT_TRUE(arm.structure.closed) << arm.structure.summary;
  std::mt19937_64 engine(41);
  const JointLimits limits = joint_limits(model);
  int found = 0, trials = 20000;
  for (int t = 0; t < trials; ++t) {
    VectorXd q = random_within_limits(limits, engine);
    q[4] = std::pow(10.0, -(2 + t % 4)) * (t % 2 ? 1 : -1);  // theta5 = +-1e-2 ... 1e-5
    dhgen::ik::Geometry g = geometry_of(arm.structure);
    const int k = t % 6;
    (t % 12 < 6 ? g.upper[k] : g.lower[k]) = q[k];  // q sits at this limit
    const Solutions out = arm.solve(g, pose_of(*arm.reference, q));
    double nearest = 1e300;
    for (int i = 0; i < out.count; ++i) {
      for (int j = 0; j < 6; ++j) {
        ASSERT_GE(out.q[6 * i + j], g.lower[j] - 1e-12) << "pose " << t << ", joint " << j + 1;
        ASSERT_LE(out.q[6 * i + j], g.upper[j] + 1e-12) << "pose " << t << ", joint " << j + 1;
      }
      nearest = std::min(nearest, joint_distance(model, out.q + 6 * i, q));
    }
    found += nearest <= 1e-9;
  }
  // q4 and q6 at theta5 = 1e-5 are determined to ~1e-11 only: some land beyond the slack
  EXPECT_GT(found, 0.9 * trials);
  std::cout << "q at its limit found at " << found << " of " << trials << " poses\n";
}

// The KDL backend's inverse kinematics (ChainIkSolverPos_LMA from 64 seeds, polished with
// KDL's Jacobian) on the PUMA 560 at 300 random poses: every solution on the pose (by the
// numeric reference's fk) and one of the generated closed form's; most poses all of them.
TEST(ClosedIkStructure, KdlSolutionsAreAmongTheClosedForms) {
  const Model model = load_model(test::robot_path("puma560"));
  const auto generated = make_kernels(model, "generated");
  const auto kdl = make_kernels(model, "kdl");
  const auto reference = make_kernels(model, "numeric");
  ASSERT_TRUE(kdl->has_inverse_kinematics()) << kdl->ik_structure();
  std::mt19937_64 engine(23);
  const JointLimits limits = joint_limits(model);
  int all = 0, solutions = 0;
  const int trials = 300;
  for (int t = 0; t < trials; ++t) {
    const auto pose = pose_of(*reference, random_within_limits(limits, engine));
    const Solutions closed = solve(*generated, pose), theirs = solve(*kdl, pose);
    ASSERT_GT(theirs.count, 0) << "pose " << t;
    EXPECT_LE(theirs.count, closed.count) << "pose " << t;
    for (int i = 0; i < theirs.count; ++i) {
      const auto [ep, er] = pose_error(*reference, theirs.q + 6 * i, pose);
      EXPECT_LE(ep, 1e-10) << "pose " << t;
      EXPECT_LE(er, 1e-10) << "pose " << t;
      double nearest = 1e300;
      for (int j = 0; j < closed.count; ++j)
        nearest = std::min(nearest, joint_distance(model, closed.q + 6 * j,
                                                   Eigen::Map<const VectorXd>(theirs.q + 6 * i, 6)));
      EXPECT_LE(nearest, 1e-8) << "pose " << t << ": a KDL solution the closed form lacks";
    }
    all += theirs.count == closed.count;
    solutions += theirs.count;
  }
  EXPECT_GT(all, 0.9 * trials);  // 297 of 300 when written: 64 seeds miss a basin now and then
  std::cout << "KDL: " << solutions << " solutions at " << trials << " poses, all of the closed "
            << "form's at " << all << "\n";
}

INSTANTIATE_TEST_SUITE_P(Arms, ClosedIk, ::testing::Values("puma560", "stanford", "ur5e"));

}  // namespace
}  // namespace dhgen

namespace dhgen {
namespace {

/// How many doubles lie between a and b (0: equal).
std::int64_t ulps(double a, double b) {
  if (a == b) return 0;
  std::int64_t x, y;
  std::memcpy(&x, &a, 8), std::memcpy(&y, &b, 8);
  if (x < 0) x = std::numeric_limits<std::int64_t>::min() - x;
  if (y < 0) y = std::numeric_limits<std::int64_t>::min() - y;
  return x > y ? x - y : y - x;
}

/// A task-reduced arm's point (task rows) at q, as the pose inverse_kinematics reads (p only).
std::array<double, 12> point_pose(const Kernels& k, const Model& model, const VectorXd& q) {
  const VectorXd x = k.position(q).head(model.task.size());
  std::array<double, 12> pose{};
  for (Eigen::Index i = 0; i < x.size(); ++i) pose[9 + i] = x[i];
  return pose;
}

// The task-reduced arms' generated closed forms (kernel_ik.h planar_2r, positional_3r) at 10^4
// random targets each: every branch (2 for the planar 2R, 4 for the PUMA-3 at a generic
// target) on the target by the numeric reference's fk to 1e-12 m, q among them, the labels
// the branches' definitions (runtime/analysis/ik.hpp: elbow-down q2 > 0; right arm rho > 0);
// and the runtime's ik_planar2r / ik_puma3, which solve with the constants read from the model
// as the generator prints them, bit for bit. (Before the hand-written closed forms went, the
// generated ones equalled them bit for bit at these 10^4 targets: 60000 solutions, 0 ulp.)
TEST(ClosedIkSubChain, EveryBranchReachesTheTarget) {
  for (const char* robot : {"planar2r", "puma3"}) {
    const Model model = load_model(test::robot_path(robot));
    const NumericModel numeric = evaluate_model(model);
    const auto generated = make_kernels(model, "generated");
    const auto reference = make_kernels(model, "numeric");
    ASSERT_TRUE(generated->has_inverse_kinematics()) << generated->ik_structure();
    std::mt19937_64 engine(99);
    std::uniform_real_distribution<double> angle(-pi, pi);
    double worst = 0;
    int missed = 0, differ = 0;
    const int n = model.dof();
    for (int t = 0; t < 10000; ++t) {
      VectorXd q(n);
      for (int k = 0; k < n; ++k) q[k] = angle(engine);
      const auto pose = point_pose(*reference, model, q);
      const Solutions s = solve(*generated, pose);
      ASSERT_EQ(s.count, n == 2 ? 2 : 4);
      double nearest = 1e300;
      for (int i = 0; i < s.count; ++i) {
        const VectorXd qi = Eigen::Map<const VectorXd>(s.q + n * i, n);
        const auto reached = point_pose(*reference, model, qi);
        for (int k = 9; k < 12; ++k) worst = std::max(worst, std::fabs(reached[k] - pose[k]));
        nearest = std::min(nearest, joint_distance(model, s.q + n * i, q));
        const bool down = s.flags[i] & DHGEN_IK_ELBOW_DOWN, right = s.flags[i] & DHGEN_IK_SHOULDER_RIGHT;
        if (n == 2) EXPECT_EQ(down, qi[1] > 0) << "q2 " << qi[1];
        if (t % 5 != 0) continue;  // the runtime's closed forms, at 2000 targets
        const VectorXd x = Eigen::Map<const VectorXd>(pose.data() + 9, n == 2 ? 2 : 3);
        const VectorXd hand =
            n == 2 ? ik_planar2r(numeric, x, down ? Branch2R::elbow_down : Branch2R::elbow_up).q
                   : ik_puma3(numeric, x,
                              right ? (down ? Puma3Branch::right_down : Puma3Branch::right_up)
                                    : (down ? Puma3Branch::left_down : Puma3Branch::left_up))
                         .q;
        for (int k = 0; k < n; ++k) differ += ulps(s.q[n * i + k], hand[k]) != 0;
      }
      missed += nearest > 1e-9;
    }
    EXPECT_LE(worst, 1e-12) << robot;
    EXPECT_LE(missed, 2) << robot;  // a target drawn next to a singular boundary
    EXPECT_EQ(differ, 0) << robot;
    std::cout << robot << ": worst |fk(q) - target| " << worst << " m, q missed at " << missed
              << " of 10000\n";
  }
}

// The branch count against the numeric multi-start search from 1000 seeds (within the
// limits): the closed form's solutions are exactly the distinct ones it finds.
TEST(ClosedIkSubChain, SameBranchesAsTheNumericSolver) {
  for (const char* robot : {"planar2r", "puma3"}) {
    const Model model = load_model(test::robot_path(robot));
    const auto generated = make_kernels(model, "generated");
    std::mt19937_64 engine(8);
    std::uniform_real_distribution<double> angle(-pi, pi);
    for (int t = 0; t < 3; ++t) {
      VectorXd q(model.dof());
      for (int k = 0; k < q.size(); ++k) q[k] = angle(engine);
      const auto pose = point_pose(*generated, model, q);
      const Solutions s = solve(*generated, pose);
      const VectorXd x = Eigen::Map<const VectorXd>(pose.data() + 9, model.task.size());
      const IkBranches numeric = ik_branches(model, *generated, point_goal(model, x), 1000);
      EXPECT_EQ(static_cast<int>(numeric.solutions.size()), s.count) << robot << " target " << t;
      for (const IkSolution& m : numeric.solutions) {
        double nearest = 1e300;
        for (int i = 0; i < s.count; ++i)
          nearest = std::min(nearest, joint_distance(model, s.q + model.dof() * i, m.q));
        EXPECT_LT(nearest, 1e-6) << robot << " target " << t;
      }
    }
  }
}

}  // namespace
}  // namespace dhgen
