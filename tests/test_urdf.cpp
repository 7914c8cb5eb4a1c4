// URDF export (runtime/output/urdf.hpp, dhgen urdf): the file is parsed with urdfdom, the chain
// it describes is rebuilt here with a small FK and a COM-Jacobian mass matrix of its own (no
// DH, no dhgen backend), and FK, M and g are compared with the generated kernels at random
// states, for every bundled robot (both DH conventions, fixed rows, a prismatic joint).
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "backends.hpp"
#include "output/urdf.hpp"
#include "support.hpp"
#include "system/process.hpp"

namespace dhgen {
namespace {

namespace fs = std::filesystem;
using Eigen::Affine3d;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

Affine3d to_affine(const urdf::Pose& pose) {
  Affine3d T = Affine3d::Identity();
  T.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .toRotationMatrix();
  T.translation() = Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

/// The serial chain of a parsed URDF: joints from the root to the single leaf, in order.
struct UrdfChain {
  std::vector<urdf::JointConstSharedPtr> joints;
  std::vector<urdf::LinkConstSharedPtr> links;  // the child of each joint
  int dof = 0;

  explicit UrdfChain(const urdf::ModelInterface& model) {
    urdf::LinkConstSharedPtr link = model.getRoot();
    while (!link->child_joints.empty()) {
      EXPECT_EQ(link->child_joints.size(), 1u) << link->name << ": not a serial chain";
      joints.push_back(link->child_joints.front());
      link = model.getLink(joints.back()->child_link_name);
      links.push_back(link);
      if (joints.back()->type != urdf::Joint::FIXED) ++dof;
    }
  }

  /// Every link's frame in the root frame at q (the joint values in chain order).
  std::vector<Affine3d> frames(const VectorXd& q) const {
    std::vector<Affine3d> out;
    Affine3d T = Affine3d::Identity();
    int k = 0;
    for (const auto& joint : joints) {
      T = T * to_affine(joint->parent_to_joint_origin_transform);
      const Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (joint->type == urdf::Joint::PRISMATIC)
        T = T * Eigen::Translation3d(q(k++) * axis);
      else if (joint->type != urdf::Joint::FIXED)
        T = T * Eigen::AngleAxisd(q(k++), axis);
      out.push_back(T);
    }
    return out;
  }

  /// M = sum_i m_i Jv_iᵀ Jv_i + Jw_iᵀ I_i Jw_i and g = -sum_i m_i Jv_iᵀ g0 (V = -sum m_i g0ᵀ c_i),
  /// with the COM Jacobians of every link built from the joint axes in the root frame.
  void dynamics(const VectorXd& q, const Vector3d& g0, MatrixXd& M, VectorXd& g) const {
    const std::vector<Affine3d> T = frames(q);
    M = MatrixXd::Zero(dof, dof);
    g = VectorXd::Zero(dof);
    for (std::size_t i = 0; i < links.size(); ++i) {
      const auto& inertial = links[i]->inertial;
      if (!inertial) continue;
      const Affine3d com_frame = T[i] * to_affine(inertial->origin);
      const Vector3d c = com_frame.translation();
      Matrix3d I;
      I << inertial->ixx, inertial->ixy, inertial->ixz, inertial->ixy, inertial->iyy, inertial->iyz,
          inertial->ixz, inertial->iyz, inertial->izz;
      const Matrix3d I_root = com_frame.linear() * I * com_frame.linear().transpose();
      MatrixXd Jv = MatrixXd::Zero(3, dof), Jw = MatrixXd::Zero(3, dof);
      for (std::size_t j = 0, k = 0; j <= i; ++j) {
        if (joints[j]->type == urdf::Joint::FIXED) continue;
        const Vector3d axis =
            T[j].linear() * Vector3d(joints[j]->axis.x, joints[j]->axis.y, joints[j]->axis.z);
        if (joints[j]->type == urdf::Joint::PRISMATIC) {
          Jv.col(k) = axis;
        } else {
          Jv.col(k) = axis.cross(c - T[j].translation());
          Jw.col(k) = axis;
        }
        ++k;
      }
      M += inertial->mass * Jv.transpose() * Jv + Jw.transpose() * I_root * Jw;
      g -= inertial->mass * Jv.transpose() * g0;
    }
  }
};

urdf::ModelInterfaceSharedPtr parse(const std::string& text) {
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model) ADD_FAILURE() << "urdfdom could not parse:\n" << text;
  return model;
}

class UrdfRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(UrdfRoundTrip, ParsedChainMatchesTheGeneratedKernels) {
  const Model model = load_model(test::robot_path(GetParam()));
  const auto parsed = parse(urdf(model));
  ASSERT_TRUE(parsed);
  EXPECT_EQ(parsed->getName(), model.name);
  const UrdfChain chain(*parsed);
  ASSERT_EQ(chain.dof, model.dof());
  ASSERT_EQ(chain.joints.size(), model.links.size() + 1);  // + the end link's fixed joint

  // Joint types and limits as the model file states them.
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    const Link& link = model.links[i];
    const auto& joint = chain.joints[i];
    EXPECT_EQ(joint->child_link_name, link.name);
    const int expected = link.joint == JointType::fixed       ? urdf::Joint::FIXED
                         : link.joint == JointType::prismatic ? urdf::Joint::PRISMATIC
                         : link.q_min                         ? urdf::Joint::REVOLUTE
                                                              : urdf::Joint::CONTINUOUS;
    EXPECT_EQ(joint->type, expected) << link.name;
    if (link.q_min && link.joint != JointType::fixed) {
      ASSERT_TRUE(joint->limits);
      EXPECT_EQ(joint->limits->lower, *link.q_min);
      EXPECT_EQ(joint->limits->upper, *link.q_max);
    }
  }

  const NumericModel numeric = evaluate_model(model);
  const auto kernels = make_kernels(model, "generated");
  test::RandomStates rs(17);
  for (int s = 0; s < 100; ++s) {
    const VectorXd q = rs.vector(model.dof(), 2.0);
    const Affine3d end = chain.frames(q).back();
    EXPECT_MATRIX_NEAR(end.translation(), kernels->position(q), 1e-10);
    EXPECT_MATRIX_NEAR(end.linear(), kernels->orientation(q), 1e-10);
    MatrixXd M;
    VectorXd g;
    chain.dynamics(q, numeric.gravity, M, g);
    // URDF has no motors: the parsed chain's M lacks the rotor inertias G^2 Jm.
    MatrixXd rotors = MatrixXd::Zero(model.dof(), model.dof());
    for (int j = 0, i = 0; i < static_cast<int>(numeric.links.size()); ++i)
      if (numeric.links[i].joint != JointType::fixed) {
        rotors(j, j) = numeric.links[i].G * numeric.links[i].G * numeric.links[i].Jm;
        ++j;
      }
    EXPECT_MATRIX_NEAR(M + rotors, kernels->M(q), 1e-10);
    EXPECT_MATRIX_NEAR(g, kernels->g(q), 1e-10);
  }
}

INSTANTIATE_TEST_SUITE_P(EveryBundledRobot, UrdfRoundTrip,
                         ::testing::ValuesIn(test::bundled_model_names()));

TEST(Urdf, NamedParametersAreEvaluated) {
  const Model model = load_model(test::robot_path("planar2r"));
  const auto parsed = parse(urdf(model, {0.4, 0.3, 2.0, 3.0}));
  ASSERT_TRUE(parsed);
  const auto elbow = parsed->getLink("elbow");
  EXPECT_EQ(elbow->inertial->mass, 3.0);
  EXPECT_DOUBLE_EQ(elbow->inertial->origin.position.x, 0.15);  // mid-link
  EXPECT_DOUBLE_EQ(parsed->getJoint("elbow_joint")->parent_to_joint_origin_transform.position.x,
                   0.4);
}

TEST(Urdf, PrismaticJointWithoutLimitsIsAnError) {
  const Model model = load_model_text(R"(name: slider
convention: standard
gravity: [0, 0, -9.81]
task: [x, y, z]
links:
  - joint: prismatic
    a: 0
    alpha: 0
    d: 0
    theta: 0
    mass: 1
    com: [0, 0, 0]
    inertia: [0.01, 0.01, 0.01]
)",
                                      "slider.yaml");
  try {
    urdf(model);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "urdf: row 1 ('link1') is prismatic without limits, which URDF "
                 "requires: add limits: [min, max] to the model file");
  }
}

TEST(Urdf, CommandWritesTheFile) {
  const fs::path file =
      fs::temp_directory_path() / ("dhgen-urdf-" + std::to_string(::getpid()) + ".urdf");
  fs::remove(file);
  ASSERT_TRUE(run_process({DHGEN_BINARY, "urdf", "puma560", "-o", file.string()}).ok());
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), urdf(load_model(test::robot_path("puma560"))));
  fs::remove(file);
}

}  // namespace
}  // namespace dhgen
