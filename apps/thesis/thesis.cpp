#include "thesis/thesis.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "analysis/ik.hpp"
#include "analysis/manipulability.hpp"
#include "backends.hpp"
#include "model.hpp"
#include "output/csv.hpp"

namespace dhgen {

namespace {

constexpr double pi = 3.14159265358979323846;

using Rows = std::vector<std::vector<std::string>>;

/// The published tables, as printed.
class Tables {
 public:
  explicit Tables(const std::string& path) : path_(path) {
    try {
      root_ = YAML::LoadFile(path);
    } catch (const YAML::Exception& e) {
      throw std::runtime_error("cannot read the thesis's tables " + path + ": " + e.what());
    }
  }
  /// `table`'s `key` (a list of rows of scalars), each scalar as printed.
  Rows rows(const std::string& table, const std::string& key = "rows") const {
    const YAML::Node node = find(table)[key];
    if (!node || !node.IsSequence()) missing(table + "." + key);
    Rows rows;
    for (const YAML::Node& row : node) {
      std::vector<std::string> cells;
      for (const YAML::Node& cell : row) cells.push_back(cell.Scalar());
      rows.push_back(cells);
    }
    return rows;
  }
  /// `table`'s `key`'s field `field`, a list of scalars as printed.
  std::vector<std::string> list(const std::string& table, const std::string& key,
                                const std::string& field) const {
    const YAML::Node node = find(table)[key][field];
    if (!node || !node.IsSequence()) missing(table + "." + key + "." + field);
    std::vector<std::string> items;
    for (const YAML::Node& item : node) items.push_back(item.Scalar());
    return items;
  }
  /// `table`'s `key`'s field `field`, as printed.
  std::string scalar(const std::string& table, const std::string& key,
                     const std::string& field) const {
    const YAML::Node node = find(table)[key][field];
    if (!node || !node.IsScalar()) missing(table + "." + key + "." + field);
    return node.Scalar();
  }

 private:
  YAML::Node find(const std::string& table) const {
    const YAML::Node node = root_[table];
    if (!node) missing(table);
    return node;
  }
  [[noreturn]] void missing(const std::string& what) const {
    throw std::runtime_error(path_ + ": the thesis's tables have no '" + what + "'");
  }
  std::string path_;
  YAML::Node root_;
};

/// Point i of a table whose first column is a uniform grid printed rounded (0.093648 for
/// 0.0936477): the grid is rebuilt from its printed ends.
double grid(const Rows& rows, std::size_t i, std::size_t column = 0) {
  const double first = printed(rows.front()[column]).value,
               last = printed(rows.back()[column]).value;
  return first + (last - first) * static_cast<double>(i) / static_cast<double>(rows.size() - 1);
}

/// `quantity` is "COLUMN (UNIT)" or "COLUMN".
ThesisComparison compare(const std::string& quantity, double dhgen, const std::string& thesis,
                         const std::string& note = "") {
  return {quantity, quantity.substr(0, quantity.find(' ')), dhgen, printed(thesis), note};
}

/// The arms and their kernels.
struct Arm {
  Model model;
  std::unique_ptr<Kernels> kernels;
  Arm(const std::string& name, const std::string& backend)
      : model(load_model(resolve_model_path(name))), kernels(make_kernels(model, backend)) {}
  Manipulability at(const Eigen::VectorXd& point, const std::string& branch,
                    const Selection& s) const {
    ManipulabilityOptions options;
    options.sample = false;
    return manipulability(*kernels, ik_solve(model, *kernels, point, branch).q, s, options);
  }
};

/// Why a printed ψ of the elbow-up ("car") column differs from its pose, when it does: the
/// thesis printed π minus its *printed* elbow-down value, or misprinted it.
std::string car_note(const ThesisComparison& car, const std::string& cab_printed) {
  if (car.agrees()) return "";
  const double mirrored = pi - printed(cab_printed).value;
  if (std::abs(mirrored - car.thesis->value) <= car.thesis->tolerance())
    return fmt::format(
        "the thesis printed pi - its printed psi_cab ({:.6f}), one unit off in "
        "the last digit; the pose gives {:.6f}",
        mirrored, car.dhgen);
  return fmt::format("misprint in the thesis: the pose gives {:.6f}, and pi - its psi_cab = {:.6f}",
                     car.dhgen, mirrored);
}

/// Tables 4.3, 4.5, 5.2: [r, s_a, s_b, psi_cab, psi_car] at points `point(r)` on the branches
/// `cab` and `car`, ellipse chosen by `pick`.
template <class Point, class Pick>
ThesisTable planar_table(const Arm& arm, const Selection& s, const Rows& rows, Point point,
                         const std::string& cab, const std::string& car, Pick pick,
                         const std::string& unit) {
  ThesisTable table;
  double branch_spread = 0;  // semi-axes of cab vs car
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const Eigen::VectorXd p = point(grid(rows, i));
    const Ellipsoid down = pick(arm.at(p, cab, s)), up = pick(arm.at(p, car, s));
    branch_spread = std::max(
        branch_spread, (down.semi_axes - up.semi_axes).cwiseAbs().maxCoeff() / down.semi_axes(0));
    ThesisRow out{row[0], {}};
    out.values.push_back(compare("s_a (" + unit + ")", down.semi_axes(0), row[1]));
    out.values.push_back(compare("s_b (" + unit + ")", down.semi_axes(1), row[2]));
    out.values.push_back(compare("psi_cab (rad, " + cab + ")", down.angles(0), row[3]));
    ThesisComparison psi_car = compare("psi_car (rad, " + car + ")", up.angles(0), row[4]);
    psi_car.note = car_note(psi_car, row[3]);
    out.values.push_back(psi_car);
    table.rows.push_back(out);
  }
  table.notes = fmt::format(
      "Points: the radii are printed rounded; dhgen uses the uniform grid between the printed "
      "ends. Semi-axes are the {} branch's; the {} branch gives the same ones (largest relative "
      "difference {:.1e}). psi is the line angle of the major axis in [0, pi).",
      cab, car, branch_spread);
  return table;
}

ThesisTable horizontal_table(const Arm& arm, const Rows& rows) {
  ThesisTable table;
  const Selection s = make_selection(arm.model);
  const char* const names[] = {"s_a (m/s)",   "s_b (m/s)",   "s_c (m/s)",
                               "Psi_x (rad)", "Psi_y (rad)", "Psi_z (rad)"};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Ellipsoid e = arm.at(Eigen::Vector3d(grid(rows, i), 0, 0.6604), "left-down", s).velocity;
    ThesisRow out{rows[i][0], {}};
    for (int j = 0; j < 6; ++j)
      out.values.push_back(
          compare(names[j], j < 3 ? e.semi_axes(j) : e.angles(j - 3), rows[i][1 + j]));
    table.rows.push_back(out);
  }
  table.notes =
      "Points (x, 0, 0.6604), all three joints, the left-down branch (the vertical "
      "table's cab); left-up gives the same semi-axes, Psi_x and Psi_y, and pi - Psi_z. "
      "Psi are acos of the major axis's components (sign: y component >= 0).";
  return table;
}

ThesisTable conditioning_table(const Arm& arm, const Tables& tables, double* best_radius) {
  ThesisTable table;
  table.id = "conditioning";
  table.title = "Best kappa_r (chapter 4) and DCI extremes (chapter 5), planar 2R";
  table.key = "quantity";
  const NumericModel nm = evaluate_model(arm.model);
  const double a1 = nm.links[0].a, a2 = nm.links[1].a;
  const auto [q2, kappa] = best_kappa_r(*arm.kernels, 0);
  *best_radius = std::sqrt(a1 * a1 + a2 * a2 + 2 * a1 * a2 * std::cos(q2));
  const std::string kr = "planar2r_velocity_ellipses";
  table.rows.push_back({"best kappa_r",
                        {compare("kappa_r", kappa, tables.scalar(kr, "best_kappa_r", "value"),
                                 "kappa_r depends on q2 only (checked at q1 = 0)")}});
  table.rows.push_back({"its q2",
                        {compare("q2 (rad)", q2, tables.scalar(kr, "best_kappa_r", "q2"),
                                 fmt::format("on the circle r = {:.6f} m", *best_radius))}});
  // DCI over q2 in [0, pi] (it does not depend on q1): its extremes and where they are.
  const int n = 3600;
  std::vector<double> mu(n + 1);
  for (int i = 0; i <= n; ++i)
    mu[i] = dynamic_conditioning_index(arm.kernels->M(Eigen::Vector2d(0, pi * i / n)));
  const auto max = std::max_element(mu.begin(), mu.end()),
             min = std::min_element(mu.begin(), mu.end());
  const std::string d = "planar2r_acceleration_ellipses";
  const std::string scan = fmt::format("largest of {} values of q2 over [0, pi]", n + 1);
  table.rows.push_back(
      {"DCI maximum", {compare("mu", *max, tables.scalar(d, "dci", "max"), "W = identity")}});
  table.rows.push_back({"at q2",
                        {compare("q2 (rad)", pi * (max - mu.begin()) / n,
                                 tables.scalar(d, "dci", "at_q2_max"), scan)}});
  table.rows.push_back(
      {"DCI minimum", {compare("mu", *min, tables.scalar(d, "dci", "min"), "W = identity")}});
  table.rows.push_back(
      {"at q2",
       {compare("q2 (rad)", pi * (min - mu.begin()) / n, tables.scalar(d, "dci", "at_q2_min"),
                "smallest of the same values")}});
  return table;
}

std::vector<StaticTorqueCase> static_torque_circle(const Arm& arm, double r, int n) {
  const NumericModel nm = evaluate_model(arm.model);
  const double m2 = nm.links[1].mass, lc2 = -nm.links[1].com.x(), g0 = -nm.gravity.y();
  std::vector<StaticTorqueCase> cases;
  for (int i = 0; i < n; ++i) {
    StaticTorqueCase c;
    c.r = r;
    c.phi = 2 * pi * i / n;
    c.q = ik_solve(arm.model, *arm.kernels,
                   Eigen::Vector2d(r * std::cos(c.phi), r * std::sin(c.phi)), "elbow-down")
              .q;
    c.g = arm.kernels->g(c.q);
    c.case_b = std::cos(c.q(0) + c.q(1)) < 0;
    c.g_case_b = thesis_case_b_gravity(c.q, c.g, m2, lc2, g0);
    cases.push_back(c);
  }
  return cases;
}

constexpr double chord_length = 0.2;  // m, docs/methods.md §7

/// The 2R's parameters the errata need.
struct Rods {
  double a1, m2, lc2, g0;
  explicit Rods(const Model& model) {
    const NumericModel nm = evaluate_model(model);
    a1 = nm.links[0].a;
    m2 = nm.links[1].mass;
    lc2 = -nm.links[1].com.x();  // the COM lies lc2 before the distal end of link 2
    g0 = -nm.gravity.y();
  }
};

/// E1, E2 (|τ_j q̇_j| power, Simpson) of `t` with both of the thesis's errata applied to τ.
Eigen::Vector2d errata_energy(const Trajectory& t, const Rods& rods) {
  Eigen::MatrixXd tau = t.tau;
  for (int k = 0; k < tau.cols(); ++k) {
    const Eigen::Vector2d q = t.q.col(k), qd = t.qd.col(k), g = t.tau_static.col(k);
    tau(0, k) += thesis_case_b_gravity(q, g, rods.m2, rods.lc2, rods.g0)(0) - g(0);
    tau(1, k) = thesis_tau2(tau(1, k), q, qd, rods.m2, rods.a1, rods.lc2);
  }
  const Eigen::MatrixXd p = joint_power(tau, t.qd, PowerModel::abs);
  return {simpson(p.row(0).transpose(), t.step()), simpson(p.row(1).transpose(), t.step())};
}

ChordRun run_chord(const Arm& arm, const Rods& rods, const std::string& id, double r, double tf,
                   const std::string& branch, int samples) {
  ChordRun run;
  run.id = id;
  run.r = r;
  run.duration = tf;
  run.branch = branch;
  Motion motion;
  motion.path = chord_on_circle(r, chord_length);
  motion.duration = tf;
  TrajectoryOptions options;
  options.branch = branch;
  try {
    motion.samples = samples;
    run.energy = energy(trajectory(arm.model, *arm.kernels, motion, options));
    motion.samples = ThesisResult::thesis_samples;
    const Trajectory coarse = trajectory(arm.model, *arm.kernels, motion, options);
    run.energy_coarse = energy(coarse);
    run.E_errata = errata_energy(coarse, rods);
  } catch (const std::exception& e) {
    run.error = e.what();
  }
  return run;
}

ThesisTable chord_table(const Rows& rows) {
  ThesisTable table;
  table.id = "table_6_1";
  table.title = "Table 6.1: the chord family, 0.20 m chords with both ends on the circle r";
  table.key = "chord";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const Path p = chord_on_circle(grid(rows, i, 1), chord_length);
    table.rows.push_back(
        {row[0] + " (r = " + row[1] + ")",
         {compare("x0 (m)", p.from(0), row[2]), compare("y0 (m)", p.from(1), row[3]),
          compare("xf (m)", p.to(0), row[4]), compare("yf (m)", p.to(1), row[5])}});
    for (ThesisComparison& c : table.rows.back().values)
      if (!c.agrees() && std::abs(c.difference()) < 2 * c.thesis->tolerance())
        c.note =
            "one unit of the sixth digit: the printed radius is itself rounded, and the start "
            "point's "
            "sixth digit depends on the unrounded one";
  }
  table.notes =
      "p0 = (r sin a, r cos a), pf = (0, r), a = acos((L^2 - 2 r^2)/(-2 r^2)), L = 0.20 m "
      "(docs/methods.md §7). The radii are a uniform grid printed rounded; dhgen uses the grid "
      "between the printed ends, for these points and for every chord below.";
  return table;
}

const ChordRun& find_run(const std::vector<ChordRun>& runs, const std::string& id, double tf,
                         const std::string& branch) {
  for (const ChordRun& run : runs)
    if (run.id == id && run.duration == tf && run.branch == branch) return run;
  throw std::logic_error("no chord run " + id);
}

/// A run that failed becomes a row saying why; returns whether it failed.
bool failed(const ChordRun& run, ThesisRow& out, ThesisTable& table) {
  if (run.error.empty()) return false;
  out.values.push_back({"error", "error", 0, std::nullopt, run.error});
  table.rows.push_back(out);
  return true;
}

ThesisTable averages_table(const std::vector<ChordRun>& runs, const Rows& rows, double tf,
                           int samples) {
  ThesisTable table;
  table.key = "chord";
  for (const auto& row : rows) {
    const ChordRun& run = find_run(runs, row[0], tf, "elbow-down");
    ThesisRow out{row[0], {}};
    if (failed(run, out, table)) continue;
    const auto values = [](const EnergyReport& e) {
      return std::vector<double>{e.kappa_r_mean,   e.kappa_mean,   e.omega_mean,
                                 e.kappa_a_r_mean, e.kappa_a_mean, e.alpha_mean};
    };
    const std::vector<double> converged = values(run.energy), coarse = values(run.energy_coarse);
    const char* const names[6] = {"kappa_r_mean",   "kappa_mean",   "omega_mean (rad/s)",
                                  "kappa_a_r_mean", "kappa_a_mean", "alpha_mean (rad/s^2)"};
    for (int j = 0; j < 6; ++j) {
      ThesisComparison c = compare(names[j], converged[j], row[1 + j]);
      if (!c.agrees()) {
        // kappa_mean and kappa_a_mean are printed as 1 / the *printed* mean ratio (column before).
        const ThesisComparison coarse_c = compare(names[j], coarse[j], row[1 + j]);
        const bool inverse =
            (j == 1 || j == 4) &&
            std::abs(1 / printed(row[j]).value - c.thesis->value) <= c.thesis->tolerance();
        c.note =
            inverse
                ? fmt::format(
                      "the thesis printed 1 / its rounded {} (1/{} = {:.4f}); dhgen: 1 / {:.6f}",
                      j == 1 ? "kappa_r_mean" : "kappa_a_r_mean", row[j], 1 / printed(row[j]).value,
                      converged[j - 1])
            : std::abs(coarse_c.difference()) <= 2 * c.thesis->tolerance()
                ? fmt::format(
                      "the thesis integrated with N = {} Simpson intervals: dhgen at N = {} gives "
                      "{:.6g}, "
                      "{}; converged (N = {}): {:.6g}",
                      ThesisResult::thesis_samples, ThesisResult::thesis_samples, coarse[j],
                      coarse_c.agrees() ? "which rounds to it"
                                        : "within one unit of its last digit",
                      samples, converged[j])
                : fmt::format("unexplained; at N = {} dhgen gives {:.6g}",
                              ThesisResult::thesis_samples, coarse[j]);
      }
      out.values.push_back(c);
    }
    table.rows.push_back(out);
  }
  return table;
}

/// Tables 6.3 / 6.5: the thesis's energies (errata) beside dhgen's, and beside what its two
/// errata give when applied to dhgen's motion.
ThesisTable energies_table(const std::vector<ChordRun>& runs, const Rows& rows, double tf,
                           int samples) {
  ThesisTable table;
  table.key = "chord";
  table.errata = true;
  for (const auto& row : rows) {
    const ChordRun& run = find_run(runs, row[0], tf, "elbow-down");
    ThesisRow out{row[0], {}};
    if (failed(run, out, table)) continue;
    const double E[3] = {run.energy.E_joint(0), run.energy.E_joint(1), run.energy.E};
    const double errata[3] = {run.E_errata(0), run.E_errata(1), run.E_errata.sum()};
    const char* const names[3] = {"E1", "E2", "E"};
    for (int j = 0; j < 3; ++j) {
      ThesisComparison correct = compare(std::string(names[j]) + " (J)", E[j], row[1 + j]);
      correct.erratum = true;
      correct.note =
          fmt::format("erratum: dhgen's correct value (N = {}) is {:+.1f} % from the thesis's",
                      samples, 100 * correct.difference() / correct.thesis->value);
      ThesisComparison reproduced = compare(
          std::string(names[j]) + " with the thesis's errata, N = 20 (J)", errata[j], row[1 + j]);
      reproduced.column = std::string(names[j]) + "_errata";
      reproduced.note =
          reproduced.agrees()
              ? "the thesis's two errata and its N = 20 applied to dhgen's motion reproduce its "
                "value"
              : fmt::format(
                    "the thesis's two errata and its N = 20 applied to dhgen's motion: {:+.4f} % "
                    "from its value (its E is printed from the unrounded sum)",
                    100 * reproduced.difference() / reproduced.thesis->value);
      out.values.push_back(correct);
      out.values.push_back(reproduced);
    }
    table.rows.push_back(out);
  }
  return table;
}

PlacementStudy placement_study(const Arm& arm, double tf, const std::string& branch) {
  PlacementStudy study;
  study.duration = tf;
  study.branch = branch;
  for (int i = 12; i <= 49; ++i) study.radii.push_back(i / 100.0);
  study.radii.push_back(0.4999);
  PlacementTask task;
  task.length = chord_length;
  task.duration = tf;
  task.samples = 400;
  PlacementPlane plane;
  plane.origin = Eigen::Vector2d::Zero();
  TrajectoryOptions options;
  options.branch = branch;
  study.sweep = place(arm.model, *arm.kernels, task,
                      chord_placements(study.radii, {pi / 2}, chord_length), plane, options);
  return study;
}

/// Map of `arm` on the radii of `rows` (its first column) and `angles` full-circle angles.
MapResult table_map(const Arm& arm, const Rows& rows, int angles, MapOptions options) {
  options.grid.r0 = printed(rows.front()[0]).value;
  options.grid.rf = printed(rows.back()[0]).value;
  options.grid.radii = static_cast<int>(rows.size());
  options.grid.angles = angles;
  return workspace_map(arm.model, *arm.kernels, options);
}

const Fit& find_fit(const MapResult& map, const std::string& column) {
  for (const Fit& f : map.fits)
    if (f.column == column) return f;
  throw std::logic_error("the map has no fit of " + column);
}

/// The fits of s_a, s_b, psi_cab (vel_major, vel_minor, vel_angle) beside the thesis's.
void compare_fits(const MapResult& map, const ThesisTable& table, const Tables& tables,
                  const std::string& name, const std::string& arm, const char* const equations[3],
                  std::vector<FitComparison>& out) {
  const char* const quantities[3] = {"s_a", "s_b", "psi_cab"};
  const char* const columns[3] = {"vel_major", "vel_minor", "vel_angle"};
  const Rows rows = tables.rows(name);
  for (int k = 0; k < 3; ++k) {
    FitComparison c;
    c.arm = arm;
    c.quantity = quantities[k];
    c.equation = equations[k];
    c.fit = find_fit(map, columns[k]);
    for (const std::string& text : tables.list(name, "fits", quantities[k]))
      c.thesis_coefficients.push_back(printed(text));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double r = grid(rows, i);
      c.radii.push_back(r);
      c.exact.push_back(table.rows[i].values[k].dhgen);
      c.published.push_back(printed(rows[i][1 + k]).value);
      c.thesis_curve.push_back(c.thesis_polynomial(r));
      c.dhgen_curve.push_back(c.fit(r));
    }
    out.push_back(c);
  }
}

/// max_i |a_i - b_i| over two curves sampled at the same radii.
double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, std::abs(a[i] - b[i]));
  return e;
}

}  // namespace

double FitComparison::thesis_polynomial(double r) const {
  double y = 0;
  for (std::size_t k = thesis_coefficients.size(); k-- > 0;)
    y = y * r + thesis_coefficients[k].value;
  return y;
}

double FitComparison::max_thesis_error() const { return max_abs_difference(thesis_curve, exact); }

double FitComparison::max_dhgen_error() const { return max_abs_difference(dhgen_curve, exact); }

double FitComparison::max_curve_difference() const {
  return max_abs_difference(dhgen_curve, thesis_curve);
}

double Printed::tolerance() const {
  const auto dot = text.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(text.size() - dot - 1);
  const double sixth = value == 0 ? 0 : std::pow(10.0, std::floor(std::log10(std::abs(value))) - 5);
  return 0.5 * std::max(std::pow(10.0, -decimals), sixth);
}

Printed printed(const std::string& text) {
  const std::optional<double> value = parse_number(text);
  if (!value) throw std::invalid_argument("'" + text + "' is not a printed number");
  return {text, *value};
}

int ThesisTable::comparisons() const {
  int n = 0;
  for (const ThesisRow& row : rows)
    for (const ThesisComparison& c : row.values) n += c.thesis.has_value();
  return n;
}

std::vector<const ThesisTable*> thesis_tables(const ThesisResult& r) {
  return {&r.velocity_2r,     &r.velocity_puma_vertical, &r.velocity_puma_horizontal,
          &r.acceleration_2r, &r.conditioning_2r,        &r.chord_family,
          &r.averages_slow,   &r.averages_fast};
}

std::vector<const ThesisTable*> thesis_errata_tables(const ThesisResult& r) {
  return {&r.energies_slow, &r.energies_fast};
}

int ThesisTable::disagreements() const {
  int n = 0;
  for (const ThesisRow& row : rows)
    for (const ThesisComparison& c : row.values) n += c.thesis && !c.agrees() && !c.erratum;
  return n;
}

Eigen::Vector2d thesis_case_b_gravity(const Eigen::Vector2d& q, const Eigen::Vector2d& g, double m2,
                                      double lc2, double g0) {
  const double c12 = std::cos(q(0) + q(1));
  if (c12 >= 0) return g;
  return {g(0) - 2 * m2 * lc2 * g0 * c12, g(1)};
}

double thesis_tau2(double tau2, const Eigen::Vector2d& q, const Eigen::Vector2d& qd, double m2,
                   double a1, double lc2) {
  return tau2 - 2 * m2 * a1 * lc2 * std::sin(q(1)) * qd(0) * qd(0);
}

ThesisResult run_thesis(const ThesisOptions& options) {
  ThesisResult result;
  result.tables_path =
      options.tables.empty()
          ? (std::filesystem::path(DHGEN_SOURCE_DIR) / "docs" / "thesis-tables.yaml").string()
          : options.tables;
  const Tables tables(result.tables_path);
  const Arm planar("planar2r", options.backend), puma("puma3", options.backend);

  const Selection planar_all = make_selection(planar.model);
  const auto on_x = [](double r) { return Eigen::VectorXd(Eigen::Vector2d(r, 0)); };
  const auto velocity = [](const Manipulability& m) { return m.velocity; };
  const auto acceleration = [](const Manipulability& m) { return m.acceleration; };

  result.velocity_2r = planar_table(planar, planar_all, tables.rows("planar2r_velocity_ellipses"),
                                    on_x, "elbow-down", "elbow-up", velocity, "m/s");
  result.velocity_2r.id = "table_4_3";
  result.velocity_2r.title = "Table 4.3: planar 2R velocity ellipses at (r, 0), per unit |qd|";
  result.velocity_2r.key = "r (m)";

  const Selection vertical = make_selection(puma.model, {0, 2}, {1, 2});
  result.velocity_puma_vertical = planar_table(
      puma, vertical, tables.rows("puma3_vertical_plane_ellipses"),
      [](double r) { return Eigen::VectorXd(Eigen::Vector3d(r, 0.14909, 0.6604)); }, "left-down",
      "left-up", velocity, "m/s");
  result.velocity_puma_vertical.id = "table_4_5";
  result.velocity_puma_vertical.title =
      "Table 4.5: PUMA vertical plane (q1 = 0) velocity ellipses at (r, 0.14909, 0.6604), rows x, "
      "z, joints 2, 3";
  result.velocity_puma_vertical.key = "r (m)";

  result.velocity_puma_horizontal =
      horizontal_table(puma, tables.rows("puma3_horizontal_plane_ellipsoids"));
  result.velocity_puma_horizontal.id = "tables_4_7_4_8";
  result.velocity_puma_horizontal.title =
      "Tables 4.7 and 4.8: PUMA horizontal plane z = 0.6604, velocity ellipsoids";
  result.velocity_puma_horizontal.key = "x (m)";

  result.acceleration_2r =
      planar_table(planar, planar_all, tables.rows("planar2r_acceleration_ellipses"), on_x,
                   "elbow-down", "elbow-up", acceleration, "m/s^2 per N m");
  result.acceleration_2r.id = "table_5_2";
  result.acceleration_2r.title =
      "Table 5.2: planar 2R acceleration ellipses at (r, 0), m1 = m2 = 1 kg, per unit |tau~|";
  result.acceleration_2r.key = "r (m)";

  result.conditioning_2r = conditioning_table(planar, tables, &result.best_kappa_r_radius);
  result.static_torque = static_torque_circle(planar, 0.35, 72);

  // Degree-6 fits along Φ = 0 on the tables' own radii (workspace_map), beside eqs. 4.26–4.28
  // and 4.43–4.45, and the invariance of the ellipses around each circle.
  MapOptions planar_map;
  planar_map.branch = "elbow-down";
  planar_map.threads = 1;
  const MapResult fits_2r =
      table_map(planar, tables.rows("planar2r_velocity_ellipses"), 36, planar_map);
  const char* const planar_equations[3] = {"4.26", "4.27", "4.28"};
  compare_fits(fits_2r, result.velocity_2r, tables, "planar2r_velocity_ellipses", "planar 2R",
               planar_equations, result.fits);
  result.invariance_2r = fits_2r.invariance;
  MapOptions vertical_map;
  vertical_map.branch = "left-down";
  vertical_map.threads = 1;
  vertical_map.grid.plane = Plane::xz;
  vertical_map.grid.origin = Eigen::Vector3d(0, 0.14909, 0.6604);
  vertical_map.axes = {0, 2};
  vertical_map.joints = {1, 2};
  const MapResult fits_puma =
      table_map(puma, tables.rows("puma3_vertical_plane_ellipses"), 36, vertical_map);
  const char* const puma_equations[3] = {"4.43", "4.44", "4.45"};
  compare_fits(fits_puma, result.velocity_puma_vertical, tables, "puma3_vertical_plane_ellipses",
               "PUMA vertical plane", puma_equations, result.fits);
  result.invariance_puma = fits_puma.invariance;
  // The static-torque map of the 2R over its workspace.
  planar_map.grid.r0 = 0.01;
  planar_map.grid.rf = 0.4999;
  planar_map.grid.radii = 50;
  planar_map.grid.angles = 120;
  result.torque_map = workspace_map(planar.model, *planar.kernels, planar_map);

  // Chapter 6: the chord family (table 6.1) at both durations on both branches.
  const Rows chords = tables.rows("planar2r_trajectory_family");
  result.chord_family = chord_table(chords);
  const Rods rods(planar.model);
  result.m2 = rods.m2;
  result.lc2 = rods.lc2;
  result.a1 = rods.a1;
  result.g0 = rods.g0;
  result.chord_samples = 2000;
  for (double tf : {9.0, 0.1})
    for (const char* branch : {"elbow-down", "elbow-up"})
      for (std::size_t i = 0; i < chords.size(); ++i)
        result.chords.push_back(run_chord(planar, rods, chords[i][0], grid(chords, i, 1), tf,
                                          branch, result.chord_samples));
  const std::string averages = "planar2r_trajectory_averages",
                    energies = "planar2r_trajectory_energy";
  result.averages_slow =
      averages_table(result.chords, tables.rows(averages, "tf_9"), 9.0, result.chord_samples);
  result.averages_slow.id = "table_6_2";
  result.averages_slow.title = "Table 6.2: averages along the chords, tf = 9 s, elbow-down";
  result.averages_fast =
      averages_table(result.chords, tables.rows(averages, "tf_0.1"), 0.1, result.chord_samples);
  result.averages_fast.id = "table_6_4";
  result.averages_fast.title = "Table 6.4: averages along the chords, tf = 0.1 s, elbow-down";
  result.energies_slow =
      energies_table(result.chords, tables.rows(energies, "tf_9"), 9.0, result.chord_samples);
  result.energies_slow.id = "table_6_3";
  result.energies_slow.title =
      "Table 6.3 (errata): energy per joint along the chords, tf = 9 s, elbow-down";
  result.energies_fast =
      energies_table(result.chords, tables.rows(energies, "tf_0.1"), 0.1, result.chord_samples);
  result.energies_fast.id = "table_6_5";
  result.energies_fast.title =
      "Table 6.5 (errata): energy per joint along the chords, tf = 0.1 s, elbow-down";
  for (double tf : {9.0, 0.1})
    for (const char* branch : {"elbow-down", "elbow-up"})
      result.placement.push_back(placement_study(planar, tf, branch));
  return result;
}

}  // namespace dhgen
