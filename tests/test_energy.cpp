// Tests of runtime/analysis/trajectory.hpp and energy.hpp: quadrature orders, profile and path
// derivatives against finite differences, the thesis's tf = 9 s averages (docs/methods.md §7;
// sound values, printed to three digits), the work–energy balance, the power models, the
// trajectory's errors, joint rates against ik.hpp's inverse kinematics, and PUMA 560 paths.
// The thesis's energy tables are errata (docs/methods.md §4) and are not used here.
#include <cmath>
#include <functional>
#include <string>

#include "analysis/energy.hpp"
#include "analysis/trajectory.hpp"
#include "backends.hpp"
#include "ik.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

constexpr double pi = 3.14159265358979323846;

Model robot(const std::string& name) { return load_model(test::robot_path(name)); }

Path segment(const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  Path p;
  p.from = from, p.to = to;
  return p;
}

Path arc_path(const Eigen::VectorXd& from, const Eigen::VectorXd& centre, double angle) {
  Path p;
  p.kind = PathKind::arc;
  p.from = from, p.centre = centre, p.angle = angle;
  return p;
}

TEST(Quadrature, SimpsonIsExactOnCubics) {
  const int N = 6;
  const double a = -0.5, b = 1.5, h = (b - a) / N;
  Eigen::VectorXd f(N + 1);
  for (int i = 0; i <= N; ++i) {
    const double x = a + i * h;
    f[i] = 2 * x * x * x - x * x + 3 * x - 1;
  }
  const auto F = [](double x) { return x * x * x * x / 2 - x * x * x / 3 + 1.5 * x * x - x; };
  EXPECT_NEAR(simpson(f, h), F(b) - F(a), 1e-13);
}

TEST(Quadrature, SimpsonIsFourthOrderTrapezoidSecond) {
  // ∫_0^1 exp(x) sin(3x) dx; halving h divides the error by 16 (Simpson), by 4 (trapezoid).
  const double exact = (std::exp(1.0) * (std::sin(3.0) - 3 * std::cos(3.0)) + 3) / 10;
  double previous_s = 0, previous_t = 0;
  for (int N = 8; N <= 128; N *= 2) {
    Eigen::VectorXd f(N + 1);
    for (int i = 0; i <= N; ++i) f[i] = std::exp(double(i) / N) * std::sin(3.0 * i / N);
    const double es = std::abs(simpson(f, 1.0 / N) - exact), et = std::abs(trapezoid(f, 1.0 / N) - exact);
    if (N > 8) {
      EXPECT_NEAR(previous_s / es, 16, 1.0) << "N = " << N;
      EXPECT_NEAR(previous_t / et, 4, 0.1) << "N = " << N;
    }
    previous_s = es, previous_t = et;
  }
}

TEST(Quadrature, SimpsonRejectsOddN) {
  EXPECT_THROW(simpson(Eigen::VectorXd::Ones(4), 0.1), std::invalid_argument);
}

TEST(Profiles, DerivativesMatchFiniteDifferences) {
  const double tf = 2.0, d = 1e-5;
  for (const Profile profile : {Profile{ProfileKind::cycloidal}, Profile{ProfileKind::quintic},
                                Profile{ProfileKind::trapezoid, 0.5}}) {
    EXPECT_NEAR(profile_point(profile, 0, tf).s, 0, 1e-15);
    EXPECT_NEAR(profile_point(profile, tf, tf).s, 1, 1e-15);
    EXPECT_NEAR(profile_point(profile, 0, tf).sd, 0, 1e-15);
    EXPECT_NEAR(profile_point(profile, tf, tf).sd, 0, 1e-15);
    for (double t : {0.1, 0.37, 0.8, 1.0, 1.3, 1.77}) {
      const ProfilePoint a = profile_point(profile, t - d, tf), b = profile_point(profile, t + d, tf),
                         c = profile_point(profile, t, tf);
      EXPECT_NEAR((b.s - a.s) / (2 * d), c.sd, 1e-8) << to_string(profile.kind) << " t = " << t;
      EXPECT_NEAR((b.sd - a.sd) / (2 * d), c.sdd, 1e-6) << to_string(profile.kind) << " t = " << t;
    }
  }
  EXPECT_THROW(profile_point(Profile{ProfileKind::trapezoid, 1.5}, 0.1, 2.0), std::invalid_argument);
}

TEST(Paths, DerivativesMatchFiniteDifferences) {
  const Path line = segment(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.4, -0.1, 0.5));
  Path arc = arc_path(Eigen::Vector3d(0.5, 0.0, 0.4), Eigen::Vector3d(0.2, 0.1, 0.4), 1.2);
  Path sine = segment(Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(0.3, 0.0));
  sine.kind = PathKind::halfsine;
  sine.amplitude = 0.05;
  const double d = 1e-5;
  for (const Path& p : {line, arc, sine})
    for (double s : {0.1, 0.5, 0.9}) {
      const PathPoint a = path_point(p, s - d), b = path_point(p, s + d), c = path_point(p, s);
      EXPECT_MATRIX_NEAR((b.u - a.u) / (2 * d), c.du, 1e-8);
      EXPECT_MATRIX_NEAR((b.du - a.du) / (2 * d), c.ddu, 1e-6);
    }
  // The arc keeps its radius; the half-sine's midpoint is off the chord by the amplitude.
  EXPECT_NEAR((path_point(arc, 0.7).u - arc.centre).norm(), (arc.from - arc.centre).norm(), 1e-14);
  const Eigen::VectorXd middle = path_point(sine, 0.5).u;
  EXPECT_NEAR((middle - (sine.from + sine.to) / 2).norm(), 0.05, 1e-15);
  Path bad_arc = arc;
  bad_arc.from = Eigen::Vector3d(0.5, 0.0, 0.5);  // off the plane through the centre
  EXPECT_THROW(path_point(bad_arc, 0.5), std::invalid_argument);
}

/// The thesis's chord of radius r (docs/methods.md §7) on planar2r, elbow-down (q2 > 0).
Trajectory chord(double r, double tf, int N, const std::string& branch = "elbow-down") {
  static const Model model = robot("planar2r");
  static const auto kernels = make_kernels(model, "generated");
  Motion motion;
  motion.path = chord_on_circle(r, 0.20);
  motion.duration = tf;
  motion.samples = N;
  TrajectoryOptions options;
  options.branch = branch;
  return trajectory(model, *kernels, motion, options);
}

TEST(Chords, EndsOfTheThesisFamily) {
  // thesis table 6.1, T5: p0 = (0.175697, 0.113754), pf = (0, 0.209307).
  const Path p = chord_on_circle(0.209307, 0.20);
  EXPECT_NEAR(p.from[0], 0.175697, 5e-7);
  EXPECT_NEAR(p.from[1], 0.113754, 5e-7);
  EXPECT_NEAR(p.to[0], 0, 1e-15);
  EXPECT_NEAR((p.to - p.from).norm(), 0.20, 1e-15);
}

TEST(Chords, SlowAveragesReproduceTheThesis) {
  // docs/methods.md §7 (thesis table 6.2, tf = 9 s, elbow-down): κ̄_r and ω̄ to the printed digits.
  const double radii[] = {0.209307, 0.267426, 0.325544, 0.383663, 0.441781, 0.4999};
  const double kappa[] = {0.615, 0.562, 0.449, 0.335, 0.219, 0.046};
  const double omega[] = {0.115, 0.088, 0.073, 0.062, 0.056, 0.108};
  for (int c = 0; c < 6; ++c) {
    const Trajectory tr = chord(radii[c], 9.0, 2000);
    EXPECT_GT(tr.q.row(1).minCoeff(), 0) << "elbow-down is q2 > 0";
    const EnergyReport e = energy(tr);
    EXPECT_NEAR(e.kappa_r_mean, kappa[c], 5e-4) << "r = " << radii[c];
    // The last chord ends 0.1 mm inside the singular boundary: a converged value is 0.1075.
    EXPECT_NEAR(e.omega_mean, omega[c], c == 5 ? 1.0e-3 : 5e-4) << "r = " << radii[c];
  }
}

TEST(Chords, EnergyBalanceAtN2000) {
  for (double r : {0.209307, 0.325544, 0.441781}) {
    const EnergyReport e = energy(chord(r, 9.0, 2000));
    EXPECT_LT(std::abs(e.energy_balance_residual), 1e-6) << "r = " << r;
    EXPECT_NEAR(e.delta_T, 0, 1e-15);  // at rest at both ends
    EXPECT_GT(std::abs(e.delta_V), 0.01);
  }
}

TEST(Chords, BranchesAreNamedBySignOfQ2) {
  const Trajectory up = chord(0.325544, 9.0, 200, "elbow-up");
  EXPECT_LT(up.q.row(1).maxCoeff(), 0);
  // Same path, so the same κ_r per sample on both branches (it depends on q2 only via |sin q2|).
  EXPECT_MATRIX_NEAR(up.kappa_r, chord(0.325544, 9.0, 200).kappa_r, 1e-9);
}

TEST(Energy, ZeroForAMotionWithoutJointRates) {
  Trajectory tr = chord(0.3, 1.0, 20);
  tr.qd.setZero();
  for (PowerModel m : {PowerModel::abs, PowerModel::signed_power, PowerModel::positive}) {
    const EnergyReport e = energy(tr, {m});
    EXPECT_EQ(e.E, 0.0);
    EXPECT_EQ(e.peak_power, 0.0);
    EXPECT_EQ(e.omega_mean, 0.0);
  }
}

TEST(Energy, PowerModelsAgreeWherePowerIsNonNegative) {
  Trajectory tr = chord(0.3, 1.0, 100);
  // Make every τ_j q̇_j >= 0 by choosing the sign of τ_j per sample.
  tr.tau = (tr.tau.array().abs() * tr.qd.array().sign()).matrix();
  ASSERT_GE((tr.tau.array() * tr.qd.array()).minCoeff(), 0.0);
  const EnergyReport a = energy(tr, {PowerModel::abs}), s = energy(tr, {PowerModel::signed_power}),
                     p = energy(tr, {PowerModel::positive});
  EXPECT_GT(a.E, 0);
  EXPECT_MATRIX_NEAR(a.E_joint, s.E_joint, 1e-15);
  EXPECT_MATRIX_NEAR(a.E_joint, p.E_joint, 1e-15);
  // And in general abs >= positive >= signed, abs = 2 positive - signed.
  const Trajectory real = chord(0.3, 1.0, 100);
  const EnergyReport ra = energy(real, {PowerModel::abs}), rs = energy(real, {PowerModel::signed_power}),
                     rp = energy(real, {PowerModel::positive});
  EXPECT_GE(ra.E, rp.E);
  EXPECT_GE(rp.E, rs.E);
  EXPECT_NEAR(ra.E, 2 * rp.E - rs.E, 1e-12 * ra.E);
}

TEST(Energy, SlowMotionIsGravityDominatedFastInertiaDominated) {
  const EnergyReport slow = energy(chord(0.325544, 9.0, 2000)), fast = energy(chord(0.325544, 0.1, 2000));
  EXPECT_GT(slow.rms_static_torque.norm(), 10 * slow.rms_inertial_torque.norm());
  EXPECT_GT(fast.rms_inertial_torque.norm(), fast.rms_static_torque.norm());
  // ω̄ scales with 1/tf, ᾱ with 1/tf² for the same path and profile.
  EXPECT_NEAR(fast.omega_mean, slow.omega_mean * 90, 1e-9 * fast.omega_mean);
  EXPECT_NEAR(fast.alpha_mean, slow.alpha_mean * 8100, 1e-9 * fast.alpha_mean);
}

TEST(Trajectory, RatesAgreeWithInverseKinematicsAndTorqueSplit) {
  const Model model = robot("planar2r");
  const auto kernels = make_kernels(model, "numeric");
  const Trajectory tr = chord(0.3, 0.5, 40);
  for (int i = 0; i <= 40; i += 7) {
    const Eigen::VectorXd q = tr.q.col(i), qd = tr.qd.col(i), qdd = tr.qdd.col(i);
    const IkSolution ik = ik_solve(model, *kernels, tr.u.col(i), "elbow-down");
    EXPECT_MATRIX_NEAR(q, ik.q, 1e-10);
    EXPECT_MATRIX_NEAR(qd, inverse_velocity(*kernels, q, tr.ud.col(i)).rates, 1e-10);
    EXPECT_MATRIX_NEAR(qdd, inverse_acceleration(*kernels, q, qd, tr.udd.col(i)).rates, 1e-9);
    const test::Planar2RClosedForm cf = test::planar2r_closed_form(q, qd);
    EXPECT_MATRIX_NEAR(tr.tau_static.col(i), cf.g, 1e-12);
    EXPECT_MATRIX_NEAR(tr.tau_inertial.col(i), cf.M * qdd + cf.Cqd, 1e-10);
  }
}

void expect_error(const std::function<void()>& run, const std::string& part) {
  try {
    run();
    ADD_FAILURE() << "no error; expected one containing '" << part << "'";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Trajectory, Errors) {
  const Model model = robot("planar2r");
  const auto kernels = make_kernels(model, "generated");
  Motion motion;
  motion.path = segment(Eigen::Vector2d(0.3, 0.1), Eigen::Vector2d(0.3, 0.5));
  motion.samples = 11;
  expect_error([&] { trajectory(model, *kernels, motion); }, "must be even");
  motion.samples = 100;
  // Leaves the outer circle r = 0.5 at y = 0.4: unreachable, the time and point named.
  expect_error([&] { trajectory(model, *kernels, motion); }, "unreachable");
  expect_error([&] { trajectory(model, *kernels, motion); }, "t = ");
  // Through the base (r = 0, q2 = pi): singular.
  motion.path = segment(Eigen::Vector2d(-0.2, 0.0), Eigen::Vector2d(0.2, 0.0));
  expect_error([&] { trajectory(model, *kernels, motion); }, "singular");
  // Ending on the outer circle r = 0.5 (arm stretched): singular there.
  motion.path = segment(Eigen::Vector2d(0.3, 0.0), Eigen::Vector2d(0.5, 0.0));
  expect_error([&] { trajectory(model, *kernels, motion); }, "singular");
}

TEST(Trajectory, BranchFlipIsAnError) {
  // Numeric IK continued from sample to sample, past the base at 5 mm with only a few samples:
  // Newton from the prediction lands on the other elbow (det J changes sign).
  const Model model = robot("planar2r");
  const auto kernels = make_kernels(model, "generated");
  Motion motion;
  motion.path = segment(Eigen::Vector2d(-0.3, 0.005), Eigen::Vector2d(0.3, 0.005));
  motion.samples = 6;
  TrajectoryOptions options;
  options.branch = "numeric";
  options.q = Eigen::Vector2d(3.0, -2.5);
  expect_error([&] { trajectory(model, *kernels, motion, options); }, "branch flip");
}

TEST(Puma560, LineAndArcEndToEnd) {
  const Model model = robot("puma560");
  const auto kernels = make_kernels(model, "generated");
  TrajectoryOptions options;
  options.q = (Eigen::VectorXd(6) << 0, 0.5, -0.5, 0, 0.3, 0).finished();  // start of numeric IK
  Motion line;
  line.path = segment(Eigen::Vector3d(0.5, -0.15, 0.3), Eigen::Vector3d(0.4, 0.2, 0.5));
  line.duration = 1.0;
  line.samples = 200;
  Motion arc = line;
  arc.path = arc_path(Eigen::Vector3d(0.5, -0.15, 0.3), Eigen::Vector3d(0.3, 0.0, 0.3), 1.0);
  for (const Motion& motion : {line, arc}) {
    const Trajectory tr = trajectory(model, *kernels, motion, options);
    for (int i = 0; i <= 200; i += 50) {
      const Eigen::VectorXd q = tr.q.col(i);
      EXPECT_MATRIX_NEAR(kernels->position(q), tr.u.col(i), 1e-11);
      EXPECT_MATRIX_NEAR(kernels->J(q) * tr.qd.col(i), tr.ud.col(i), 1e-10);
      EXPECT_MATRIX_NEAR(kernels->tau(q, tr.qd.col(i), tr.qdd.col(i)), tr.tau.col(i), 1e-12);
    }
    const EnergyReport e = energy(tr);
    EXPECT_GT(e.E, 0);
    EXPECT_LT(std::abs(e.energy_balance_residual), 1e-4 * e.E) << to_string(motion.path.kind);
  }
}

TEST(Puma3, VerticalPlaneWithReducedJoints) {
  // rows x, z and joints 2, 3 with q1 = 0 (the thesis's vertical plane): joint 1 stays fixed
  // and only joints 2, 3 count.
  const Model model = robot("puma3");
  const auto kernels = make_kernels(model, "generated");
  TrajectoryOptions options;
  options.selection = make_selection(model, {0, 2}, {1, 2});
  options.q = Eigen::Vector3d(0, 0.3, 0.4);
  const Eigen::VectorXd start = kernels->position(options.q);
  Motion motion;
  motion.path = segment(Eigen::Vector2d(start[0], start[2]), Eigen::Vector2d(start[0] - 0.1, start[2] + 0.1));
  motion.samples = 100;
  const Trajectory tr = trajectory(model, *kernels, motion, options);
  EXPECT_EQ(tr.q.rows(), 2);
  EXPECT_MATRIX_NEAR(tr.q.col(0), Eigen::Vector2d(0.3, 0.4), 1e-9);
  const EnergyReport e = energy(tr);
  EXPECT_EQ(e.E_joint.size(), 2);
  EXPECT_LT(std::abs(e.energy_balance_residual), 1e-6);
}

}  // namespace
}  // namespace dhgen
