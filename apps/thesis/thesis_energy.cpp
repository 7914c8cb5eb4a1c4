// Chapter 6 of the thesis's studies: the chord family, its averages and energies (tables
// 6.1–6.5, with the thesis's errata reproduced) and the placement sweeps.
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "analysis/energy.hpp"
#include "analysis/placement.hpp"
#include "analysis/trajectory.hpp"
#include "thesis/thesis_study.hpp"

namespace dhgen::thesis_study {

namespace {

constexpr double pi = 3.14159265358979323846;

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

}  // namespace

void add_chapter6(const Arm& planar, const Tables& tables, ThesisResult& result) {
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
}

}  // namespace dhgen::thesis_study
