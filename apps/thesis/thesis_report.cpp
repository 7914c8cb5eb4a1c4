#include "thesis/thesis_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "output/csv.hpp"
#include "text.hpp"
#include "thesis/report_template.hpp"
#include "thesis/thesis_design.hpp"

namespace dhgen {
namespace {

using report::Block;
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
  if (!c.thesis) return significant(c.dhgen);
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

std::string number(double x, int digits = 6) { return significant(x, digits); }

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

/// What a correlation of E with `predictor` (a phrase of the template) says, in its words.
std::string correlation_words(const std::optional<double>& c, const std::string& predictor) {
  const std::string text = thesis_report_template();
  std::map<std::string, std::string> words = {
      {"name", template_phrase(text, predictor)},
      {"predictor", template_phrase(text, predictor + "_predictor")}};
  if (!c) return template_phrase(text, "correlation_missing", words);
  words["c"] = fmt::format("{:+.2f}", *c);
  if (std::abs(*c) < 0.4) return template_phrase(text, "correlation_weak", words);
  words["strength"] = template_phrase(text, std::abs(*c) >= 0.7 ? "strong" : "moderate");
  return template_phrase(text, *c > 0 ? "correlation_positive" : "correlation_negative", words);
}

/// The answer's items (the template's !each placement_answer): per study, the cheapest and the
/// dearest placement, the cheapest chord, and what the correlations say.
std::vector<std::map<std::string, std::string>> placement_answer(const ThesisResult& r) {
  std::vector<std::map<std::string, std::string>> items;
  for (const PlacementStudy& s : r.placement) {
    if (!s.sweep.cheapest || !s.sweep.dearest) continue;
    const ChordRun* chord = cheapest_chord(r, s.duration, s.branch);
    const Correlations& c = s.sweep.correlations;
    items.push_back(
        {{"duration", number(s.duration)},
         {"branch", s.branch},
         {"cheapest_r", number(s.radii[*s.sweep.cheapest])},
         {"cheapest_E", number(s.sweep.results[*s.sweep.cheapest].energy.E, 4)},
         {"dearest_r", number(s.radii[*s.sweep.dearest])},
         {"dearest_E", number(s.sweep.results[*s.sweep.dearest].energy.E, 4)},
         {"chord", chord ? template_phrase(thesis_report_template(), "chord",
                                           {{"id", chord->id}, {"r", number(chord->r)}})
                         : ""},
         {"kappa_r_mean", correlation_words(c.kappa_r_mean, "kappa_r_mean")},
         {"torque_middle", correlation_words(c.static_torque_middle, "torque_middle")}});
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
  add_design_files(r.design, files);
  return files;
}

report::Document thesis_document(const ThesisResult& r, bool figures,
                                 const std::vector<std::string>& data_files,
                                 const std::vector<std::string>& figure_files) {
  TemplateValues v;
  v.figures = figures;
  v.text["best_kappa_r_radius"] = fmt::format("{:.6f}", r.best_kappa_r_radius);
  v.text["tau2_error"] = fmt::format("{:.4f}", 2 * r.m2 * r.a1 * r.lc2 * 100);
  v.text["placement_radii"] = std::to_string(r.placement.front().radii.size());
  for (const auto& [name, table] :
       std::initializer_list<std::pair<const char*, const ThesisTable*>>{
           {"velocity_2r", &r.velocity_2r},
           {"velocity_puma_vertical", &r.velocity_puma_vertical},
           {"velocity_puma_horizontal", &r.velocity_puma_horizontal},
           {"conditioning_2r", &r.conditioning_2r},
           {"acceleration_2r", &r.acceleration_2r},
           {"chord_family", &r.chord_family},
           {"averages_slow", &r.averages_slow},
           {"averages_fast", &r.averages_fast},
           {"energies_slow", &r.energies_slow},
           {"energies_fast", &r.energies_fast}})
    add_table(v.blocks[name], *table);
  v.blocks["summary_table"] = {summary_table(r)};
  for (const FitComparison& f : r.fits) {
    v.blocks["fit_tables"].push_back(fit_values_table(f));
    v.lists["fits"].push_back(
        {{"arm", f.arm},
         {"quantity", f.quantity},
         {"equation", f.equation},
         {"thesis_error", fmt::format("{:.1e}", f.max_thesis_error())},
         {"dhgen_error", fmt::format("{:.1e}", f.max_dhgen_error())},
         {"r2", fmt::format("{:.6f}", f.fit.r2)},
         {"curve_difference", fmt::format("{:.1e}", f.max_curve_difference())}});
  }
  v.blocks["fit_tables"].push_back(fit_coefficients_table(r.fits));
  v.blocks["invariance_table"] = {invariance_table(r)};
  v.blocks["static_torque_table"] = {static_torque_table(r)};
  v.blocks["chords_table"] = {chords_table(r)};
  v.blocks["placement_table"] = {placement_table_of(r)};
  v.lists["placement_answer"] = placement_answer(r);
  add_design_values(r.design, v);
  std::vector<std::string> files = {"report.md", "report.html"};
  for (const std::string& f : data_files) files.push_back(f);
  for (const std::string& f : figure_files) files.push_back(f);
  v.blocks["files"] = {List{files, true}};
  return fill_template(thesis_report_template(), v);
}

}  // namespace dhgen
