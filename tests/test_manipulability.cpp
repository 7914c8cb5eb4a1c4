// analysis/manipulability.hpp: the check values of docs/methods.md §5–6, the thesis's sound
// ellipse tables (thesis-tables.yaml: planar2r_velocity_ellipses, planar2r_acceleration_ellipses,
// puma3_vertical_plane_ellipses, puma3_horizontal_plane_ellipses) to their printed digits,
// the eigen procedure against the sampling procedure and against the shape matrices, the three
// backends against each other, singular configurations, and the `dhgen ellipse` command.
//
// Configurations for the thesis's points come from the closed forms written out here (the 2R
// of docs/methods.md §3, and the PUMA wrist centre as a 2R in the arm's vertical plane).
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "analysis/ik.hpp"
#include "analysis/manipulability.hpp"
#include "backends.hpp"
#include "model.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using test::RandomStates;

constexpr double pi = 3.14159265358979323846;

Model robot(const std::string& name) { return load_model(test::robot_path(name)); }

/// |computed - printed| within half a unit of the printed value's last digit, or of its sixth
/// significant digit if that is coarser. The thesis prints six significant digits (Mathematica's
/// default, which drops trailing zeros: 0.46119 is 0.461190); thesis-tables.yaml pads a few of
/// them with a zero beyond the sixth (1.008770, 1.122600), which carries no information.
void expect_printed(double computed, const std::string& printed, const std::string& what) {
  const auto dot = printed.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(printed.size() - dot - 1);
  const double value = std::stod(printed);
  const double sixth = value == 0 ? 0 : std::pow(10.0, std::floor(std::log10(std::abs(value))) - 5);
  const double tolerance = 0.5 * std::max(std::pow(10.0, -decimals), sixth) * (1 + 1e-9);
  EXPECT_NEAR(computed, value, tolerance) << what << " (printed " << printed << ")";
}

// ---- configurations from closed forms --------------------------------------------------

/// Planar 2R inverse position (docs/methods.md §3), a1 = a2 = 0.25; elbow-down is q2 > 0.
VectorXd planar2r_q(double x, double y, bool elbow_down) {
  const double a1 = 0.25, a2 = 0.25;
  const double c2 = (x * x + y * y - a1 * a1 - a2 * a2) / (2 * a1 * a2);
  const double q2 = (elbow_down ? 1 : -1) * std::acos(std::clamp(c2, -1.0, 1.0));
  const double q1 = std::atan2(y, x) - std::atan2(a2 * std::sin(q2), a1 + a2 * std::cos(q2));
  return Eigen::Vector2d(q1, q2);
}

/// PUMA first three joints, left arm, wrist centre at `p` (robots/puma3.yaml). With
/// theta_i = q_i + offset_i the wrist centre is x + i y = e^{i th1} (rho - i g), z = h + zeta,
/// where (rho, zeta) = k (cos th2, sin th2) + L (cos(th23 + beta), sin(th23 + beta)), a 2R of
/// links k and L = sqrt(l² + f²) with elbow angle phi = th3 + beta, beta = atan2(f, l).
/// Left arm: rho < 0. `phi_positive` picks the elbow; the thesis's "codo abajo" rows are
/// phi < 0 (q2 > 0 there), which ik.hpp calls left-down (rho (f s3 - l c3) > 0).
VectorXd puma3_left_q(const Model& model, const Eigen::Vector3d& p, bool phi_positive) {
  const NumericModel nm = evaluate_model(model);
  const double h = nm.links[0].d, g = nm.links[1].d, k = nm.links[1].a, l = nm.links[2].a,
               f = nm.links[3].d;
  const double L = std::hypot(l, f), beta = std::atan2(f, l);
  const double rho = -std::sqrt(p.x() * p.x() + p.y() * p.y() - g * g), zeta = p.z() - h;
  const double th1 = std::atan2(p.y(), p.x()) - std::atan2(-g, rho);
  const double c = (rho * rho + zeta * zeta - k * k - L * L) / (2 * k * L);
  const double phi = (phi_positive ? 1 : -1) * std::acos(std::clamp(c, -1.0, 1.0));
  const double th2 = std::atan2(zeta, rho) - std::atan2(L * std::sin(phi), k + L * std::cos(phi));
  const double th3 = phi - beta;
  const Eigen::Vector3d theta(th1, th2, th3);
  Eigen::Vector3d q;
  for (int i = 0; i < 3; ++i) q(i) = std::remainder(theta(i) - nm.links[i].theta, 2 * pi);
  return q;
}

// ---- docs/methods.md check values -----------------------------------------------------------

TEST(Manipulability, Planar2rCheckPointBothBranches) {
  const Model model = robot("planar2r");
  const auto kernels = make_kernels(model, "generated");
  for (bool elbow_down : {true, false}) {
    const VectorXd q = planar2r_q(0.25, 0.0, elbow_down);
    ASSERT_EQ(q(1) > 0, elbow_down);
    EXPECT_NEAR((kernels->position(q).head(2) - Eigen::Vector2d(0.25, 0)).norm(), 0, 1e-15);
    const Manipulability r = manipulability(*kernels, q, make_selection(model));
    const std::string branch = elbow_down ? "elbow-down" : "elbow-up";
    expect_printed(r.velocity.semi_axes(0), "0.306186", branch + " major");
    expect_printed(r.velocity.semi_axes(1), "0.176777", branch + " minor");
    EXPECT_NEAR(r.velocity.angles(0), elbow_down ? 2.0944 : pi - 2.0944, 0.5e-4) << branch;
  }
}

TEST(Manipulability, DciExtremesOfPlanar2r) {
  const Model model = robot("planar2r");
  const auto kernels = make_kernels(model, "generated");
  const auto dci = [&](double q2) {
    return dynamic_conditioning_index(kernels->M(Eigen::Vector2d(0.4, q2)));
  };
  expect_printed(dci(0.0), "0.00667318", "mu at q2 = 0");
  expect_printed(dci(pi), "0.00016276", "mu at q2 = pi");
  for (int i = 1; i < 100; ++i) {
    const double q2 = pi * i / 100;
    EXPECT_LT(dci(q2), dci(0.0));
    EXPECT_GT(dci(q2), dci(pi));
  }
}

TEST(Manipulability, BestKappaROfPlanar2rIsIndependentOfQ1) {
  const Model model = robot("planar2r");
  const auto kernels = make_kernels(model, "generated");
  for (double q1 : {0.0, -2.0, 1.3}) {
    const auto [q2, kappa_r] = best_kappa_r(*kernels, q1);
    expect_printed(kappa_r, "0.618034", "best kappa_r");
    expect_printed(q2, "2.30052", "its q2");
  }
}

// ---- the thesis's sound tables ------------------------------------------------------------

using Row = std::vector<std::string>;

double num(const std::string& s) { return std::stod(s); }

/// Point i of a table: its first column is a uniform grid of ten steps whose values are printed
/// rounded (0.093648 for 0.0936477), so the grid is rebuilt from its printed ends.
double grid(const std::vector<Row>& rows, std::size_t i) {
  const double first = num(rows.front()[0]), last = num(rows.back()[0]);
  const double x =
      first + (last - first) * static_cast<double>(i) / static_cast<double>(rows.size() - 1);
  expect_printed(x, rows[i][0], "grid point");
  return x;
}

/// thesis-tables.yaml planar2r_velocity_ellipses: [r, s_a, s_b, psi_cab, psi_car], points (r, 0).
const std::vector<Row> planar2r_velocity_rows = {
    {"0.0001", "0.250000", "0.000100", "3.14139", "0.00020"},
    {"0.05008", "0.250052", "0.049818", "3.0371", "0.10449"},
    {"0.10006", "0.250945", "0.097667", "2.90334", "0.23825"},
    {"0.15004", "0.255833", "0.139862", "2.69447", "0.44712"},
    {"0.20002", "0.272401", "0.168242", "2.38331", "0.75828"},
    {"0.2500", "0.306186", "0.176777", "2.0944", "1.04712"},
    {"0.29998", "0.351127", "0.170873", "1.91652", "1.22507"},
    {"0.34996", "0.400836", "0.155892", "1.8088", "1.33279"},
    {"0.39994", "0.452633", "0.132573", "1.73386", "1.40773"},
    {"0.44992", "0.505476", "0.097069", "1.67116", "1.47043"},
    {"0.4999", "0.55891", "0.004472", "1.5748", "1.56679"}};

/// thesis-tables.yaml planar2r_acceleration_ellipses (m1 = m2 = 1 kg), same columns.
const std::vector<Row> planar2r_acceleration_rows = {
    {"0.00010", "14.1364", "0.0023283", "3.14125", "0.00034"},
    {"0.05008", "13.9042", "1.12222", "2.97649", "0.16510"},
    {"0.10006", "13.3275", "2.02147", "2.84152", "0.30007"},
    {"0.15004", "12.6571", "2.61848", "2.74919", "0.39240"},
    {"0.20002", "12.1131", "2.94517", "2.69517", "0.44643"},
    {"0.25000", "11.8269", "3.06748", "2.66610", "0.47549"},
    {"0.29998", "11.8744", "3.04476", "2.64600", "0.49559"},
    {"0.34996", "12.3388", "2.91770", "2.61851", "0.52308"},
    {"0.39994", "13.4020", "2.69766", "2.56292", "0.57867"},
    {"0.44992", "15.5796", "2.31330", "2.42943", "0.71216"},
    {"0.49990", "20.8379", "0.15759", "1.62533", "1.51626"}};

/// Checks the planar rows [r, s_a, s_b, psi_cab, psi_car] of the ellipse `pick` chooses, on
/// both branches, at the points q_of(grid point, cab). The psi_car of rows keyed in
/// `car_not_from_pose` is checked as pi - psi_cab instead (see below).
template <class Pick>
void expect_planar_rows(const Kernels& kernels, const Selection& s, const std::vector<Row>& rows,
                        const std::function<VectorXd(double, bool)>& q_of, Pick pick,
                        const std::set<std::string>& car_not_from_pose = {}) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    const double r = grid(rows, i);
    const Ellipsoid cab = pick(manipulability(kernels, q_of(r, true), s));
    const Ellipsoid car = pick(manipulability(kernels, q_of(r, false), s));
    const std::string where = "r = " + row[0];
    for (const Ellipsoid* e : {&cab, &car}) {
      expect_printed(e->semi_axes(0), row[1], where + " s_a");
      expect_printed(e->semi_axes(1), row[2], where + " s_b");
    }
    expect_printed(cab.angles(0), row[3], where + " psi_cab");
    if (car_not_from_pose.count(row[0]))
      EXPECT_NEAR(car.angles(0), pi - cab.angles(0), 1e-12) << where << ": mirror image of cab";
    else
      expect_printed(car.angles(0), row[4], where + " psi_car");
  }
}

Ellipsoid velocity_of(const Manipulability& r) { return r.velocity; }
Ellipsoid acceleration_of(const Manipulability& r) { return r.acceleration; }

TEST(ThesisTables, Planar2rVelocityAndAccelerationEllipses) {
  const Model model = robot("planar2r");
  const auto kernels = make_kernels(model, "generated");
  const Selection s = make_selection(model);
  const auto q_of = [](double r, bool cab) { return planar2r_q(r, 0.0, cab); };
  // Three psi_car entries of the velocity table do not follow from their poses. Two are pi
  // minus the *printed* psi_cab (pi - 1.8088 = 1.33279, pi - 1.5748 = 1.56679; the poses give
  // 1.332796 and 1.566795, one unit off in the last digit); at r = 0.25 the thesis prints
  // 1.04712 where the pose gives pi/3 = 1.047198 and pi - 2.0944 = 1.04719 (a misprint).
  expect_printed(pi - 1.8088, "1.33279", "thesis psi_car at r = 0.34996");
  expect_printed(pi - 1.5748, "1.56679", "thesis psi_car at r = 0.4999");
  EXPECT_NEAR(manipulability(*kernels, q_of(0.25, false), s).velocity.angles(0), pi / 3, 1e-12);
  expect_planar_rows(*kernels, s, planar2r_velocity_rows, q_of, velocity_of,
                     {"0.2500", "0.34996", "0.4999"});
  expect_planar_rows(*kernels, s, planar2r_acceleration_rows, q_of, acceleration_of);
}

/// thesis-tables.yaml puma3_vertical_plane_ellipses: q1 = 0, points (r, 0.14909, 0.6604), rows
/// x, z, joints 2, 3; [r, s_a, s_b, psi_cab, psi_car].
const std::vector<Row> puma3_vertical_rows = {
    {"0.008000", "0.432478", "0.007981", "3.07259", "0.06900"},
    {"0.093648", "0.432614", "0.093015", "3.02245", "0.11914"},
    {"0.179295", "0.434430", "0.174511", "2.88833", "0.25327"},
    {"0.264943", "0.443707", "0.245675", "2.67529", "0.46630"},
    {"0.350591", "0.473789", "0.292361", "2.3643", "0.77730"},
    {"0.436239", "0.532957", "0.305447", "2.08386", "1.05774"},
    {"0.521886", "0.610416", "0.294610", "1.91167", "1.22992"},
    {"0.607534", "0.695723", "0.268521", "1.80644", "1.33516"},
    {"0.693182", "0.784512", "0.228206", "1.73263", "1.40896"},
    {"0.778829", "0.875065", "0.166952", "1.67052", "1.47107"},
    {"0.864477", "0.966622", "0.000468", "1.57104", "1.57055"}};

TEST(ThesisTables, Puma3VerticalPlaneEllipses) {
  const Model model = robot("puma3");
  const auto kernels = make_kernels(model, "generated");
  const Selection s = make_selection(model, {0, 2}, {1, 2});
  const auto q_of = [&](double r, bool cab) {
    const Eigen::Vector3d p(r, 0.14909, 0.6604);
    const VectorXd q = puma3_left_q(model, p, !cab);
    EXPECT_NEAR(q(0), 0, 1e-12);  // the point lies in the arm's plane at q1 = 0
    EXPECT_EQ(q(1) > 0, cab) << "r = " << r;
    EXPECT_LT((kernels->position(q) - p).norm(), 1e-12);
    return q;
  };
  expect_planar_rows(*kernels, s, puma3_vertical_rows, q_of, velocity_of);
}

/// thesis-tables.yaml puma3_horizontal_plane_ellipsoids: points (x, 0, 0.6604), all three
/// joints; [x, s_a, s_b, s_c, psi_x, psi_y, psi_z]. They are the left-arm, elbow-down
/// (phi < 0) branch, the same as the vertical table's "cab" column; the left-up branch gives
/// the same semi-axes, psi_x and psi_y, and pi - psi_z.
const std::vector<Row> puma3_horizontal_rows = {
    {"0.15109", "0.457476", "0.0274998", "0.0206149", "1.71605", "0.151528", "1.52794"},
    {"0.223705", "0.46119", "0.17688", "0.144618", "2.26193", "0.730099", "1.37325"},
    {"0.29632", "0.471361", "0.270421", "0.212393", "2.31294", "0.862415", "1.21718"},
    {"0.368935", "0.494481", "0.354535", "0.258511", "2.21788", "0.926328", "1.01808"},
    {"0.44155", "0.535881", "0.433951", "0.281531", "2.06801", "1.008770", "0.79689"},
    {"0.514164", "0.593604", "0.510397", "0.284022", "1.93606", "1.122600", "0.59630"},
    {"0.586779", "0.661478", "0.585003", "0.271381", "1.83962", "1.237220", "0.43521"},
    {"0.659394", "0.734728", "0.658596", "0.246652", "1.76879", "1.333910", "0.31121"},
    {"0.732009", "0.810759", "0.731679", "0.209281", "1.71226", "1.411430", "0.21391"},
    {"0.804624", "0.888275", "0.804518", "0.152866", "1.66028", "1.476770", "0.12999"},
    {"0.877239", "0.966621", "0.877239", "0.000470834", "1.57104", "1.570560", "0.00034"}};

TEST(ThesisTables, Puma3HorizontalPlaneEllipsoids) {
  const Model model = robot("puma3");
  const auto kernels = make_kernels(model, "generated");
  const Selection s = make_selection(model);
  for (std::size_t i = 0; i < puma3_horizontal_rows.size(); ++i) {
    const Row& row = puma3_horizontal_rows[i];
    const Eigen::Vector3d p(grid(puma3_horizontal_rows, i), 0, 0.6604);
    for (bool down : {true, false}) {
      const VectorXd q = puma3_left_q(model, p, !down);
      ASSERT_LT((kernels->position(q) - p).norm(), 1e-12);
      const Manipulability r = manipulability(*kernels, q, s);
      const std::string where = "x = " + row[0] + (down ? " left-down" : " left-up");
      for (int i = 0; i < 3; ++i)
        expect_printed(r.velocity.semi_axes(i), row[1 + i], where + " semi-axis");
      expect_printed(r.velocity.angles(0), row[4], where + " psi_x");
      expect_printed(r.velocity.angles(1), row[5], where + " psi_y");
      expect_printed(down ? r.velocity.angles(2) : pi - r.velocity.angles(2), row[6],
                     where + " psi_z");
    }
  }
}

/// The branches of the thesis's rows by their names in analysis/ik.hpp: its "cab" columns are
/// elbow-down (planar 2R) and left-down (PUMA, both tables), "car" elbow-up and left-up.
TEST(ThesisTables, RowsAreTheNamedIkBranches) {
  const Model planar = robot("planar2r"), puma = robot("puma3");
  const auto k2 = make_kernels(planar, "generated"), k3 = make_kernels(puma, "generated");
  for (std::size_t i = 0; i < planar2r_velocity_rows.size(); ++i) {
    const double r = grid(planar2r_velocity_rows, i);
    for (bool cab : {true, false})
      EXPECT_MATRIX_NEAR(
          ik_solve(planar, *k2, Eigen::Vector2d(r, 0), cab ? "elbow-down" : "elbow-up").q,
          planar2r_q(r, 0, cab), 1e-9);
  }
  for (std::size_t i = 0; i < puma3_horizontal_rows.size(); ++i) {
    const Eigen::Vector3d horizontal(grid(puma3_horizontal_rows, i), 0, 0.6604),
        vertical(grid(puma3_vertical_rows, i), 0.14909, 0.6604);
    for (const Eigen::Vector3d& p : {horizontal, vertical})
      for (bool cab : {true, false})
        EXPECT_MATRIX_NEAR(ik_solve(puma, *k3, p, cab ? "left-down" : "left-up").q,
                           puma3_left_q(puma, p, !cab), 1e-8);
  }
}

std::string run(const std::string& args, int* status, bool merge_stderr = false);

// ---- the procedures agree -------------------------------------------------------------------

/// Rigorous bounds on sampled - eigen semi-axes, from the largest angle delta between any unit
/// vector and its nearest sample (pi/N on a circle of N points; the Fibonacci sphere's covering
/// radius, measured at about 2.7/sqrt(N), bounded here by 3/sqrt(N)).
void expect_sampling_agrees(const Ellipsoid& e, const VectorXd& sampled, int samples) {
  const int m = static_cast<int>(e.semi_axes.size());
  ASSERT_EQ(sampled.size(), m);
  const double delta = m == 2 ? pi / samples : 3 / std::sqrt(double(samples));
  const double a = e.semi_axes(0), c = e.semi_axes(m - 1), eps = 1e-12 * a;
  EXPECT_LE(sampled(0), a + eps);
  EXPECT_GE(sampled(0), a * std::cos(delta) - eps);
  EXPECT_GE(sampled(m - 1), c - eps);
  EXPECT_LE(sampled(m - 1), std::hypot(c, a * std::sin(delta)) + eps);
  if (m == 3) {
    // The middle one is the largest norm on the great circle orthogonal to the sampled major
    // preimage x, at an angle eps from the true one with (a² - b²) sin² eps <= a² sin² delta.
    const double b = e.semi_axes(1), sin2 = std::pow(a * std::sin(delta), 2) / (a * a - b * b);
    EXPECT_GE(sampled(1), b * std::cos(pi / samples) - eps);
    EXPECT_LE(sampled(1), std::sqrt(b * b + a * a * std::min(1.0, sin2)) + eps);
  }
}

TEST(Procedures, EigenAndSamplingAgreeToTheSamplingResolution) {
  RandomStates random(7);
  for (const auto& [name, samples] : std::vector<std::pair<std::string, int>>{
           {"planar2r", 0}, {"planar2r", 500}, {"puma3", 0}, {"puma3", 2000}}) {
    const Model model = robot(name);
    const auto kernels = make_kernels(model, "generated");
    const Selection s = make_selection(model);
    const int n = static_cast<int>(s.rows.size());
    const int used = samples > 0 ? samples
                     : n == 2    ? default_circle_samples
                                 : default_sphere_samples;
    ManipulabilityOptions options;
    options.samples = samples;
    for (int t = 0; t < 20; ++t) {
      const Manipulability r = manipulability(*kernels, random.vector(kernels->dof()), s, options);
      expect_sampling_agrees(r.velocity, r.velocity_sampled, used);
      expect_sampling_agrees(r.acceleration, r.acceleration_sampled, used);
    }
  }
  // At the thesis's resolution the planar 2R agrees to better than its 2e-5 (docs/methods.md §6).
  const Model model = robot("planar2r");
  const auto kernels = make_kernels(model, "generated");
  const Manipulability r =
      manipulability(*kernels, planar2r_q(0.25, 0, true), make_selection(model));
  EXPECT_LT(((r.acceleration_sampled - r.acceleration.semi_axes).array() /
             r.acceleration.semi_axes.array())
                .abs()
                .maxCoeff(),
            2e-5);
}

TEST(Procedures, SamplingCoversNonSquareMapsThroughTaskDirections) {
  // Only the row count matters: 2 or 3 task rows, any number of joints.
  EXPECT_EQ(sampled_semi_axes(MatrixXd::Identity(4, 4)).size(), 0);
  EXPECT_EQ(sampled_semi_axes(MatrixXd::Ones(1, 3)).size(), 0);
  MatrixXd wide(2, 3);
  wide << 3, 0, 0, 0, 0, 1;  // singular values 3, 1
  EXPECT_MATRIX_NEAR(sampled_semi_axes(wide), Eigen::Vector2d(3, 1), 1e-12);
  // Fewer joints than rows: the zero-padded semi-axes (the minor is 0).
  const VectorXd tall = sampled_semi_axes(Eigen::Vector3d(0, 2, 0), 2000);
  ASSERT_EQ(tall.size(), 3);
  EXPECT_NEAR(tall(0), 2, 2 * (1 - std::cos(3 / std::sqrt(2000.0))) + 1e-12);
  EXPECT_LT(tall(2), 2 * 3 / std::sqrt(2000.0));

  // The PUMA 560's 3 x 6 J and J M^-1, the Panda's 3 x 7, and the PUMA 3's x, z rows over all
  // three joints (2 x 3): the sampled semi-axes agree with the eigen procedure's to the
  // sampling's resolution (expect_sampling_agrees' bounds); relative to each semi-axis that is
  // ~1e-4 for the major at the sphere's default and 1e-3 for every axis on well-conditioned
  // states. (The minor's error grows like (sigma_max/sigma_min)² delta², as in the square case.)
  RandomStates random(19);
  for (const auto& [name, rows] : std::vector<std::pair<std::string, std::vector<int>>>{
           {"puma560", {}}, {"panda", {}}, {"puma3", {0, 2}}}) {
    const Model model = robot(name);
    const auto kernels = make_kernels(model, "generated");
    const Selection s = make_selection(model, rows);
    const int m = static_cast<int>(s.rows.size());
    ASSERT_NE(m, static_cast<int>(s.joints.size())) << name;
    const int used = m == 2 ? default_circle_samples : default_sphere_samples;
    int well_conditioned = 0;
    for (int t = 0; t < 10; ++t) {
      const VectorXd q = random.vector(kernels->dof(), 2.5);
      const Manipulability r = manipulability(*kernels, q, s);
      SCOPED_TRACE(name + " t = " + std::to_string(t));
      expect_sampling_agrees(r.velocity, r.velocity_sampled, used);
      expect_sampling_agrees(r.acceleration, r.acceleration_sampled, used);
      for (const auto& [e, sampled] : {std::pair{r.velocity, r.velocity_sampled},
                                       std::pair{r.acceleration, r.acceleration_sampled}}) {
        const VectorXd relative = ((sampled - e.semi_axes).array() / e.semi_axes.array()).abs();
        EXPECT_LT(relative(0), 2e-4)
            << "major: eigen " << e.semi_axes(0) << ", sampled " << sampled(0);
        if (e.kappa_r < 0.15) continue;
        ++well_conditioned;
        EXPECT_LT(relative.maxCoeff(), 1e-3)
            << "eigen " << e.semi_axes.transpose() << ", sampled " << sampled.transpose();
      }
    }
    EXPECT_GE(well_conditioned, 2) << name;
  }
  // The same map sampled in joint space when square and in task space otherwise agree too: a
  // square J padded with a zero column has the same semi-axes.
  const Model model = robot("puma3");
  const auto kernels = make_kernels(model, "generated");
  const MatrixXd J = kernels->J(Eigen::Vector3d(0.3, 0.8, -1.2));
  MatrixXd padded = MatrixXd::Zero(3, 4);
  padded.leftCols(3) = J;
  const VectorXd exact = Eigen::JacobiSVD<MatrixXd>(J).singularValues();
  EXPECT_LT(((sampled_semi_axes(J) - exact).array() / exact.array()).abs().maxCoeff(), 1e-3);
  EXPECT_LT(((sampled_semi_axes(padded) - exact).array() / exact.array()).abs().maxCoeff(), 1e-3);
}

TEST(Procedures, SemiAxesAreSingularValuesAndSolveTheShapeEquations) {
  RandomStates random(11);
  for (const std::string name : {"planar2r", "puma3", "puma560", "stanford", "panda"}) {
    const Model model = robot(name);
    const auto kernels = make_kernels(model, "numeric");
    const Selection s = make_selection(model);
    for (int t = 0; t < 10; ++t) {
      const VectorXd q = random.vector(kernels->dof(), 2.5);
      const Manipulability r = manipulability(*kernels, q, s);
      const MatrixXd J = kernels->J(q), M = kernels->M(q);
      // Semi-axes: the square roots of the eigenvalues of J Jᵀ, largest first.
      const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(J * J.transpose());
      EXPECT_MATRIX_NEAR(r.velocity.semi_axes, eig.eigenvalues().reverse().cwiseSqrt(), 1e-10);
      EXPECT_MATRIX_NEAR(r.velocity.semi_axes, Eigen::JacobiSVD<MatrixXd>(J).singularValues(),
                         1e-12);
      EXPECT_NEAR(r.kinematic.w, std::sqrt((J * J.transpose()).determinant()),
                  1e-10 * r.kinematic.w + 1e-14);
      // The tips s_i e_i lie on u̇ᵀ A u̇ = 1 and ũᵀ B ũ = 1; the axes are orthonormal.
      const MatrixXd A = velocity_shape(J), B = acceleration_shape(J, M);
      for (int i = 0; i < J.rows(); ++i) {
        const VectorXd u = r.velocity.semi_axes(i) * r.velocity.axes.col(i);
        const VectorXd a = r.acceleration.semi_axes(i) * r.acceleration.axes.col(i);
        EXPECT_NEAR(u.dot(A * u), 1.0, 1e-8) << name;
        EXPECT_NEAR(a.dot(B * a), 1.0, 1e-8) << name;
      }
      EXPECT_MATRIX_NEAR(r.velocity.axes.transpose() * r.velocity.axes,
                         MatrixXd::Identity(J.rows(), J.rows()), 1e-12);
      if (J.rows() == J.cols()) EXPECT_MATRIX_NEAR(acceleration_shape_square(J, M), B, 1e-8);
      // κ of A = (J Jᵀ)^-1 by its definition ‖A‖‖A^-1‖.
      const Eigen::JacobiSVD<MatrixXd> svdA(A);
      ASSERT_TRUE(r.kinematic.kappa_2 && r.kinematic.kappa_F);
      EXPECT_NEAR(*r.kinematic.kappa_2, svdA.singularValues()(0) / svdA.singularValues().tail(1)(0),
                  1e-7 * *r.kinematic.kappa_2);
      EXPECT_NEAR(*r.kinematic.kappa_F, A.norm() * A.inverse().norm(), 1e-7 * *r.kinematic.kappa_F);
      EXPECT_NEAR(r.kinematic.kappa_r, r.velocity.kappa_r, 1e-15);
      // At rest with gravity: M q̈ + g = 0, and the task acceleration J q̈ is the centre.
      const VectorXd qdd =
          M.ldlt().solve(-kernels->tau(q, VectorXd::Zero(q.size()), VectorXd::Zero(q.size())));
      EXPECT_MATRIX_NEAR(r.acceleration_center, J * qdd, 1e-9);
    }
  }
}

TEST(Procedures, AxesFollowTheSignRule) {
  EXPECT_MATRIX_NEAR(canonical_axis(Eigen::Vector3d(0.6, -0.8, 0)), Eigen::Vector3d(-0.6, 0.8, 0),
                     0);
  EXPECT_MATRIX_NEAR(canonical_axis(Eigen::Vector3d(-0.6, 0, 0.8)), Eigen::Vector3d(0.6, 0, -0.8),
                     0);
  EXPECT_MATRIX_NEAR(canonical_axis(Eigen::Vector3d(0, 0, -1)), Eigen::Vector3d(0, 0, 1), 0);
  EXPECT_MATRIX_NEAR(canonical_axis(Eigen::Vector2d(0.6, -0.8)), Eigen::Vector2d(-0.6, 0.8), 0);
  EXPECT_MATRIX_NEAR(canonical_axis(Eigen::Vector2d(-1, 0)), Eigen::Vector2d(1, 0), 0);
  // A horizontal major axis has ψ = 0, not π; a vertical one π/2.
  EXPECT_NEAR(ellipsoid_of_map(Eigen::Vector2d(-2, 1).asDiagonal()).angles(0), 0.0, 0);
  EXPECT_NEAR(ellipsoid_of_map(Eigen::Vector2d(1, -2).asDiagonal()).angles(0), pi / 2, 1e-15);
  const Ellipsoid e = ellipsoid_of_map(Eigen::Vector3d(1, 3, -2).asDiagonal());
  EXPECT_MATRIX_NEAR(e.semi_axes, Eigen::Vector3d(3, 2, 1), 1e-15);
  EXPECT_MATRIX_NEAR(e.angles, Eigen::Vector3d(pi / 2, 0, pi / 2), 1e-15);
  EXPECT_MATRIX_NEAR(e.axes.col(1), Eigen::Vector3d(0, 0, 1), 0);
}

/// ψ from atan2 reduced into [0, π), and the major axis oriented with it: at this point of the
/// 2R the major axis is horizontal to rounding, (1, -1.8e-13) under the 1e-12 tie threshold,
/// which once gave ψ = -1.8e-13.
void expect_psi_agrees_with_axis(const Ellipsoid& e, const std::string& what) {
  ASSERT_EQ(e.angles.size(), 1);
  const double psi = e.angles(0);
  EXPECT_GE(psi, 0.0) << what;
  EXPECT_LT(psi, pi) << what;
  EXPECT_GE(e.axes(1, 0), 0.0) << what;
  if (e.axes(1, 0) == 0) {
    EXPECT_GT(e.axes(0, 0), 0.0) << what;
  }
  EXPECT_MATRIX_NEAR(VectorXd(e.axes.col(0)), Eigen::Vector2d(std::cos(psi), std::sin(psi)), 1e-12);
}

TEST(Procedures, PsiIsInItsRangeAndAgreesWithTheAxisSign) {
  const Model model = robot("planar2r");
  for (const char* backend : {"generated", "numeric", "kdl"}) {
    const auto kernels = make_kernels(model, backend);
    const VectorXd q =
        ik_solve(model, *kernels, Eigen::Vector2d(0.125, 0.2165063509462), "elbow-down").q;
    const Manipulability r = manipulability(*kernels, q, make_selection(model));
    expect_psi_agrees_with_axis(r.velocity, std::string(backend) + " velocity");
    expect_psi_agrees_with_axis(r.acceleration, std::string(backend) + " acceleration");
    // The axis line is horizontal: ψ is 0 or π to rounding.
    EXPECT_NEAR(std::sin(r.velocity.angles(0)), 0, 1e-11) << backend;
  }
  // Axes within the tie threshold of horizontal, on either side and either sign.
  for (double y : {-1e-13, 1e-13, -0.0, 0.0})
    for (double x : {1.0, -1.0}) {
      MatrixXd G(2, 2);
      G.col(0) = 3 * Eigen::Vector2d(x, y).normalized();
      G.col(1) = Eigen::Vector2d(-y, x).normalized();
      expect_psi_agrees_with_axis(ellipsoid_of_map(G),
                                  "x = " + std::to_string(x) + ", y = " + std::to_string(y));
    }
  int status = 0;
  const auto j =
      nlohmann::json::parse(run("ellipse planar2r --point 0.125,0.2165063509462 --json", &status));
  ASSERT_EQ(status, 0);
  for (const char* ellipse : {"velocity", "acceleration"}) {
    const double psi = j[ellipse]["angles"][0].get<double>();
    EXPECT_GE(psi, 0.0) << ellipse;
    EXPECT_LT(psi, pi) << ellipse;
    EXPECT_GE(j[ellipse]["axes"][0][1].get<double>(), 0.0) << ellipse;
  }
}

TEST(Procedures, MassMatrixNotPositiveDefiniteSaysWhereAndWhat) {
  std::string text = R"(
name: massless2r
task: [x, y]
gravity: [0, -9.81, 0]
links:
  - {joint: revolute, a: 0.25, alpha: 0, d: 0, theta: 0, mass: 0, com: [0, 0, 0], inertia: [0, 0, 0]}
  - {joint: revolute, a: 0.25, alpha: 0, d: 0, theta: 0, mass: 0, com: [0, 0, 0], inertia: [0, 0, 0]}
)";
  const Model model = load_model_text(text, "<massless2r>");
  const auto kernels = make_kernels(model, "numeric");
  try {
    manipulability(*kernels, Eigen::Vector2d(0.3, 1.25), make_selection(model));
    ADD_FAILURE() << "expected std::domain_error";
  } catch (const std::domain_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("q = [0.3, 1.25]"), std::string::npos) << what;
    EXPECT_NE(what.find("no acceleration ellipse"), std::string::npos) << what;
    EXPECT_NE(what.find("not positive definite"), std::string::npos) << what;
  }
  try {
    acceleration_map(kernels->J(Eigen::Vector2d(0.3, 1.25)), MatrixXd::Zero(2, 2));
    ADD_FAILURE() << "expected std::domain_error";
  } catch (const std::domain_error& e) {
    EXPECT_NE(std::string(e.what()).find("no acceleration ellipse"), std::string::npos) << e.what();
  }
}

TEST(Procedures, DciOrdersDiagonalFirstThenUpperTriangleByRows) {
  MatrixXd M(3, 3);
  M << 6, 1, 2, 1, 4, 3, 2, 3, 2;  // tr/n = 4
  Eigen::VectorXd expected(6);
  expected << 2, 0, -2, 1, 2, 3;  // E11 E22 E33 E12 E13 E23
  EXPECT_MATRIX_NEAR(dci_deviation(M), expected, 0);
  EXPECT_DOUBLE_EQ(dynamic_conditioning_index(M), 0.5 * expected.squaredNorm());
  VectorXd w = VectorXd::Zero(6);
  w(5) = 2;  // weighs E23 alone
  EXPECT_DOUBLE_EQ(dynamic_conditioning_index(M, w), 9.0);
  EXPECT_THROW(dynamic_conditioning_index(M, VectorXd::Ones(3)), std::invalid_argument);
}

// ---- backends, reductions, singularities ---------------------------------------------------

TEST(Backends, GeneratedNumericAndKdlGiveTheSameEllipses) {
  RandomStates random(3);
  for (const std::string name : {"planar2r", "puma3", "puma560", "stanford", "panda"}) {
    const Model model = robot(name);
    const Selection s = make_selection(model);
    std::vector<std::unique_ptr<Kernels>> backends;
    for (const char* b : {"generated", "numeric", "kdl"})
      backends.push_back(make_kernels(model, b));
    for (int t = 0; t < 10; ++t) {
      const VectorXd q = random.vector(model.dof(), 2.5);
      const Manipulability ref = manipulability(*backends[1], q, s);
      for (const int b : {0, 2}) {
        const Manipulability r = manipulability(*backends[b], q, s);
        const std::string what = name + " " + backends[b]->backend();
        SCOPED_TRACE(what);
        EXPECT_MATRIX_NEAR(r.velocity.semi_axes, ref.velocity.semi_axes, 1e-9);
        EXPECT_MATRIX_NEAR(r.velocity.axes, ref.velocity.axes, 1e-7);
        EXPECT_MATRIX_NEAR(r.acceleration.semi_axes, ref.acceleration.semi_axes, 1e-9);
        EXPECT_MATRIX_NEAR(r.acceleration.axes, ref.acceleration.axes, 1e-7);
        EXPECT_MATRIX_NEAR(r.acceleration_center, ref.acceleration_center, 1e-9);
        EXPECT_NEAR(r.dci, ref.dci, 1e-9 * ref.dci) << what;
        EXPECT_NEAR(r.det_M, ref.det_M, 1e-9 * std::abs(ref.det_M)) << what;
        EXPECT_MATRIX_NEAR(r.static_torque, ref.static_torque, 1e-9);
      }
    }
  }
}

TEST(Reduction, VerticalPlaneSelectsRowsAndColumns) {
  const Model model = robot("puma3");
  const auto kernels = make_kernels(model, "numeric");
  const Selection s = make_selection(model, {2, 0}, {2, 1});  // order does not matter
  EXPECT_EQ(s.rows, (std::vector<int>{0, 2}));
  EXPECT_EQ(s.joints, (std::vector<int>{1, 2}));
  const Eigen::Vector3d q(0.4, 0.7, -1.9);
  const Manipulability r = manipulability(*kernels, q, s);
  const MatrixXd J = kernels->J(q)({0, 2}, {1, 2}), M = kernels->M(q)({1, 2}, {1, 2});
  EXPECT_MATRIX_NEAR(r.velocity.semi_axes, Eigen::JacobiSVD<MatrixXd>(J).singularValues(), 1e-12);
  EXPECT_MATRIX_NEAR(r.acceleration.semi_axes,
                     Eigen::JacobiSVD<MatrixXd>(J * M.inverse()).singularValues(), 1e-10);
  EXPECT_MATRIX_NEAR(r.static_torque, kernels->g(q).tail(2), 1e-15);
  EXPECT_NEAR(r.det_M, M.determinant(), 1e-12 * M.determinant());
  EXPECT_EQ(r.velocity.angles.size(), 1);

  EXPECT_THROW(make_selection(robot("planar2r"), {2}), std::invalid_argument);  // no z row
  EXPECT_THROW(make_selection(model, {0, 0}), std::invalid_argument);
  EXPECT_THROW(make_selection(model, {}, {3}), std::invalid_argument);
  EXPECT_THROW(manipulability(*kernels, VectorXd::Zero(2), s), std::invalid_argument);
}

TEST(Singular, Planar2rStretchedAndFoldedAreFlaggedAndFinite) {
  const Model model = robot("planar2r");
  const Selection s = make_selection(model);
  for (const char* backend : {"generated", "numeric", "kdl"}) {
    const auto kernels = make_kernels(model, backend);
    for (double q2 : {0.0, pi, -pi}) {
      const Manipulability r = manipulability(*kernels, Eigen::Vector2d(0.7, q2), s);
      EXPECT_TRUE(r.kinematic.singular) << backend << " q2 = " << q2;
      EXPECT_TRUE(r.near_singular);
      EXPECT_FALSE(r.kinematic.kappa_2.has_value());
      EXPECT_FALSE(r.kinematic.kappa_F.has_value());
      EXPECT_NEAR(r.kinematic.w, 0, 1e-15);
      EXPECT_NEAR(r.velocity.semi_axes(1), 0, 1e-15);
      EXPECT_NEAR(r.acceleration.semi_axes(1), 0, 1e-12);
      for (const VectorXd& v :
           {r.velocity.semi_axes, r.velocity.angles, r.velocity_sampled, r.acceleration.semi_axes,
            r.acceleration.angles, r.acceleration_sampled, r.acceleration_center, r.static_torque,
            VectorXd(r.velocity.axes.reshaped()), VectorXd(r.acceleration.axes.reshaped())})
        EXPECT_TRUE(v.allFinite());
      EXPECT_TRUE(std::isfinite(r.kinematic.kappa_r) && std::isfinite(r.acceleration.kappa_r));
      EXPECT_THROW(velocity_shape(kernels->J(r.q)), std::domain_error);
      EXPECT_THROW(acceleration_shape(kernels->J(r.q), kernels->M(r.q)), std::domain_error);
    }
    // Close to the boundary: near-singular, but a number.
    const Manipulability r = manipulability(*kernels, Eigen::Vector2d(0.7, 1e-3), s);
    EXPECT_FALSE(r.kinematic.singular);
    EXPECT_TRUE(r.near_singular);
    ASSERT_TRUE(r.kinematic.kappa_2.has_value());
    EXPECT_TRUE(std::isfinite(*r.kinematic.kappa_2));
    EXPECT_FALSE(manipulability(*kernels, Eigen::Vector2d(0.7, 2.0), s).near_singular);
  }
}

// ---- the command line -------------------------------------------------------------------

/// Runs `dhgen args`; returns its standard output, or with `merge_stderr` both streams.
std::string run(const std::string& args, int* status, bool merge_stderr) {
  const std::string command =
      std::string(DHGEN_BINARY) + " " + args + (merge_stderr ? " 2>&1" : " 2>/dev/null");
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe.get())) out.append(buffer, n);
  *status = pclose(pipe.release());
  return out;
}

TEST(EllipseCli, JsonHasTheContractKeys) {
  int status = 0;
  const VectorXd q = planar2r_q(0.25, 0, true);
  const std::string out = run(
      "ellipse planar2r --json --q " + std::to_string(q(0)) + "," + std::to_string(q(1)), &status);
  ASSERT_EQ(status, 0) << out;
  const auto j = nlohmann::json::parse(out);
  for (const char* key : {"q", "w", "kappa_2", "kappa_F", "kappa_r", "velocity", "acceleration",
                          "dci", "det_M", "static_torque"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"semi_axes", "axes", "angles", "sampled_semi_axes"})
    EXPECT_TRUE(j["velocity"].contains(key)) << key;
  for (const char* key : {"semi_axes", "axes", "angles", "kappa_r", "center", "sampled_semi_axes"})
    EXPECT_TRUE(j["acceleration"].contains(key)) << key;
  EXPECT_NEAR(j["velocity"]["semi_axes"][0].get<double>(), 0.306186, 1e-5);
  EXPECT_EQ(j["velocity"]["axes"].size(), 2u);
  EXPECT_EQ(j["velocity"]["axes"][0].size(), 2u);
  EXPECT_FALSE(j["singular"].get<bool>());
}

TEST(EllipseCli, ReportsSingularAndReducedPlane) {
  int status = 0;
  std::string out = run("ellipse planar2r --json --q 0.3,0", &status);
  ASSERT_EQ(status, 0) << out;
  auto j = nlohmann::json::parse(out);
  EXPECT_TRUE(j["singular"].get<bool>());
  EXPECT_TRUE(j["kappa_2"].is_null());
  out = run("ellipse planar2r --q 0.3,0", &status);
  EXPECT_EQ(status, 0);
  EXPECT_NE(out.find("SINGULAR"), std::string::npos) << out;
  EXPECT_EQ(out.find("nan"), std::string::npos) << out;

  out = run("ellipse puma3 --json --q 0,1.36448,-2.67675 --rows x,z --joints 2,3 --backend kdl",
            &status);
  ASSERT_EQ(status, 0) << out;
  j = nlohmann::json::parse(out);
  EXPECT_NEAR(j["velocity"]["semi_axes"][0].get<double>(), 0.43443, 1e-4);
  EXPECT_EQ(j["static_torque"].size(), 2u);

  out = run("ellipse puma3 --json --point 0.44155,0,0.6604 --branch left-down", &status);
  ASSERT_EQ(status, 0) << out;
  j = nlohmann::json::parse(out);
  EXPECT_NEAR(j["velocity"]["angles"][1].get<double>(), 1.00877, 1e-5);
  EXPECT_EQ(j["ik"]["branch"], "left-down");

  out = run("ellipse planar2r --point 0.25,0 --branch elbow-up", &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("branch elbow-up"), std::string::npos) << out;
  EXPECT_NE(out.find("1.0472 rad"), std::string::npos) << out;

  out = run("ellipse puma560 --json --q 0.3,0.3,0.3,0.3,0.3,0.3", &status);
  ASSERT_EQ(status, 0) << out;
  j = nlohmann::json::parse(out);
  for (const char* ellipse : {"velocity", "acceleration"}) {
    ASSERT_TRUE(j[ellipse]["sampled_semi_axes"].is_array()) << ellipse;
    EXPECT_EQ(j[ellipse]["sampled_semi_axes"].size(), 3u);
    ASSERT_TRUE(j[ellipse]["sampling_difference"].is_array()) << ellipse;
    for (int i = 0; i < 3; ++i)
      EXPECT_LT(std::abs(j[ellipse]["sampling_difference"][i].get<double>()),
                2e-2 * j[ellipse]["semi_axes"][i].get<double>())
          << ellipse << " " << i;
  }
  out = run("ellipse puma3 --q 0,1.36448,-2.67675 --rows x,z", &status);
  EXPECT_EQ(status, 0);
  EXPECT_NE(out.find("sampled (3600 points)"), std::string::npos) << out;
  EXPECT_EQ(out.find("n/a"), std::string::npos) << out;

  out = run("ellipse planar2r --point 0.6,0", &status, true);
  EXPECT_NE(status, 0);
  out = run("ellipse planar2r --q 0,1 --point 0.2,0", &status, true);
  EXPECT_NE(status, 0);
  out = run("ellipse planar2r --q 0,1 --rows x,z", &status, true);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("not a task row"), std::string::npos) << out;
}

TEST(EllipseCli, StartSelectsTheNumericBranch) {
  // Two starts on either side of the PUMA 560's elbow: two configurations reaching the point.
  int status = 0;
  const std::string point = "--point 0.4,0.2,0.3";
  std::vector<VectorXd> qs;
  for (const char* start : {"0.8,1.5,-3.4,0,0,0", "0.8,-0.3,0.3,0,0,0"}) {
    const std::string out = run("ellipse puma560 --json " + point + " --start " + start, &status);
    ASSERT_EQ(status, 0) << out;
    const auto j = nlohmann::json::parse(out);
    EXPECT_EQ(j["ik"]["branch"], "numeric");
    for (const char* key : {"on_boundary", "near_singular", "iterations", "residual"})
      EXPECT_TRUE(j["ik"].contains(key)) << key;
    EXPECT_FALSE(j["ik"]["on_boundary"].get<bool>());
    EXPECT_GE(j["ik"]["iterations"].get<int>(), 1);  // the start is not on the point
    EXPECT_LT(j["ik"]["residual"].get<double>(), 1e-9);
    VectorXd q(6);
    for (int i = 0; i < 6; ++i) q(i) = j["q"][i].get<double>();
    qs.push_back(q);
  }
  const Model model = robot("puma560");
  const auto kernels = make_kernels(model, "generated");
  for (const VectorXd& q : qs)
    EXPECT_MATRIX_NEAR(kernels->position(q), Eigen::Vector3d(0.4, 0.2, 0.3), 1e-9);
  EXPECT_GT(std::abs(qs[0](2) - qs[1](2)), 0.5) << "the starts should select different elbows";

  // The text report says how IK went.
  std::string out = run("ellipse puma560 " + point + " --start 0.8,1.5,-3.4,0,0,0", &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("branch numeric"), std::string::npos) << out;
  EXPECT_NE(out.find("iterations, from --start"), std::string::npos) << out;

  // --start needs --point, dof values, and the numeric branch.
  out = run("ellipse puma560 --q 0,0,0,0,0,0 --start 0,0,0,0,0,0", &status, true);
  EXPECT_NE(status, 0);
  out = run("ellipse puma560 " + point + " --start 0,0,0", &status, true);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("--start"), std::string::npos) << out;
  out = run("ellipse planar2r --point 0.25,0 --branch elbow-up --start 0,1", &status, true);
  EXPECT_NE(status, 0);
  EXPECT_NE(out.find("numeric"), std::string::npos) << out;
  // Without --branch, --start on a model with a closed form means the numeric branch.
  out = run("ellipse planar2r --json --point 0.25,0 --start 0,-1", &status);
  ASSERT_EQ(status, 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["ik"]["branch"], "numeric");
  EXPECT_LT(j["q"][1].get<double>(), 0) << "the start selects elbow-up";
}

}  // namespace
}  // namespace dhgen
