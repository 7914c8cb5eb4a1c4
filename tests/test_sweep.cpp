// Design sweeps (runtime/analysis/sweep.hpp, docs/methods.md §9) against independent values:
// the planar 2R's isotropic design (Salisbury & Craig 1982), the thesis's best κ_r 1/φ, the
// annulus's area, a quadrature of the closed-form κ_r(r), and the work–energy theorem.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis/sweep.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

constexpr double pi = 3.14159265358979323846;

/// κ_r = σ_min/σ_max of the 2R's J at q1 = 0, from the textbook Jacobian and Eigen's SVD.
double kappa_2r(double l1, double l2, double q2) {
  Eigen::Matrix2d J;
  J << -l2 * std::sin(q2), -l2 * std::sin(q2), l1 + l2 * std::cos(q2), l2 * std::cos(q2);
  const Eigen::Vector2d s = Eigen::JacobiSVD<Eigen::Matrix2d>(J).singularValues();
  return s[1] / s[0];
}

/// max over q2 in (0, π) of kappa_2r and its argument: a scan in steps of 1e-4, then golden
/// section over the neighbouring steps.
std::pair<double, double> best_kappa_2r(double l1, double l2) {
  double best = 1e-4;
  for (double q2 = 1e-4; q2 < pi; q2 += 1e-4)
    if (kappa_2r(l1, l2, q2) > kappa_2r(l1, l2, best)) best = q2;
  double lo = best - 1e-4, hi = best + 1e-4;
  const double g = (std::sqrt(5.0) - 1) / 2;
  while (hi - lo > 1e-12) {
    const double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    if (kappa_2r(l1, l2, a) < kappa_2r(l1, l2, b))
      lo = a;
    else
      hi = b;
  }
  return {(lo + hi) / 2, kappa_2r(l1, l2, (lo + hi) / 2)};
}

struct Fixture {
  Model model = load_model(test::robot_path("planar2r"));
  std::unique_ptr<Kernels> kernels = make_kernels(model, "generated");
};

SweepOptions kappa_options(const std::string& branch, double l1_lo, double l1_hi, int n) {
  SweepOptions o;
  o.axes = {{"l1", l1_lo, l1_hi, n}};
  o.metric = SweepMetric::kappa_r_max;
  parse_radii("0.01:0.84:49", o.map.grid);
  parse_angles("72", o.map.grid);
  o.map.branch = branch;
  return o;
}

// Salisbury & Craig (1982): with l2 fixed, κ_r reaches 1 only at l1 = √2 l2, where q2 = ±3π/4.
TEST(Sweep, PlanarTwoLinkIsIsotropicOnlyAtRootTwo) {
  const Fixture f;
  const double l2 = 0.25, iso = std::sqrt(2.0) * l2;
  for (const auto& [branch, sign] : {std::pair{"elbow-down", 1.0}, std::pair{"elbow-up", -1.0}}) {
    const SweepResult r =
        sweep(f.model, *f.kernels, kappa_options(branch, iso - 0.1, iso + 0.1, 21));
    ASSERT_EQ(r.failed, 0u);
    ASSERT_TRUE(r.best);
    EXPECT_EQ(*r.best, 10u) << branch;
    const SweepPoint& best = r.points[10];
    EXPECT_NEAR(best.value, 1.0, 1e-8) << branch;
    EXPECT_NEAR(best.q[1], sign * 3 * pi / 4, 1e-6) << branch;
    // r at the isotropic configuration: l1² + l2² + 2 l1 l2 cos(3π/4) = l2², so r = l2.
    EXPECT_NEAR(best.r, l2, 1e-6);
    for (int i = 0; i < 21; ++i) {
      const double l1 = r.axes[0].value(i);
      EXPECT_NEAR(r.points[i].value, best_kappa_2r(l1, l2).second, 1e-8) << "l1 = " << l1;
      if (i != 10) {
        EXPECT_LT(r.points[i].value, 1 - 1e-3) << "l1 = " << l1;
      }
    }
  }
}

// The thesis's arm, l1 = l2: κ_r max = 0.618034 = 1/φ at q2 = 2.30052 rad (docs/methods.md §5).
TEST(Sweep, EqualLinksGiveTheGoldenRatio) {
  const Fixture f;
  const SweepResult r = sweep(f.model, *f.kernels, kappa_options("elbow-down", 0.2, 0.3, 3));
  const SweepPoint& equal = r.points[1];
  ASSERT_TRUE(equal.ok) << equal.error;
  EXPECT_NEAR(equal.value, (std::sqrt(5.0) - 1) / 2, 1e-9);
  EXPECT_NEAR(equal.value, 0.618034, 5e-7);
  EXPECT_NEAR(equal.q[1], 2.30052, 5e-6);
  EXPECT_NEAR(equal.q[1], best_kappa_2r(0.25, 0.25).first, 1e-6);
}

// Area-weighted reductions: the whole annulus at threshold 0, and the mean κ_r against a fine
// quadrature of the closed form κ_r(r) r dr.
TEST(Sweep, AreaAndMeanAreQuadraturesOfThePolarGrid) {
  const Fixture f;
  SweepOptions o = kappa_options("elbow-down", 0.25, 0.35, 2);
  parse_radii("0.01:0.49:49", o.map.grid);
  o.metric = SweepMetric::area;
  o.threshold = 0;
  const SweepResult area = sweep(f.model, *f.kernels, o);
  EXPECT_NEAR(area.points[0].value, pi * (0.49 * 0.49 - 0.01 * 0.01), 1e-12);
  o.metric = SweepMetric::kappa_r_mean;
  const SweepResult mean = sweep(f.model, *f.kernels, o);
  double num = 0, den = 0;
  const int steps = 20000;
  for (int k = 0; k <= steps; ++k) {
    const double r = 0.01 + 0.48 * k / steps, w = (k == 0 || k == steps ? 0.5 : 1.0) * r;
    const double q2 = std::acos((r * r - 2 * 0.0625) / (2 * 0.0625));
    num += w * kappa_2r(0.25, 0.25, q2);
    den += w;
  }
  EXPECT_NEAR(mean.points[0].value, num / den, 2e-3);
  // l1 = 0.35 leaves a hole of radius l1 - l2 = 0.1 m: the annulus to within one cell.
  EXPECT_NEAR(area.points[1].value, pi * (0.49 * 0.49 - 0.1 * 0.1), 2 * pi * 0.1 * 0.01);
}

// The energy metric with the signed power is ΔT + ΔV (work–energy theorem), linear in m2 for a
// motion that kinematics fixes: the midpoint's value is the mean of its neighbours'.
TEST(Sweep, SignedEnergyIsLinearInAMass) {
  const Fixture f;
  SweepOptions o;
  o.axes = {{"m2", 1.0, 3.0, 3}};
  o.metric = SweepMetric::energy;
  o.motion.path.from = Eigen::Vector2d(0.175697, 0.113754);
  o.motion.path.to = Eigen::Vector2d(0, 0.209307);
  o.motion.duration = 0.5;
  o.motion.samples = 400;
  o.trajectory.branch = "elbow-down";
  o.energy.power = PowerModel::signed_power;
  const SweepResult r = sweep(f.model, *f.kernels, o);
  ASSERT_EQ(r.failed, 0u) << r.points[0].error;
  EXPECT_NEAR(r.points[1].value, (r.points[0].value + r.points[2].value) / 2, 1e-9);
  EXPECT_GT(std::abs(r.points[2].value - r.points[0].value), 1e-3);  // m2 does matter
  ASSERT_TRUE(r.best);
  // A grid point whose path leaves the workspace is recorded, not thrown.
  o.axes = {{"l1", 0.05, 0.25, 2}};
  const SweepResult short_arm = sweep(f.model, *f.kernels, o);
  EXPECT_EQ(short_arm.failed, 1u);
  EXPECT_FALSE(short_arm.points[0].ok);
  EXPECT_FALSE(short_arm.points[0].error.empty());
  EXPECT_TRUE(short_arm.points[1].ok);
}

TEST(Sweep, ResultDoesNotDependOnTheThreadCount) {
  const Fixture f;
  SweepOptions o = kappa_options("elbow-down", 0.15, 0.45, 7);
  o.axes.push_back({"l2", 0.15, 0.35, 5});
  o.threads = 1;
  const SweepResult one = sweep(f.model, *f.kernels, o);
  o.threads = 2;
  const SweepResult two = sweep(f.model, *f.kernels, o);
  ASSERT_EQ(one.points.size(), 35u);
  for (std::size_t p = 0; p < one.points.size(); ++p) {
    EXPECT_EQ(one.points[p].value, two.points[p].value) << p;
    EXPECT_EQ(one.points[p].r, two.points[p].r) << p;
  }
  EXPECT_EQ(one.best, two.best);
  EXPECT_EQ(one.indices(7), (std::vector<int>{1, 2}));  // row-major, the last axis fastest
}

TEST(Sweep, BadAxesAreNamed) {
  const Fixture f;
  SweepOptions o = kappa_options("elbow-down", 0.2, 0.3, 3);
  o.axes[0].name = "l3";
  try {
    sweep(f.model, *f.kernels, o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("l3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("l1, l2, m1, m2"), std::string::npos) << e.what();
  }
  o.axes = {{"l1", 0, 1, 2}, {"l1", 0, 1, 2}};
  EXPECT_THROW(sweep(f.model, *f.kernels, o), std::invalid_argument);
  o.axes = {{"l1", 0, 1, 2}, {"l2", 0, 1, 2}, {"m1", 0, 1, 2}, {"m2", 0, 1, 2}};
  EXPECT_THROW(sweep(f.model, *f.kernels, o), std::invalid_argument);
  const SweepAxis a = parse_sweep_axis("l1=0.1:0.5:41");
  EXPECT_EQ(a.name, "l1");
  EXPECT_EQ(a.count, 41);
  EXPECT_DOUBLE_EQ(a.value(40), 0.5);
  for (const char* bad : {"l1=0.1:0.5", "l1=0.5:0.1:3", "l1=0.1:0.5:1", "l1=0.1:x:3", "=1:2:3"})
    EXPECT_THROW(parse_sweep_axis(bad), std::invalid_argument) << bad;
  // A value the model's checks refuse (a negative mass) fails that grid point only.
  o.axes = {{"m1", -1, 1, 2}};
  const SweepResult r = sweep(f.model, *f.kernels, o);
  EXPECT_FALSE(r.points[0].ok);
  EXPECT_NE(r.points[0].error.find("m1"), std::string::npos) << r.points[0].error;
  EXPECT_TRUE(r.points[1].ok);
}

}  // namespace
}  // namespace dhgen
