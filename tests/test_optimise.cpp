// Motion optimisation (runtime/analysis/optimise.hpp, docs/methods.md §9) against scans that do
// not use the optimiser: the half-sine amplitude of least energy, the cheapest placement of
// `dhgen place` refined between its grid points, and Diken's half-sines on the thesis's PUMA.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/optimise.hpp"
#include "analysis/placement.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

constexpr double pi = 3.14159265358979323846;

struct Fixture {
  Model model = load_model(test::robot_path("planar2r"));
  std::unique_ptr<Kernels> kernels = make_kernels(model, "generated");
};

/// The argument of the least f over [lo, hi]: a scan of n steps, then golden section over the
/// neighbouring steps to 1e-10.
template <class F>
double scan_min(const F& f, double lo, double hi, int n) {
  double best = lo, fbest = f(lo);
  for (int i = 1; i <= n; ++i) {
    const double x = lo + (hi - lo) * i / n, fx = f(x);
    if (fx < fbest) best = x, fbest = fx;
  }
  double a = std::max(lo, best - (hi - lo) / n), b = std::min(hi, best + (hi - lo) / n);
  const double g = (std::sqrt(5.0) - 1) / 2;
  while (b - a > 1e-10) {
    const double c = b - g * (b - a), d = a + g * (b - a);
    if (f(c) < f(d))
      b = d;
    else
      a = c;
  }
  return (a + b) / 2;
}

Motion halfsine(double amplitude) {
  Motion m;
  m.path.kind = PathKind::halfsine;
  m.path.from = Eigen::Vector2d(0.175697, 0.113754);
  m.path.to = Eigen::Vector2d(0, 0.209307);
  m.path.amplitude = amplitude;
  m.duration = 0.5;
  m.samples = 400;
  return m;
}

// The amplitude BOBYQA finds is the least of a scan of `dhgen energy --path halfsine
// --amplitude a` (trajectory() then energy(), as that command runs them), to its tolerance.
TEST(Optimise, HalfSineAmplitudeIsTheScansMinimum) {
  const Fixture f;
  TrajectoryOptions t;
  t.branch = "elbow-down";
  const auto E = [&](double a) {
    return energy(trajectory(f.model, *f.kernels, halfsine(a), t)).E;
  };
  const double scanned = scan_min(E, -0.05, 0.05, 100);
  OptimiseOptions o;
  o.motion = halfsine(0);
  o.trajectory = t;
  o.variables = {{"amplitude", -0.05, 0.05}};
  o.tolerance = 1e-7;
  o.starts = 3;
  const OptimiseResult r = optimise(f.model, *f.kernels, o);
  EXPECT_NEAR(r.best.vars[0], scanned, 1e-5);
  EXPECT_NEAR(r.best.objective, E(scanned), 1e-9);
  EXPECT_LT(r.best.objective, r.start.objective - 0.01);  // the chord is not the cheapest
  EXPECT_NEAR(r.best.E, E(r.best.vars[0]), 1e-12);
  EXPECT_EQ(r.stops.size(), 3u);
  EXPECT_NEAR(r.best_motion.path.amplitude, r.best.vars[0], 0);
  // The same result whatever the thread count.
  o.threads = 1;
  const OptimiseResult one = optimise(f.model, *f.kernels, o);
  EXPECT_EQ(one.best.vars, r.best.vars);
  EXPECT_EQ(one.history.size(), r.history.size());
}

// The chord's midpoint on the y axis, tangential (heading π): the optimum equals `dhgen place`'s
// cheapest radius on a grid, refined between its neighbours by a scan of place() itself.
TEST(Optimise, ChordPlacementIsPlacesCheapestRadiusRefined) {
  const Fixture f;
  PlacementTask task;
  task.length = 0.2;
  task.duration = 0.5;
  task.samples = 200;
  TrajectoryOptions t;
  t.branch = "elbow-down";
  PlacementPlane plane;
  plane.origin = Eigen::Vector2d::Zero();
  std::vector<double> radii;
  for (int i = 0; i <= 12; ++i) radii.push_back(0.12 + 0.03 * i);
  const PlacementSweep grid =
      place(f.model, *f.kernels, task, polar_placements(radii, {pi / 2}), plane, t);
  ASSERT_TRUE(grid.cheapest);
  const double r0 = radii[*grid.cheapest];
  const auto E = [&](double r) {
    const PlacementSweep one =
        place(f.model, *f.kernels, task, polar_placements({r}, {pi / 2}), plane, t);
    return one.results[0].ok ? one.results[0].energy.E : 1e9;
  };
  const double refined = scan_min(E, r0 - 0.03, std::min(r0 + 0.03, 0.489), 60);
  OptimiseOptions o;
  o.motion.path.from = Eigen::Vector2d(0.1, 0.3);
  o.motion.path.to = Eigen::Vector2d(-0.1, 0.3);
  o.motion.duration = 0.5;
  o.motion.samples = 200;
  o.trajectory = t;
  o.variables = {{"y", 0.12, 0.48}};
  o.tolerance = 1e-7;
  const OptimiseResult r = optimise(f.model, *f.kernels, o);
  EXPECT_NEAR(r.best.vars[0], refined, 1e-5) << "grid's cheapest " << r0;
  EXPECT_NEAR(r.best.objective, E(refined), 1e-9);
  EXPECT_GT(refined, 0.42);  // an interior minimum: the grid alone would say 0.45
}

// Diken (1994): on a PUMA's first three joints a half-sine bulging outward or downward costs
// less energy than the chord. The thesis's PUMA in its vertical plane (joints 2, 3): which way
// the cheapest half-sine bulges, and by how much it beats the chord (docs/methods.md §9).
TEST(Optimise, DikenHalfSinesOnThePuma) {
  const Model model = load_model(test::robot_path("puma3"));
  const auto kernels = make_kernels(model, "generated");
  OptimiseOptions o;
  o.trajectory.selection = make_selection(model, {0, 2}, {1, 2});
  o.trajectory.q = Eigen::Vector3d(0, 0.3, 0.4);
  o.motion.path.kind = PathKind::halfsine;
  o.variables = {{"amplitude", -0.15, 0.15}};
  o.starts = 3;
  struct Case {
    Eigen::Vector2d from, to;
    double time;
    double sign;    // +1: the cheapest bulges to the chord's left, -1 to its right
    double saving;  // at least this fraction of the chord's E
  };
  // Inward horizontal chord at z = 0.27 m (left = downward), 2 s: downward, 6.9 % cheaper.
  // Downward vertical chord at x = 0.6 m (left = outward), 0.5 s: outward, 10.7 % cheaper.
  const Case cases[] = {{{0.75, 0.27}, {0.45, 0.27}, 2.0, 1, 0.06},
                        {{0.6, 0.55}, {0.6, 0.15}, 0.5, 1, 0.10}};
  for (const Case& c : cases) {
    o.motion.path.from = c.from;
    o.motion.path.to = c.to;
    o.motion.duration = c.time;
    o.motion.samples = 400;
    const OptimiseResult r = optimise(model, *kernels, o);
    EXPECT_GT(c.sign * r.best.vars[0], 0.05) << c.time;
    EXPECT_LT(r.best.E, (1 - c.saving) * r.start.E) << c.time;
    // Independent of the optimiser: the motion at the optimum, run again, costs what it said.
    const double again = energy(trajectory(model, *kernels, r.best_motion, o.trajectory)).E;
    EXPECT_NEAR(again, r.best.E, 1e-9);
  }
}

TEST(Optimise, ObjectivesAndBadVariables) {
  const Fixture f;
  OptimiseOptions o;
  o.motion = halfsine(0);
  o.trajectory.branch = "elbow-down";
  o.variables = {{"amplitude", -0.05, 0.05}, {"m2", 0.5, 2.0}};
  o.objective = parse_objective("weighted:1");
  o.starts = 1;
  o.max_evaluations = 60;
  const OptimiseResult r = optimise(f.model, *f.kernels, o);
  EXPECT_DOUBLE_EQ(r.start.objective, 1.0);  // k E/E0 at the start
  EXPECT_EQ(r.best.vars[1], 0.5);            // the lightest link: energy falls with m2
  EXPECT_EQ(parse_objective("-w_mean").kind, ObjectiveKind::minus_w_mean);
  EXPECT_EQ(parse_objective("weighted:0.25").k, 0.25);
  for (const char* bad : {"energy", "weighted:2", "weighted:x"})
    EXPECT_THROW(parse_objective(bad), std::invalid_argument) << bad;
  for (const char* bad : {"amplitude=1", "amplitude=1:0", "=0:1", "a=0:1:2"})
    EXPECT_THROW(parse_optimise_variable(bad), std::invalid_argument) << bad;
  o.variables = {{"l9", 0, 1}};
  EXPECT_THROW(optimise(f.model, *f.kernels, o), std::invalid_argument);
  o.variables = {{"amplitude", 0.01, 0.05}};  // the start (0) outside the bounds
  EXPECT_THROW(optimise(f.model, *f.kernels, o), std::invalid_argument);
  o.motion.path.kind = PathKind::line;
  o.variables = {{"amplitude", -0.05, 0.05}};
  EXPECT_THROW(optimise(f.model, *f.kernels, o), std::invalid_argument);
}

}  // namespace
}  // namespace dhgen
