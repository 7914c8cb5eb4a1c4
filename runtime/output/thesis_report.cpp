#include "output/thesis_report.hpp"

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
      out.rows.push_back({j == 0 ? row.key : "", c.quantity, dhgen_text(c), c.thesis ? c.thesis->text : "—",
                          difference_text(c), verdict(c)});
      out.row_classes.push_back(c.erratum ? "erratum" : !t.errata && c.thesis && !c.agrees() ? "differs" : "");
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
    out.rows.push_back({t->title, std::to_string(n), std::to_string(n - bad), std::to_string(bad),
                        bad == 0 ? "sound: reproduced" : "sound; every difference is explained in its note"});
    out.row_classes.push_back(bad ? "differs" : "");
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
  CsvTable csv({"phi_deg", "x", "y", "q1", "q2", "cos_q12", "case_b", "g1", "g2", "g1_case_b", "g1_error"});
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
  out.caption = "Static torque of the planar 2R on the circle r = 0.35 m, elbow-down (every 30 degrees)";
  out.columns = {"phi (deg)", "q1 (rad)", "q2 (rad)", "cos(q1+q2)", "g1 correct (N m)", "g1 thesis case b (N m)",
                 "g1 error (N m)", "g2 (N m, both)"};
  out.numeric = {true, true, true, true, true, true, true, true};
  for (std::size_t i = 0; i < r.static_torque.size(); i += 6) {
    const StaticTorqueCase& c = r.static_torque[i];
    out.rows.push_back({fmt::format("{:.0f}", c.phi * 180 / pi), fmt::format("{:.5f}", c.q(0)),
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

void add_figure(std::vector<Block>& blocks, bool figures, const std::string& name, const std::string& caption) {
  if (figures) blocks.push_back(report::Figure{name + ".png", caption + " (also " + name + ".svg)"});
}

}  // namespace

FileSet thesis_data_files(const ThesisResult& r) {
  FileSet files;
  for (const ThesisTable* t : thesis_tables(r)) files.emplace_back(csv_name(*t), comparison_csv(*t));
  files.emplace_back("static_torque_2r.csv", static_torque_csv(r));
  return files;
}

std::vector<Figure> thesis_figures(const ThesisResult&) {
  std::vector<Figure> figures;
  figures.push_back(
      {"static_torque_errata",
       "set datafile separator ','\n"
       "set title " + gnuplot_string("Planar 2R static torque of joint 1 on the circle r = 0.35 m (elbow-down)") + "\n"
       "set xlabel 'polar angle of the end point, phi (deg)'\nset ylabel 'g_1 (N m)'\n"
       "set xrange [0:360]\nset xtics 30\nset grid\nset key top right box opaque\n"
       "plot 'static_torque_2r.csv' every ::1 using 1:(column(7) > 0 ? 0 : NaN) with filledcurves y1=0 "
       "fc rgb '#fde8e8' notitle, \\\n"
       "  '' every ::1 using 1:8 with lines lw 2.5 lc rgb '#1f4e9c' title 'correct: g = dV/dq', \\\n"
       "  '' every ::1 using 1:10 with lines lw 2 dt 2 lc rgb '#c0392b' title 'thesis case b (erratum)', \\\n"
       "  '' every ::1 using 1:9 with lines lw 1.5 lc rgb '#777777' title 'g_2 (same in both)'\n",
       900, 560});
  return figures;
}

report::Document thesis_document(const ThesisResult& r, bool figures, const std::vector<std::string>& data_files,
                                 const std::vector<std::string>& figure_files) {
  report::Document doc;
  doc.title = "The thesis's case studies, recomputed by dhgen";
  auto& b = doc.blocks;
  b.push_back(Paragraph{
      "This report runs the case studies of the doctoral thesis on kinematic and dynamic manipulability "
      "and the mechanical energy of serial arms (Flores Díaz, UNAM 2013) on dhgen's bundled models "
      "`planar2r` and `puma3`, and sets every number dhgen computes beside the one the thesis published. "
      "The published numbers are transcribed in `docs/thesis-tables.yaml`; the methods are those of "
      "`docs/methods.md`. Regenerate it with `dhgen thesis --out DIR`."});
  b.push_back(Paragraph{
      "How numbers are compared: dhgen's value is printed with two more digits than the thesis's; it "
      "agrees when it rounds to the printed value, i.e. differs by at most half a unit of the last printed "
      "digit (or of the sixth significant digit, where the thesis padded a zero beyond it). Rows where the "
      "two differ are highlighted and say why; tables the thesis got wrong (its errata, docs/methods.md §4) "
      "are shown in red beside the correct values and are never counted as agreement."});
  b.push_back(Heading{2, "Summary"});
  b.push_back(summary_table(r));
  b.push_back(Heading{2, "Branch names"});
  b.push_back(List{{
      "Planar 2R: the thesis's `cab` (codo abajo, elbow down) columns are the q2 > 0 branch, which dhgen "
      "calls `elbow-down`; `car` (codo arriba) is q2 < 0, `elbow-up` (docs/methods.md §3).",
      "PUMA (first three joints): `cab` is dhgen's `left-down` branch, `car` `left-up`; the thesis's "
      "vertical-plane points at q1 = 0 are left-arm points (the wrist's horizontal reach rho < 0).",
      "The thesis's chapter-6 energies are elbow-down (q2 > 0); dhgen reports both branches."}});

  b.push_back(Heading{2, "Chapter 4: velocity ellipses and conditioning"});
  add_table(b, r.velocity_2r);
  b.push_back(Callout{Callout::Kind::note, "three psi_car entries of table 4.3",
                      "The elbow-up ellipse is the mirror image of the elbow-down one, so psi_car = pi - psi_cab. "
                      "At r = 0.34996 and 0.4999 the thesis printed pi minus its printed (rounded) psi_cab, which is one "
                      "unit off in the last digit; at r = 0.25 it printed 1.04712 where the pose gives "
                      "pi/3 = 1.047198 (a misprint). dhgen's values come from the poses."});
  add_table(b, r.velocity_puma_vertical);
  add_table(b, r.velocity_puma_horizontal);
  add_table(b, r.conditioning_2r);
  b.push_back(Paragraph{fmt::format(
      "The best-conditioned circle of the planar 2R has radius {:.6f} m: a task placed on it sees the "
      "most isotropic velocity ellipse.", r.best_kappa_r_radius)});

  b.push_back(Heading{2, "Chapter 5: acceleration ellipses, DCI and static torque"});
  add_table(b, r.acceleration_2r);
  b.push_back(Heading{3, "Static torque, and the thesis's quadrant rule (erratum)"});
  b.push_back(Paragraph{
      "The static torque is g(q) = dV/dq at every configuration; no case analysis is needed (docs/methods.md "
      "§4). The thesis computed it with a quadrant-based algorithm (its section 5.3.2) whose case b flips "
      "the sign of link 2's weight in joint 1's torque in half the workspace: where link 2 points to the "
      "left of the vertical through the elbow, cos(q1 + q2) < 0 (q1 + q2 in quadrants II and III), it uses "
      "-m2 lc2 g0 cos(q1 + q2) instead of +m2 lc2 g0 cos(q1 + q2) in g1; g2 is unaffected. dhgen implements "
      "that rule only to display it, in the red rows below; the correct column is what dhgen computes."});
  b.push_back(static_torque_table(r));
  add_figure(b, figures, "static_torque_errata",
             "Joint 1's static torque around the circle r = 0.35 m: correct (blue) and the thesis's case b "
             "(red, dashed); shaded: where case b applies");
  b.push_back(Paragraph{"CSV: `static_torque_2r.csv` (every 5 degrees)."});

  b.push_back(Heading{2, "Files"});
  std::vector<std::string> files = {"report.md", "report.html"};
  for (const std::string& f : data_files) files.push_back(f);
  for (const std::string& f : figure_files) files.push_back(f);
  b.push_back(List{files});
  if (!figures)
    b.push_back(Callout{Callout::Kind::note, "figures", "not drawn (--no-figures, or gnuplot is missing)"});
  return doc;
}

}  // namespace dhgen
