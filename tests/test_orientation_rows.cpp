// Task rows with orientation (wx, wy, wz: the angular rows of the geometric Jacobian): the
// task Jacobian and its rate from the generator, the numeric reference and KDL; the
// translational, rotational and combined ellipsoids of the ellipse report (docs/methods.md §3, §5).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "analysis/manipulability.hpp"
#include "chain.hpp"
#include "derive.hpp"
#include "kernels/kdl_backend.hpp"
#include "kernels/numeric_reference.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// The bundled PUMA 560 with its task line replaced.
Model puma560_with_task(const std::string& task) {
  std::string text = test::read_text(test::robot_path("puma560"));
  const std::string line = "task: [x, y, z]";
  const auto at = text.find(line);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, line.size(), "task: " + task);
  return load_model_text(text, "puma560_task.yaml");
}

/// A spherical wrist (three revolute axes through one point, standard DH alpha = -pi/2, pi/2, 0)
/// with a tool offset `tool` along the last axis, and the given task rows.
Model wrist(const std::string& task, double tool) {
  const std::string link =
      "    a: 0\n    theta: 0\n    mass: 1\n    com: [0, 0, 0.05]\n"
      "    inertia: [0.01, 0.012, 0.008]\n";
  return load_model_text("name: wrist\nconvention: standard\ngravity: [0, 0, -9.81]\ntask: " + task +
                             "\nlinks:\n"
                             "  - joint: revolute\n    alpha: -pi/2\n    d: 0\n" + link +
                             "  - joint: revolute\n    alpha: pi/2\n    d: 0\n" + link +
                             "  - joint: revolute\n    alpha: 0\n    d: " + std::to_string(tool) +
                             "\n" + link,
                         "wrist.yaml");
}

/// The generator's program of kernel `name` evaluated at (q, qd), rows x cols.
MatrixXd generated(const Chain& chain, const KernelProgram& k, const VectorXd& q,
                   const VectorXd& qd) {
  SymbolValues values;
  for (std::size_t i = 0; i < chain.in.params.size(); ++i)
    values[chain.in.params[i]] = chain.in.param_values[i];
  for (std::size_t i = 0; i < chain.in.q.size(); ++i) {
    values[chain.in.q[i]] = q[i];
    values[chain.in.qd[i]] = qd[i];
  }
  const std::vector<double> out = evaluate(k.program, values);
  return Eigen::Map<const MatrixXd>(out.data(), k.rows, k.cols);
}

TEST(OrientationRows, LoaderReadsAngularRows) {
  EXPECT_EQ(puma560_with_task("[x, y, z, wx, wy, wz]").task,
            (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(puma560_with_task("[x, y, z, wz]").task, (std::vector<int>{0, 1, 2, 5}));
  EXPECT_THROW(puma560_with_task("[x, y, z, wq]"), ModelError);
}

// The three backends hold the same six rows (and a subset) at random states, J̇ included, and
// J̇ matches central differences of J along qd.
TEST(OrientationRows, TaskJacobianAgreesAcrossBackends) {
  for (const std::string task : {"[x, y, z, wx, wy, wz]", "[x, z, wy, wz]"}) {
    const Model model = puma560_with_task(task);
    const Chain chain = build_chain(model);
    const KernelProgram J_program = derive_kernel(chain, "jacobian");
    const KernelProgram Jdot_program = derive_kernel(chain, "jacobian_dot");
    ASSERT_EQ(J_program.rows, static_cast<int>(model.task.size()));
    const NumericReference numeric(model);
    const KdlKernels kdl(evaluate_model(model));
    test::RandomStates random(611);
    for (int trial = 0; trial < 10; ++trial) {
      const VectorXd q = random.vector(6), qd = random.vector(6, 2.0);
      const MatrixXd J = numeric.J(q), Jdot = numeric.Jdot(q, qd), G = kdl.Jgeo(q);
      ASSERT_EQ(J.rows(), static_cast<Eigen::Index>(model.task.size()));
      for (std::size_t r = 0; r < model.task.size(); ++r)  // KDL's geometric Jacobian's rows
        EXPECT_MATRIX_NEAR(J.row(r), G.row(model.task[r]), 1e-10);
      EXPECT_MATRIX_NEAR(generated(chain, J_program, q, qd), J, 1e-10);
      EXPECT_MATRIX_NEAR(kdl.J(q), J, 1e-10);
      EXPECT_MATRIX_NEAR(generated(chain, Jdot_program, q, qd), Jdot, 1e-10);
      EXPECT_MATRIX_NEAR(kdl.Jdot(q, qd), Jdot, 1e-10);
      const double h = 1e-6;
      const MatrixXd central = (numeric.J(q + h * qd) - numeric.J(q - h * qd)) / (2 * h);
      EXPECT_MATRIX_NEAR(central, Jdot, 1e-7);
    }
  }
}

// The angular rows of a revolute chain are its joint axes: for the planar 2R with task
// [x, y, wz] the wz row is [1, 1] everywhere.
TEST(OrientationRows, PlanarArmAngularRowIsOnes) {
  std::string text = test::read_text(test::robot_path("planar2r"));
  const auto at = text.find("task: [x, y]");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 12, "task: [x, y, wz]");
  const Model model = load_model_text(text, "planar2r_wz.yaml");
  const NumericReference numeric(model);
  const MatrixXd J = numeric.J(VectorXd::Constant(2, 0.7));
  EXPECT_MATRIX_NEAR(J.row(2), Eigen::RowVector2d(1, 1), 1e-15);
  EXPECT_MATRIX_NEAR(J.topRows(2), test::planar2r_closed_form(VectorXd::Constant(2, 0.7),
                                                              VectorXd::Zero(2)).J, 1e-12);
}

// Spherical wrist: the angular columns are z0 = e_z, z1 ⟂ z0 and z2 ⟂ z1 with z0 · z2 = cos q2, so
// J_wᵀ J_w = [[1, 0, c], [0, 1, 0], [c, 0, 1]] and the rotational semi-axes are sqrt(1 + |c|), 1,
// sqrt(1 - |c|), w = |sin q2|, whatever q1 and q3.
TEST(OrientationRows, RotationalEllipsoidOfASphericalWristInClosedForm) {
  const Model model = wrist("[wx, wy, wz]", 0.0);
  for (const std::string backend : {"numeric", "kdl"}) {
    const std::unique_ptr<Kernels> kernels =
        backend == "numeric" ? std::unique_ptr<Kernels>(new NumericReference(model))
                             : std::unique_ptr<Kernels>(new KdlKernels(evaluate_model(model)));
    test::RandomStates random(5);
    for (int trial = 0; trial < 5; ++trial) {
      const VectorXd q = random.vector(3);
      const double c = std::abs(std::cos(q[1]));
      const Manipulability r = manipulability(*kernels, q, make_selection(model));
      EXPECT_MATRIX_NEAR(r.velocity.semi_axes,
                         Eigen::Vector3d(std::sqrt(1 + c), 1.0, std::sqrt(1 - c)), 1e-12);
      EXPECT_NEAR(r.kinematic.w, std::abs(std::sin(q[1])), 1e-12);
      EXPECT_FALSE(r.translational.has_value());  // one kind of rows: no parts
      ASSERT_EQ(r.velocity_sampled.size(), 3);    // sampling agrees (3 rows, square J)
      EXPECT_MATRIX_NEAR(r.velocity_sampled, r.velocity.semi_axes, 1e-3);
    }
  }
}

// A mixed selection: the combined ellipsoid is the SVD of all six rows (units mixed), the
// translational and rotational parts those of the position and angular rows alone (the latter
// in closed form, as above); every part's acceleration ellipsoid is that of its rows of J M^-1.
TEST(OrientationRows, TranslationalRotationalAndCombinedParts) {
  const Model model = wrist("[x, y, z, wx, wy, wz]", 0.1);
  const NumericReference numeric(model);
  const KdlKernels kdl(evaluate_model(model));
  const Selection all = make_selection(model);
  EXPECT_EQ(all.angular_rows, 3);
  test::RandomStates random(8);
  for (int trial = 0; trial < 5; ++trial) {
    const VectorXd q = random.vector(3);
    const Manipulability r = manipulability(numeric, q, all);
    ASSERT_TRUE(r.translational && r.rotational);
    const MatrixXd G = kdl.Jgeo(q);  // the independent peer's rows
    const Eigen::JacobiSVD<MatrixXd> full(G), linear(G.topRows(3)), angular(G.bottomRows(3));
    EXPECT_MATRIX_NEAR(r.velocity.semi_axes.head(3), full.singularValues(), 1e-10);
    EXPECT_EQ(r.velocity.semi_axes.size(), 6);
    EXPECT_MATRIX_NEAR(r.velocity.semi_axes.tail(3), Eigen::Vector3d::Zero(), 1e-14);
    EXPECT_MATRIX_NEAR(r.translational->velocity.semi_axes, linear.singularValues(), 1e-10);
    EXPECT_MATRIX_NEAR(r.rotational->velocity.semi_axes, angular.singularValues(), 1e-10);
    const double c = std::abs(std::cos(q[1]));
    EXPECT_MATRIX_NEAR(r.rotational->velocity.semi_axes,
                       Eigen::Vector3d(std::sqrt(1 + c), 1.0, std::sqrt(1 - c)), 1e-12);
    const MatrixXd JMinv = G * kdl.M(q).inverse();
    EXPECT_MATRIX_NEAR(r.rotational->acceleration.semi_axes,
                       Eigen::JacobiSVD<MatrixXd>(JMinv.bottomRows(3)).singularValues(), 1e-9);
    EXPECT_MATRIX_NEAR(r.translational->acceleration.semi_axes,
                       Eigen::JacobiSVD<MatrixXd>(JMinv.topRows(3)).singularValues(), 1e-9);
    EXPECT_MATRIX_NEAR(r.rotational->acceleration_center, -JMinv.bottomRows(3) * kdl.g(q), 1e-9);
  }
  // --rows wz,x keeps one row of each kind: parts of one row each.
  const Selection two = make_selection(model, {5, 0});
  EXPECT_EQ(two.angular_rows, 1);
  const Manipulability r = manipulability(numeric, VectorXd::Constant(3, 0.4), two);
  ASSERT_TRUE(r.rotational);
  EXPECT_EQ(r.rotational->velocity.semi_axes.size(), 1);
  EXPECT_NEAR(r.rotational->velocity.semi_axes[0], numeric.Jgeo(VectorXd::Constant(3, 0.4)).row(5).norm(),
              1e-12);
}

}  // namespace
}  // namespace dhgen
