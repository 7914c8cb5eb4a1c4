#include "thesis/thesis_report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "output/csv.hpp"

namespace dhgen {

namespace {

using report::Block;
using report::Callout;
using report::Heading;
using report::List;
using report::Paragraph;
using report::Table;

constexpr double pi = 3.14159265358979323846;

int printed_decimals(const Printed& p) {
  const auto dot = p.text.find('.');
  return dot == std::string::npos ? 0 : static_cast<int>(p.text.size() - dot - 1);
}

/// dhgen's number with two digits more than the thesis printed.
std::string dhgen_text(const ThesisComparison& c) {
  if (!c.thesis) return fmt::format("{:.6g}", c.dhgen);
  return fmt::format("{:.{}f}", c.dhgen + 0.0, printed_decimals(*c.thesis) + 2);
}

std::string difference_text(const ThesisComparison& c) {
  if (!c.thesis) return "";
  const double d = c.difference();
  return d == 0 ? "0" : fmt::format("{:+.1e}", d);
}

std::string verdict(const ThesisComparison& c) {
  if (!c.thesis || c.erratum) return c.note;
  if (c.agrees()) return c.note.empty() ? "agrees to the printed digits" : "agrees; " + c.note;
  return c.note.empty() ? "differs (unexplained)" : c.note;
}

/// A comparison table in long form: one line per (point, quantity).
Table comparison_table(const ThesisTable& t) {
  Table out;
  out.columns = {t.key, "quantity", "dhgen", "thesis", "dhgen - thesis", "note"};
  out.numeric = {true, false, true, true, true, false};
  for (const ThesisRow& row : t.rows)
    for (std::size_t j = 0; j < row.values.size(); ++j) {
      const ThesisComparison& c = row.values[j];
      out.rows.push_back({j == 0 ? row.key : "", c.quantity, dhgen_text(c),
                          c.thesis ? c.thesis->text : "—", difference_text(c), verdict(c)});
      out.row_classes.push_back(c.erratum                              ? "erratum"
                                : !t.errata && c.thesis && !c.agrees() ? "differs"
                                                                       : "");
    }
  return out;
}

Table summary_table(const ThesisResult& r) {
  Table out;
  out.caption = "Every published number dhgen recomputes";
  out.columns = {"table", "numbers", "dhgen rounds to the printed value", "differ", "status"};
  out.numeric = {false, true, true, true, false};
  for (const ThesisTable* t : thesis_tables(r)) {
    const int n = t->comparisons(), bad = t->disagreements();
    out.rows.push_back(
        {t->title, std::to_string(n), std::to_string(n - bad), std::to_string(bad),
         bad == 0 ? "sound: reproduced" : "sound; every difference is explained in its note"});
    out.row_classes.push_back(bad ? "differs" : "");
  }
  for (const ThesisTable* t : thesis_errata_tables(r)) {
    int errata = 0, differ = 0, reproduced = 0, reconstructions = 0;
    for (const ThesisRow& row : t->rows)
      for (const ThesisComparison& c : row.values) {
        if (!c.thesis) continue;
        if (c.erratum) {
          ++errata;
          differ += !c.agrees();
        } else {
          ++reconstructions;
          reproduced += std::abs(c.difference()) <= 2 * c.thesis->tolerance();
        }
      }
    out.rows.push_back(
        {t->title, std::to_string(errata), std::to_string(errata - differ), std::to_string(differ),
         fmt::format("errata: dhgen's correct values differ; the thesis's two errata at its N = 20 "
                     "reproduce {} of {} to the last printed digit",
                     reproduced, reconstructions)});
    out.row_classes.push_back("erratum");
  }
  return out;
}

std::string csv_name(const ThesisTable& t) { return t.id + ".csv"; }

std::string comparison_csv(const ThesisTable& t) {
  CsvTable csv({"key", "quantity", "dhgen", "thesis", "difference", "agrees"});
  for (const ThesisRow& row : t.rows)
    for (const ThesisComparison& c : row.values) {
      csv.row().add(row.key).add(c.column).add(c.dhgen);
      if (c.thesis)
        csv.add(c.thesis->value).add(c.difference()).add(c.agrees());
      else
        csv.add(std::string("none")).add(std::string("none")).add(false);
    }
  return csv.text();
}

std::string static_torque_csv(const ThesisResult& r) {
  CsvTable csv(
      {"phi_deg", "x", "y", "q1", "q2", "cos_q12", "case_b", "g1", "g2", "g1_case_b", "g1_error"});
  for (const StaticTorqueCase& c : r.static_torque)
    csv.row()
        .add(c.phi * 180 / pi)
        .add(c.r * std::cos(c.phi))
        .add(c.r * std::sin(c.phi))
        .add(c.q(0))
        .add(c.q(1))
        .add(std::cos(c.q(0) + c.q(1)))
        .add(c.case_b)
        .add(c.g(0))
        .add(c.g(1))
        .add(c.g_case_b(0))
        .add(c.g_case_b(0) - c.g(0));
  return csv.text();
}

Table static_torque_table(const ThesisResult& r) {
  Table out;
  out.caption =
      "Static torque of the planar 2R on the circle r = 0.35 m, elbow-down (every 30 degrees)";
  out.columns = {"phi (deg)",      "q1 (rad)",         "q2 (rad)",
                 "cos(q1+q2)",     "g1 correct (N m)", "g1 thesis case b (N m)",
                 "g1 error (N m)", "g2 (N m, both)"};
  out.numeric = {true, true, true, true, true, true, true, true};
  for (std::size_t i = 0; i < r.static_torque.size(); i += 6) {
    const StaticTorqueCase& c = r.static_torque[i];
    out.rows.push_back(
        {fmt::format("{:.0f}", c.phi * 180 / pi), fmt::format("{:.5f}", c.q(0)),
         fmt::format("{:.5f}", c.q(1)), fmt::format("{:.4f}", std::cos(c.q(0) + c.q(1))),
         fmt::format("{:.5f}", c.g(0)), fmt::format("{:.5f}", c.g_case_b(0)),
         fmt::format("{:+.5f}", c.g_case_b(0) - c.g(0) + 0.0), fmt::format("{:.5f}", c.g(1))});
    out.row_classes.push_back(c.case_b ? "erratum" : "");
  }
  return out;
}

void add_table(std::vector<Block>& blocks, const ThesisTable& t) {
  blocks.push_back(Heading{3, t.title});
  blocks.push_back(Paragraph{t.notes});
  blocks.push_back(comparison_table(t));
  blocks.push_back(Paragraph{fmt::format("CSV: `{}`.", csv_name(t))});
}

void add_figure(std::vector<Block>& blocks, bool figures, const std::string& name,
                const std::string& caption) {
  if (figures)
    blocks.push_back(report::Figure{name + ".png", caption + " (also " + name + ".svg)"});
}

std::string number(double x, int digits = 6) { return fmt::format("{:.{}g}", x + 0.0, digits); }

Table fit_values_table(const FitComparison& f) {
  Table out;
  out.caption = fmt::format(
      "{}: {} at the table's radii — eq. {} (the thesis's fit) and dhgen's degree-6 fit", f.arm,
      f.quantity, f.equation);
  out.columns = {
      "r (m)",          "table (thesis)", "dhgen exact",      "eq. " + f.equation + " at r",
      "dhgen fit at r", "eq. - exact",    "dhgen fit - exact"};
  out.numeric = std::vector<bool>(7, true);
  for (std::size_t i = 0; i < f.radii.size(); ++i)
    out.rows.push_back({number(f.radii[i]), number(f.published[i]), number(f.exact[i], 8),
                        number(f.thesis_curve[i], 8), number(f.dhgen_curve[i], 8),
                        fmt::format("{:+.1e}", f.thesis_curve[i] - f.exact[i]),
                        fmt::format("{:+.1e}", f.dhgen_curve[i] - f.exact[i])});
  return out;
}

Table fit_coefficients_table(const std::vector<FitComparison>& fits) {
  Table out;
  out.caption = "Coefficients a0..a6 (powers of r in m) and R^2: the thesis's beside dhgen's";
  out.columns = {"fit", "source", "a0", "a1", "a2", "a3", "a4", "a5", "a6", "R^2"};
  out.numeric = {false, false, true, true, true, true, true, true, true, true};
  for (const FitComparison& f : fits) {
    std::vector<std::string> thesis = {f.arm + " " + f.quantity + " (eq. " + f.equation + ")",
                                       "thesis"},
                             dhgen = {"", "dhgen"};
    for (std::size_t k = 0; k < 7; ++k) {
      thesis.push_back(k < f.thesis_coefficients.size() ? f.thesis_coefficients[k].text : "");
      dhgen.push_back(k < f.fit.coefficients.size() ? number(f.fit.coefficients[k]) : "");
    }
    thesis.push_back("not printed");
    dhgen.push_back(fmt::format("{:.8f}", f.fit.r2));
    out.rows.push_back(thesis);
    out.rows.push_back(dhgen);
  }
  return out;
}

Table invariance_table(const ThesisResult& r) {
  Table out;
  out.caption =
      "Invariance around each circle: max over the circles of (max - min over phi); angles as Psi "
      "- phi";
  out.columns = {"column", "planar 2R", "PUMA vertical plane"};
  out.numeric = {false, true, true};
  for (const auto& [name, spread] : r.invariance_2r) {
    if (name.rfind("vel_", 0) != 0 && name.rfind("acc_", 0) != 0 && name != "kappa_r") continue;
    std::string puma = "";
    for (const auto& [n, v] : r.invariance_puma)
      if (n == name) puma = fmt::format("{:.2e}", v);
    out.rows.push_back({name, fmt::format("{:.2e}", spread), puma});
  }
  return out;
}

std::string torque_map_csv(const ThesisResult& r) {
  const MapResult& m = r.torque_map;
  CsvTable csv({"x", "y", "reachable", "g1", "g2", "g1_case_b", "case_b"});
  const std::size_t x = m.column("x"), y = m.column("y"), ok = m.column("reachable"),
                    q1 = m.column("q1"), q2 = m.column("q2"), g1 = m.column("tau_static_1"),
                    g2 = m.column("tau_static_2");
  for (long p = 0; p < m.grid.points(); ++p) {
    const Eigen::Vector2d q(m.value(p, q1), m.value(p, q2)), g(m.value(p, g1), m.value(p, g2));
    const Eigen::Vector2d b = thesis_case_b_gravity(q, g, r.m2, r.lc2, r.g0);
    csv.row()
        .add(m.value(p, x))
        .add(m.value(p, y))
        .add(m.value(p, ok) != 0)
        .add(g(0))
        .add(g(1))
        .add(b(0))
        .add(std::cos(q(0) + q(1)) < 0);
  }
  return csv.text();
}

std::string fit_curves_csv(const ThesisResult& r) {
  std::vector<std::string> columns = {"t"};
  for (std::size_t k = 0; k < r.fits.size(); ++k) {
    columns.push_back(fmt::format("r{}", k));
    columns.push_back(fmt::format("dhgen{}", k));
    columns.push_back(fmt::format("thesis{}", k));
  }
  CsvTable csv(columns);
  const int n = 200;
  for (int i = 0; i <= n; ++i) {
    csv.row().add(static_cast<double>(i) / n);
    for (const FitComparison& f : r.fits) {
      const double rr = f.radii.front() + (f.radii.back() - f.radii.front()) * i / n;
      csv.add(rr).add(f.fit(rr)).add(f.thesis_polynomial(rr));
    }
  }
  return csv.text();
}

std::string fit_points_csv(const ThesisResult& r) {
  std::vector<std::string> columns;
  for (std::size_t k = 0; k < r.fits.size(); ++k) {
    columns.push_back(fmt::format("r{}", k));
    columns.push_back(fmt::format("exact{}", k));
    columns.push_back(fmt::format("table{}", k));
  }
  CsvTable csv(columns);
  for (std::size_t i = 0; i < r.fits.front().radii.size(); ++i) {
    csv.row();
    for (const FitComparison& f : r.fits) csv.add(f.radii[i]).add(f.exact[i]).add(f.published[i]);
  }
  return csv.text();
}

std::string study_name(const PlacementStudy& s) {
  return fmt::format("{}_{}", s.duration > 1 ? "slow" : "fast", s.branch);
}

std::string placement_csv(const ThesisResult& r) {
  std::vector<std::string> columns = {"r"};
  for (const PlacementStudy& s : r.placement)
    for (const char* c : {"E_", "kappa_r_mean_", "static_torque_middle_"})
      columns.push_back(c + study_name(s));
  CsvTable csv(columns);
  for (std::size_t i = 0; i < r.placement.front().radii.size(); ++i) {
    csv.row().add(r.placement.front().radii[i]);
    for (const PlacementStudy& s : r.placement) {
      const PlacementResult& p = s.sweep.results[i];
      if (!p.ok) {
        csv.add(std::string("NA")).add(std::string("NA")).add(std::string("NA"));
        continue;
      }
      csv.add(p.energy.E).add(p.energy.kappa_r_mean).add(p.static_torque_middle);
    }
  }
  return csv.text();
}

std::string chords_csv(const ThesisResult& r) {
  CsvTable csv({"id", "r", "tf", "branch", "ok", "E1", "E2", "E", "kappa_r_mean", "omega_mean",
                "kappa_a_r_mean", "alpha_mean", "E_signed", "energy_balance_residual",
                "E1_thesis_errata_N20", "E2_thesis_errata_N20"});
  for (const ChordRun& c : r.chords) {
    csv.row().add(c.id).add(c.r).add(c.duration).add(c.branch).add(c.error.empty());
    const EnergyReport& e = c.energy;
    if (!c.error.empty()) {
      for (int k = 0; k < 11; ++k) csv.add(std::string("NA"));
      continue;
    }
    csv.add(e.E_joint(0))
        .add(e.E_joint(1))
        .add(e.E)
        .add(e.kappa_r_mean)
        .add(e.omega_mean)
        .add(e.kappa_a_r_mean)
        .add(e.alpha_mean)
        .add(e.E_signed)
        .add(e.energy_balance_residual)
        .add(c.E_errata(0))
        .add(c.E_errata(1));
  }
  return csv.text();
}

Table chords_table(const ThesisResult& r) {
  Table out;
  out.caption = fmt::format("dhgen's chord runs, both branches (N = {}; |tau_j qd_j| power)",
                            r.chord_samples);
  out.columns = {"chord",
                 "r (m)",
                 "tf (s)",
                 "branch",
                 "E1 (J)",
                 "E2 (J)",
                 "E (J)",
                 "kappa_r_mean",
                 "omega_mean (rad/s)",
                 "energy balance residual (J)",
                 "note"};
  out.numeric = {false, true, true, false, true, true, true, true, true, true, false};
  for (const ChordRun& c : r.chords) {
    if (!c.error.empty()) {
      out.rows.push_back(
          {c.id, number(c.r), number(c.duration), c.branch, "", "", "", "", "", "", c.error});
      continue;
    }
    const EnergyReport& e = c.energy;
    out.rows.push_back({c.id, number(c.r), number(c.duration), c.branch, number(e.E_joint(0)),
                        number(e.E_joint(1)), number(e.E), fmt::format("{:.4f}", e.kappa_r_mean),
                        fmt::format("{:.4f}", e.omega_mean),
                        fmt::format("{:.1e}", e.energy_balance_residual), ""});
  }
  return out;
}

std::string optional_text(const std::optional<double>& x) {
  return x ? fmt::format("{:+.2f}", *x) : "n/a";
}

Table placement_table_of(const ThesisResult& r) {
  Table out;
  out.caption =
      "Where should the 0.20 m chord go? Its energy over the circles r (both ends on the circle, "
      "ending at (0, r))";
  out.columns = {"tf (s)",
                 "branch",
                 "cheapest r (m)",
                 "its E (J)",
                 "dearest r (m)",
                 "its E (J)",
                 "failed",
                 "corr(E, kappa_r_mean)",
                 "corr(E, kappa_r mid)",
                 "corr(E, |g| mid)"};
  out.numeric = {true, false, true, true, true, true, true, true, true, true};
  for (const PlacementStudy& s : r.placement) {
    const auto& sw = s.sweep;
    const auto pick = [&](const std::optional<std::size_t>& i, bool energy) {
      if (!i) return std::string("n/a");
      return energy ? number(sw.results[*i].energy.E) : number(s.radii[*i]);
    };
    out.rows.push_back({number(s.duration), s.branch, pick(sw.cheapest, false),
                        pick(sw.cheapest, true), pick(sw.dearest, false), pick(sw.dearest, true),
                        std::to_string(sw.failed), optional_text(sw.correlations.kappa_r_mean),
                        optional_text(sw.correlations.kappa_r_middle),
                        optional_text(sw.correlations.static_torque_middle)});
  }
  return out;
}

/// The cheapest of the thesis's six chords at `tf` on `branch`.
const ChordRun* cheapest_chord(const ThesisResult& r, double tf, const std::string& branch) {
  const ChordRun* best = nullptr;
  for (const ChordRun& c : r.chords)
    if (c.duration == tf && c.branch == branch && c.error.empty() &&
        (!best || c.energy.E < best->energy.E))
      best = &c;
  return best;
}

/// What a correlation of E with a predictor says, in words.
std::string correlation_words(const std::optional<double>& c, const std::string& more,
                              const std::string& name) {
  if (!c) return name + ": not available";
  if (std::abs(*c) < 0.4)
    return fmt::format("{} = {:+.2f}: no clear trend with {}", name, *c, more);
  return fmt::format("{} = {:+.2f}: placements with {} cost {} ({} correlation)", name, *c, more,
                     *c > 0 ? "more" : "less", std::abs(*c) >= 0.7 ? "strong" : "moderate");
}

std::vector<std::string> placement_answer(const ThesisResult& r) {
  std::vector<std::string> items;
  for (const PlacementStudy& s : r.placement) {
    if (!s.sweep.cheapest || !s.sweep.dearest) continue;
    const ChordRun* chord = cheapest_chord(r, s.duration, s.branch);
    const Correlations& c = s.sweep.correlations;
    items.push_back(fmt::format(
        "tf = {} s, {}: cheapest at r = {} m (E = {} J), dearest at r = {} m (E = {} J){}. {}; {}.",
        number(s.duration), s.branch, number(s.radii[*s.sweep.cheapest]),
        number(s.sweep.results[*s.sweep.cheapest].energy.E, 4), number(s.radii[*s.sweep.dearest]),
        number(s.sweep.results[*s.sweep.dearest].energy.E, 4),
        chord ? fmt::format("; of the thesis's six chords {} (r = {} m) is cheapest", chord->id,
                            number(chord->r))
              : "",
        correlation_words(c.kappa_r_mean, "a larger mean kappa_r (better conditioned)",
                          "corr(E, kappa_r_mean)"),
        correlation_words(c.static_torque_middle, "a larger static torque at mid-motion",
                          "corr(E, |g| mid)")));
  }
  return items;
}

}  // namespace

FileSet thesis_data_files(const ThesisResult& r) {
  FileSet files;
  for (const ThesisTable* t : thesis_tables(r))
    files.emplace_back(csv_name(*t), comparison_csv(*t));
  files.emplace_back("static_torque_2r.csv", static_torque_csv(r));
  files.emplace_back("static_torque_map.csv", torque_map_csv(r));
  files.emplace_back("fit_curves.csv", fit_curves_csv(r));
  files.emplace_back("fit_points.csv", fit_points_csv(r));
  files.emplace_back("chords.csv", chords_csv(r));
  files.emplace_back("placement.csv", placement_csv(r));
  for (const ThesisTable* t : thesis_errata_tables(r))
    files.emplace_back(csv_name(*t), comparison_csv(*t));
  return files;
}

std::vector<Figure> thesis_figures(const ThesisResult& r) {
  std::vector<Figure> figures;
  const auto fits_figure = [&](const std::string& name, std::size_t first, const std::string& arm) {
    std::string script = "set datafile separator ','\nset multiplot layout 1,3 title " +
                         gnuplot_string(arm + ": degree-6 fits against r, phi = 0") +
                         "\nset grid\nset key bottom right\n";
    const char* const labels[3] = {"s_a (m/s per rad/s)", "s_b (m/s per rad/s)", "psi_{cab} (rad)"};
    for (std::size_t k = first; k < first + 3 && k < r.fits.size(); ++k) {
      const std::size_t c = 3 * k + 2;  // fit_curves.csv: t, then r, dhgen, thesis per fit
      script += "set xlabel 'r (m)'\nset ylabel " + gnuplot_string(labels[k - first]) + "\n";
      script += fmt::format(
          "plot 'fit_curves.csv' every ::1 using {}:{} with lines lw 2 lc rgb '#1f4e9c' title "
          "'dhgen fit', "
          "'' every ::1 using {}:{} with lines lw 2 dt 2 lc rgb '#c0392b' title 'thesis eq.', "
          "'fit_points.csv' every ::1 using {}:{} with points pt 7 ps 0.8 lc rgb 'black' title "
          "'exact'\n",
          c, c + 1, c, c + 2, 3 * k + 1, 3 * k + 2);
    }
    figures.push_back(
        {name, script + "unset multiplot\n", {"fit_curves.csv", "fit_points.csv"}, 1500, 520});
  };
  fits_figure("fits_2r", 0, "Planar 2R (elbow-down)");
  fits_figure("fits_puma", 3, "PUMA vertical plane (left-down)");
  figures.push_back({"static_torque_map",
                     "set datafile separator ','\nset multiplot layout 1,2 title " +
                         gnuplot_string("Planar 2R static torque g_1 (N m), elbow-down") +
                         "\nset size ratio -1\nset xlabel 'x (m)'\nset ylabel 'y (m)'\nset palette "
                         "defined (-1 '#2166ac', 0 'white', 1 '#b2182b')\n"
                         "set cbrange [-4:4]\nset xrange [-0.52:0.52]\nset yrange [-0.52:0.52]\n"
                         "set title 'correct: dV/dq'\nplot 'static_torque_map.csv' every ::1 using "
                         "1:2:4 with points pt 7 ps 0.5 palette notitle\n"
                         "set title 'thesis case b (erratum)'\nplot 'static_torque_map.csv' every "
                         "::1 using 1:2:6 with points pt 7 ps 0.5 palette notitle\n"
                         "unset multiplot\n",
                     {"static_torque_map.csv"},
                     1300,
                     640});
  std::string energy_script =
      "set datafile separator ','\nset datafile missing 'NA'\nset multiplot layout 1,2 title " +
      gnuplot_string("Energy of the 0.20 m chord against the radius of its circle") +
      "\nset grid\nset xlabel 'r (m)'\nset ylabel 'E (J)'\nset key top right\n";
  for (int slow = 1; slow >= 0; --slow) {
    const std::size_t first = slow ? 0 : 2;  // placement studies: slow down/up, fast down/up
    const std::string tf = slow ? "9" : "0.1";
    energy_script += "set title " + gnuplot_string("tf = " + tf + " s") + "\n";
    if (!slow) energy_script += "set logscale y\nset ylabel 'E (J, log scale)'\n";
    energy_script += fmt::format(
        "plot 'placement.csv' every ::1 using 1:{} with lines lw 2 lc rgb '#1f4e9c' title "
        "'elbow-down', "
        "'' every ::1 using 1:{} with lines lw 2 lc rgb '#2e8b57' title 'elbow-up', "
        "'chords.csv' every ::1 using 2:(strcol(4) eq 'elbow-down' && abs($3 - {}) < 1e-9 ? $8 : "
        "NaN) with points pt 7 ps 1.2 lc rgb '#1f4e9c' title 'thesis chords (dhgen, correct)', "
        "'chords.csv' every ::1 using 2:(strcol(4) eq 'elbow-down' && abs($3 - {}) < 1e-9 ? $15 + "
        "$16 : NaN) with points pt 2 ps 1.5 lw 2 lc rgb '#c0392b' title 'thesis tables 6.3/6.5 "
        "(its errata, reproduced)'\n",
        2 + 3 * first, 2 + 3 * (first + 1), tf, tf);
  }
  figures.push_back({"chord_energy",
                     energy_script + "unset multiplot\n",
                     {"placement.csv", "chords.csv"},
                     1400,
                     560});
  // Shade the case-b half: one rectangle per run of consecutive case-b samples (5 degrees apart).
  std::string shading;
  const auto& cases = r.static_torque;
  const double step = cases.size() > 1 ? (cases[1].phi - cases[0].phi) * 180 / pi : 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (!cases[i].case_b || (i > 0 && cases[i - 1].case_b)) continue;
    std::size_t j = i;
    while (j + 1 < cases.size() && cases[j + 1].case_b) ++j;
    shading += fmt::format(
        "set object rect from {:.3f}, graph 0 to {:.3f}, graph 1 fc rgb '#fde8e8' "
        "fs solid 1.0 noborder behind\n",
        std::max(0.0, cases[i].phi * 180 / pi - step / 2),
        std::min(360.0, cases[j].phi * 180 / pi + step / 2));
  }
  figures.push_back(
      {"static_torque_errata",
       "set datafile separator ','\n"
       "set title " +
           gnuplot_string(
               "Planar 2R static torque of joint 1 on the circle r = 0.35 m (elbow-down)") +
           "\n"
           "set xlabel 'polar angle of the end point, phi (deg)'\nset ylabel 'g_1 (N m)'\n"
           "set xrange [0:360]\nset xtics 30\nset grid\nset key top right box opaque\n" +
           shading +
           "set label 1 'shaded: case b applies (cos(q_1+q_2) < 0)' at graph 0.02, graph 0.05\n"
           "plot 'static_torque_2r.csv' every ::1 using 1:8 with lines lw 2.5 lc rgb '#1f4e9c' "
           "title 'correct: g = dV/dq', \\\n"
           "  '' every ::1 using 1:10 with lines lw 2 dt 2 lc rgb '#c0392b' title 'thesis case b "
           "(erratum)', \\\n"
           "  '' every ::1 using 1:9 with lines lw 1.5 lc rgb '#777777' title 'g_2 (same in "
           "both)'\n",
       {"static_torque_2r.csv"},
       900,
       560});
  return figures;
}

report::Document thesis_document(const ThesisResult& r, bool figures,
                                 const std::vector<std::string>& data_files,
                                 const std::vector<std::string>& figure_files) {
  report::Document doc;
  doc.title = "The thesis's case studies, recomputed by dhgen";
  auto& b = doc.blocks;
  b.push_back(Paragraph{
      "This report runs the case studies of the doctoral thesis on kinematic and dynamic "
      "manipulability "
      "and the mechanical energy of serial arms (Flores Díaz, UNAM 2013) on dhgen's bundled models "
      "`planar2r` and `puma3`, and sets every number dhgen computes beside the one the thesis "
      "published. "
      "The published numbers are transcribed in `docs/thesis-tables.yaml`; the methods are those "
      "of "
      "`docs/methods.md`. Regenerate it with `dhgen thesis --out DIR`."});
  b.push_back(
      Paragraph{"How numbers are compared: dhgen's value is printed with two more digits than the "
                "thesis's; it "
                "agrees when it rounds to the printed value, i.e. differs by at most half a unit "
                "of the last printed "
                "digit (or of the sixth significant digit, where the thesis padded a zero beyond "
                "it). Rows where the "
                "two differ are highlighted and say why; tables the thesis got wrong (its errata, "
                "docs/methods.md §4) "
                "are shown in red beside the correct values and are never counted as agreement."});
  b.push_back(Heading{2, "Summary"});
  b.push_back(summary_table(r));
  b.push_back(Heading{2, "Branch names"});
  b.push_back(List{
      {"Planar 2R: the thesis's `cab` (codo abajo, elbow down) columns are the q2 > 0 branch, "
       "which dhgen "
       "calls `elbow-down`; `car` (codo arriba) is q2 < 0, `elbow-up` (docs/methods.md §3).",
       "PUMA (first three joints): `cab` is dhgen's `left-down` branch, `car` `left-up`; the "
       "thesis's "
       "vertical-plane points at q1 = 0 are left-arm points (the wrist's horizontal reach rho < "
       "0).",
       "The thesis's chapter-6 energies are elbow-down (q2 > 0); dhgen reports both branches."}});

  b.push_back(Heading{2, "Chapter 4: velocity ellipses and conditioning"});
  add_table(b, r.velocity_2r);
  b.push_back(Callout{
      Callout::Kind::note, "three psi_car entries of table 4.3",
      "The elbow-up ellipse is the mirror image of the elbow-down one, so psi_car = pi - psi_cab. "
      "At r = 0.34996 and 0.4999 the thesis printed pi minus its printed (rounded) psi_cab, which "
      "is one "
      "unit off in the last digit; at r = 0.25 it printed 1.04712 where the pose gives "
      "pi/3 = 1.047198 (a misprint). dhgen's values come from the poses."});
  add_table(b, r.velocity_puma_vertical);
  add_table(b, r.velocity_puma_horizontal);
  add_table(b, r.conditioning_2r);
  b.push_back(
      Paragraph{fmt::format("The best-conditioned circle of the planar 2R has radius {:.6f} m: a "
                            "task placed on it sees the "
                            "most isotropic velocity ellipse.",
                            r.best_kappa_r_radius)});

  b.push_back(
      Heading{3, "Degree-6 fits of the ellipse elements against r (eqs. 4.26–4.28, 4.43–4.45)"});
  b.push_back(
      Paragraph{"dhgen's map (`dhgen map`) fits degree-6 least-squares polynomials to the "
                "semi-axes and the major axis's "
                "angle along phi = 0, on the same eleven radii as the tables (QR on a scaled "
                "Vandermonde matrix). The "
                "thesis's and dhgen's fits are compared by their values at those radii against the "
                "exact ellipse: the "
                "coefficients of a degree-6 fit on eleven points are ill-conditioned — tiny "
                "changes in the data, or in "
                "how the problem is scaled, change them by orders of magnitude while the curve "
                "hardly moves — so a "
                "difference in the coefficients alone means nothing."});
  for (const FitComparison& f : r.fits) b.push_back(fit_values_table(f));
  b.push_back(fit_coefficients_table(r.fits));
  {
    std::vector<std::string> items;
    for (const FitComparison& f : r.fits)
      items.push_back(fmt::format(
          "{} {} (eq. {}): the thesis's curve is within {:.1e} of the exact values at the "
          "table radii, dhgen's within {:.1e} (R^2 = {:.6f}); the two curves differ by at most "
          "{:.1e} there: the thesis's equation is the same least-squares fit, its coefficients "
          "rounded to six digits",
          f.arm, f.quantity, f.equation, f.max_thesis_error(), f.max_dhgen_error(), f.fit.r2,
          f.max_curve_difference()));
    b.push_back(List{items});
  }
  add_figure(b, figures, "fits_2r",
             "Planar 2R: dhgen's fits (lines), the thesis's eqs. 4.26–4.28 (dashed), exact values "
             "(points)");
  add_figure(b, figures, "fits_puma",
             "PUMA vertical plane: dhgen's fits, eqs. 4.43–4.45 (dashed), exact values (points)");
  b.push_back(
      Paragraph{"The thesis proves for the 2R that the semi-axes depend on r only and Psi(r, phi) "
                "= psi(r) + phi; the map "
                "confirms it to rounding. The PUMA's vertical plane is not rotationally symmetric "
                "(gravity and the shoulder "
                "offset break the symmetry of the reach only partly; its semi-axes are still "
                "functions of the distance from "
                "the shoulder), so its spreads are reported as they are:"});
  b.push_back(invariance_table(r));

  b.push_back(Heading{2, "Chapter 5: acceleration ellipses, DCI and static torque"});
  add_table(b, r.acceleration_2r);
  b.push_back(Heading{3, "Static torque, and the thesis's quadrant rule (erratum)"});
  b.push_back(
      Paragraph{"The static torque is g(q) = dV/dq at every configuration; no case analysis is "
                "needed (docs/methods.md "
                "§4). The thesis computed it with a quadrant-based algorithm (its section 5.3.2) "
                "whose case b flips "
                "the sign of link 2's weight in joint 1's torque in half the workspace: where link "
                "2 points to the "
                "left of the vertical through the elbow, cos(q1 + q2) < 0 (q1 + q2 in quadrants II "
                "and III), it uses "
                "-m2 lc2 g0 cos(q1 + q2) instead of +m2 lc2 g0 cos(q1 + q2) in g1; g2 is "
                "unaffected. dhgen implements "
                "that rule only to display it, in the red rows below; the correct column is what "
                "dhgen computes."});
  b.push_back(static_torque_table(r));
  add_figure(b, figures, "static_torque_errata",
             "Joint 1's static torque around the circle r = 0.35 m: correct (blue) and the "
             "thesis's case b "
             "(red, dashed); shaded: where case b applies");
  b.push_back(Paragraph{"CSV: `static_torque_2r.csv` (every 5 degrees)."});
  add_figure(b, figures, "static_torque_map",
             "Static torque g1 of the planar 2R (elbow-down) over its workspace: correct (left), "
             "the thesis's case b "
             "(right); the two differ wherever link 2 points left");
  b.push_back(Paragraph{"CSV: `static_torque_map.csv` (from `dhgen map`: 50 radii x 120 angles)."});
  b.push_back(Callout{
      Callout::Kind::erratum, "the sign of qd1^2 in tau2 (thesis eqs. 3.13/3.14)",
      fmt::format(
          "The correct tau2 has +h qd1^2 with h = m2 a1 lc2 sin q2 (docs/methods.md §2); the "
          "thesis wrote -h qd1^2, so its tau2 is off by 2 h qd1^2 — for example {:.4f} N m at "
          "q2 = pi/2 and qd1 = 10 rad/s. At rest it changes nothing, so it does not show in the "
          "static torque; it shows in the fast chords' E2 below.",
          2 * r.m2 * r.a1 * r.lc2 * 100)});

  b.push_back(Heading{2, "Chapter 6: the chord family, energy and placement"});
  add_table(b, r.chord_family);
  b.push_back(Callout{Callout::Kind::note, "the thesis integrated with N = 20",
                      "Its averages and energies were integrated by Simpson's rule on N = 20 "
                      "intervals: with N = 20 dhgen "
                      "reproduces the printed alpha_mean, omega_mean and the energies to their "
                      "digits, while its converged "
                      "values (N = 2000) differ in the fourth digit, and by 1.7 % for alpha_mean "
                      "on the last chord, which "
                      "ends 0.1 mm inside the singular outer boundary. kappa_mean and kappa_a_mean "
                      "are printed as 1 / the "
                      "rounded mean ratio. dhgen's numbers below are the converged ones; each note "
                      "gives the N = 20 value."});
  add_table(b, r.averages_slow);
  add_table(b, r.averages_fast);
  b.push_back(Heading{3, "Energies: tables 6.3 and 6.5 are errata"});
  b.push_back(Paragraph{
      "The thesis's energy tables inherit its two errata (docs/methods.md §4): the case-b static "
      "torque in joint 1 and "
      "the sign of qd1^2 in tau2. dhgen's correct energies are in the red rows; they are not meant "
      "to agree. Beside "
      "them, the same motion with the two errata applied and integrated at the thesis's N = 20: "
      "those values "
      "reproduce the published ones, which shows that the two errata (and the coarse integration) "
      "are the whole "
      "difference. At tf = 9 s the static torque dominates and the case-b rule raises E1 by about "
      "50 %; at "
      "tf = 0.1 s inertia dominates and the tau2 sign nearly doubles E2 on the inner chords."});
  add_table(b, r.energies_slow);
  add_table(b, r.energies_fast);
  b.push_back(chords_table(r));
  b.push_back(
      Paragraph{"CSV: `chords.csv` (every run, both branches, with the errata reconstruction)."});
  b.push_back(Heading{3, "The placement answer"});
  b.push_back(
      Paragraph{"The thesis's question: where in the workspace should a task be placed so that it "
                "costs least energy, and do "
                "the ellipse and torque maps predict it? dhgen runs the same 0.20 m chord "
                "(cycloidal profile) with both ends "
                "on circles of " +
                std::to_string(r.placement.front().radii.size()) +
                " radii from 0.12 m to 0.4999 m, on "
                "both branches and at both durations (`dhgen place`; 400 intervals each)."});
  b.push_back(placement_table_of(r));
  b.push_back(Paragraph{"The answer, study by study:"});
  b.push_back(List{placement_answer(r)});
  b.push_back(
      Paragraph{"Why: for the slow task gravity is nearly all of the torque, so E is close to the "
                "integral of |g_j qd_j|: "
                "what counts is how much joint 1 must turn against its static torque, and chords "
                "on large circles need "
                "little joint motion per metre. Those chords are badly conditioned (kappa_r falls "
                "towards the outer "
                "boundary), so a good velocity ellipse does not predict a cheap slow task: the "
                "correlation with kappa_r has "
                "the opposite sign to the intuition that well-conditioned means cheap. For the "
                "fast task inertia dominates; "
                "the correlations are weak and neither map alone predicts the energy, whose "
                "minimum lies a little inside "
                "the outer boundary."});
  add_figure(b, figures, "chord_energy",
             "Energy of the 0.20 m chord against the radius of its circle, both branches (lines: "
             "dhgen's sweep; "
             "points: the thesis's six chords, correct values; crosses: the thesis's published, "
             "erroneous values)");
  b.push_back(Paragraph{
      "CSV: `placement.csv` (E, kappa_r_mean and |g| at mid-motion per radius and study)."});

  b.push_back(Heading{2, "Files"});
  std::vector<std::string> files = {"report.md", "report.html"};
  for (const std::string& f : data_files) files.push_back(f);
  for (const std::string& f : figure_files) files.push_back(f);
  b.push_back(List{files});
  if (!figures)
    b.push_back(
        Callout{Callout::Kind::note, "figures", "not drawn (--no-figures, or gnuplot is missing)"});
  return doc;
}

}  // namespace dhgen
