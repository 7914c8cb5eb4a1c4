// One joint cap, every analysis up to it (issue #19 §4): max_joints (model.hpp) is checked
// where kernels are made, and a 20-joint chain runs through the ellipse report, a map, energy
// on a redundant line, placement, IK and identification on the numeric backend (nothing is
// compiled: generated kernels for 20 joints take ~40 s to build, docs/benchmarks.md Scaling).
// Its w and velocity semi-axes are those of an SVD of the numeric reference's J. The sanitizer
// build runs it under ASan (docs/testing.md): every stack buffer sized by the cap is written
// up to 20 entries here.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <memory>
#include <random>
#include <string>

#include "analysis/energy.hpp"
#include "analysis/identification.hpp"
#include "analysis/ik.hpp"
#include "analysis/manipulability.hpp"
#include "analysis/map.hpp"
#include "analysis/placement.hpp"
#include "analysis/trajectory.hpp"
#include "backends.hpp"
#include "kernels/numeric_reference.hpp"
#include "model.hpp"

namespace dhgen {
namespace {

constexpr int chain_joints = 20;

/// A spatial chain of n revolute joints, alpha alternating +-pi/2, short links, light bodies,
/// no limits; task x, y, z (redundant by n - 3).
std::string chain_text(int n) {
  std::string s = "name: chain" + std::to_string(n) +
                  "\nconvention: standard\ngravity: [0, 0, -9.81]\ntask: [x, y, z]\nlinks:\n";
  for (int i = 0; i < n; ++i)
    s += std::string("  - joint: revolute\n    a: 0.05\n    alpha: ") +
         (i % 2 == 0 ? "pi/2" : "-pi/2") +
         "\n    d: 0.02\n    theta: 0\n    mass: " + std::to_string(0.2 + 0.01 * i) +
         "\n    com: [-0.02, 0.003, 0.005]\n    inertia: [0.0004, 0.0005, 0.0006]\n";
  return s;
}

struct Chain {
  Model model = load_model_text(chain_text(chain_joints), "chain20.yaml");
  std::unique_ptr<Kernels> kernels = make_kernels(model, "numeric");
  NumericReference reference{model};
};

/// A fixed configuration away from singularities.
Eigen::VectorXd configuration(int n, unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = u(rng);
  return q;
}

/// Velocity semi-axes and w of the SVD of J (all rows and joints) against `semi_axes`, `w`.
void expect_svd_of_reference(const NumericReference& reference, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& semi_axes, double w, double rtol) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(reference.J(q));
  const Eigen::VectorXd sigma = svd.singularValues();
  ASSERT_EQ(semi_axes.size(), sigma.size());
  for (Eigen::Index i = 0; i < sigma.size(); ++i)
    EXPECT_NEAR(semi_axes[i], sigma[i], rtol * sigma[0]) << "semi-axis " << i;
  EXPECT_NEAR(w, sigma.prod(), rtol * sigma.prod());
}

TEST(JointCap, IsTheLoadersAndIsCheckedWhereKernelsAreMade) {
  EXPECT_EQ(max_joints, 24);
  EXPECT_NO_THROW(require_joint_count("arm", max_joints));
  try {
    require_joint_count("arm", max_joints + 1);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "model 'arm': 25 joints, expected at most 24");
  }
  // A model built in code above the cap: refused before any kernel library is compiled.
  Model model = load_model_text(chain_text(max_joints), "chain24.yaml");
  EXPECT_EQ(model.dof(), max_joints);
  model.links.push_back(model.links.back());
  for (const char* backend : {"generated", "numeric", "kdl"})
    EXPECT_THROW(make_kernels(model, backend), std::invalid_argument) << backend;
  // The loader's own limit is the same constant.
  EXPECT_THROW(load_model_text(chain_text(max_joints + 1), "chain25.yaml"), ModelError);
}

TEST(LongChain, EllipseIsTheSvdOfTheReferenceJacobian) {
  const Chain c;
  ASSERT_EQ(c.kernels->dof(), chain_joints);
  const Eigen::VectorXd q = configuration(chain_joints);
  const Manipulability m = manipulability(*c.kernels, q, make_selection(c.model));
  expect_svd_of_reference(c.reference, q, m.velocity.semi_axes, m.kinematic.w, 1e-12);
  EXPECT_EQ(m.acceleration.semi_axes.size(), 3);
  EXPECT_TRUE(m.acceleration.semi_axes.allFinite());
  EXPECT_EQ(m.static_torque.size(), chain_joints);
  // The allocation-free form the maps use holds the same values.
  ManipulabilityValues v;
  manipulability_values(*c.kernels, q.data(), make_selection(c.model), {}, v);
  expect_svd_of_reference(c.reference, q, v.velocity.semi_axes, v.kinematic.w, 1e-12);
}

TEST(LongChain, MapPointsAreTheSvdOfTheReferenceJacobian) {
  const Chain c;
  MapOptions o;
  parse_radii("0.3:0.5:2", o.grid);
  parse_angles("3", o.grid);
  o.grid.origin = Eigen::Vector3d(0, 0, 0.1);
  o.start = configuration(chain_joints);
  o.fit_degree = 1;
  o.threads = 2;
  const MapResult m = workspace_map(c.model, *c.kernels, o);
  EXPECT_EQ(m.reachable, m.grid.points());
  ASSERT_FALSE(m.boundaries.empty());
  EXPECT_EQ(m.boundaries.back().side, "outer");
  EXPECT_EQ(m.boundaries.back().kind, "singular");  // the stretched chain; it has no limits
  for (long p = 0; p < m.grid.points(); ++p) {
    Eigen::VectorXd q(chain_joints);
    for (int j = 0; j < chain_joints; ++j) q[j] = m.value(p, m.column("q" + std::to_string(j + 1)));
    EXPECT_LT((c.reference.position(q) - m.grid.point(p / m.grid.angles, p % m.grid.angles)).norm(),
              1e-9);
    const Eigen::Vector3d semi_axes(m.value(p, m.column("vel_major")),
                                    m.value(p, m.column("vel_mid")),
                                    m.value(p, m.column("vel_minor")));
    expect_svd_of_reference(c.reference, q, semi_axes, m.value(p, m.column("w")), 1e-10);
  }
}

/// A 5 cm line in x from the end point at q0, in 1 s.
Motion short_line(const Kernels& kernels, const Eigen::VectorXd& q0, int samples) {
  const Eigen::Vector3d start = kernels.position(q0);
  Motion motion;
  motion.path.from = start;
  motion.path.to = start + Eigen::Vector3d(0.05, 0, 0);
  motion.duration = 1;
  motion.samples = samples;
  return motion;
}

TEST(LongChain, EnergyOnARedundantLineBalances) {
  const Chain c;
  TrajectoryOptions options;
  options.q = configuration(chain_joints);
  const Trajectory tr =
      trajectory(c.model, *c.kernels, short_line(*c.kernels, options.q, 40), options);
  EXPECT_EQ(tr.redundancy, chain_joints - 3);
  EXPECT_EQ(tr.q.rows(), chain_joints);
  const EnergyReport e = energy(tr);
  EXPECT_EQ(e.E_joint.size(), chain_joints);
  EXPECT_TRUE(std::isfinite(e.E));
  EXPECT_GT(e.E, 0);
  EXPECT_LT(std::abs(e.energy_balance_residual), 1e-4 * std::max(e.E, 1e-3));
}

TEST(LongChain, PlacementRunsEveryPlacement) {
  const Chain c;
  TrajectoryOptions options;
  options.q = configuration(chain_joints);
  PlacementTask task;
  task.length = 0.04;
  task.samples = 100;
  PlacementPlane plane;
  plane.origin = c.kernels->position(options.q);
  const PlacementSweep sweep =
      place(c.model, *c.kernels, task, grid_placements({0.0, 0.01}, {0.0}, {0.0}), plane, options);
  ASSERT_EQ(sweep.results.size(), 2u);
  EXPECT_EQ(sweep.failed, 0u) << sweep.results[0].error << sweep.results[1].error;
  for (const PlacementResult& r : sweep.results) EXPECT_GT(r.energy.E, 0);
}

TEST(LongChain, NumericIkReachesAPoint) {
  const Chain c;
  const Eigen::VectorXd q0 = configuration(chain_joints);
  const Eigen::Vector3d target = c.reference.position(configuration(chain_joints, 11));
  const IkSolution s = ik_solve(c.model, *c.kernels, target, "numeric", q0);
  EXPECT_TRUE(s.converged);
  EXPECT_LT((c.reference.position(s.q) - target).norm(), 1e-9);
}

TEST(LongChain, IdentificationRecoversTheBaseParameters) {
  const Chain c;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto random = [&](double scale) {
    Eigen::VectorXd v(chain_joints);
    for (int i = 0; i < chain_joints; ++i) v[i] = scale * u(rng);
    return v;
  };
  std::vector<MotionSample> samples;
  for (int s = 0; s < 40; ++s) {
    MotionSample m{random(3.0), random(2.0), random(5.0), {}, 0};
    m.tau = c.kernels->tau(m.q, m.qd, m.qdd);
    samples.push_back(m);
  }
  const Identification id = identify(*c.kernels, samples, evaluate_model(c.model));
  ASSERT_EQ(id.estimate.size(), id.model.size());
  EXPECT_GT(id.estimate.size(), chain_joints);
  EXPECT_LT((id.estimate - id.model).cwiseAbs().maxCoeff(),
            1e-6 * std::max(1.0, id.model.cwiseAbs().maxCoeff()));
  EXPECT_LT(id.residual_rms, 1e-8);
}

}  // namespace
}  // namespace dhgen
