// Tests of apps/thesis/thesis.hpp, runtime/output/report.hpp and `dhgen thesis`: the sound
// tables of the thesis (docs/thesis-tables.yaml) are reproduced to their printed digits, with
// only the three known misprints of table 4.3 differing; the errata tables (6.3, 6.5) really
// differ from dhgen's correct energies and are reproduced by applying the thesis's two errata;
// the erroneous rules are what docs/methods.md §4 says; the report escapes its text; and the
// command writes every file it lists.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "analysis/trajectory.hpp"
#include "backends.hpp"
#include "output/report.hpp"
#include "support.hpp"
#include "system/process.hpp"
#include "thesis/report_template.hpp"
#include "thesis/thesis.hpp"
#include "view/view_page.hpp"

namespace dhgen {
namespace {

namespace fs = std::filesystem;
constexpr double pi = 3.14159265358979323846;

const ThesisResult& result() {
  static const ThesisResult r = run_thesis();
  return r;
}

const ThesisComparison& find(const ThesisTable& t, const std::string& key,
                             const std::string& column) {
  for (const ThesisRow& row : t.rows)
    if (row.key == key)
      for (const ThesisComparison& c : row.values)
        if (c.column == column) return c;
  throw std::out_of_range("no " + key + " " + column + " in " + t.id);
}

TEST(ThesisReport, PrintedToleranceIsHalfTheLastDigit) {
  EXPECT_DOUBLE_EQ(printed("0.250000").tolerance(), 0.5e-6);
  EXPECT_DOUBLE_EQ(printed("2.0944").tolerance(), 0.5e-4);    // its last digit
  EXPECT_DOUBLE_EQ(printed("1.008770").tolerance(), 0.5e-5);  // a padded zero carries nothing
  EXPECT_DOUBLE_EQ(printed("0.615").tolerance(), 0.5e-3);
  EXPECT_THROW(printed("1.2x"), std::invalid_argument);
  EXPECT_THROW(printed(""), std::invalid_argument);
}

TEST(ThesisReport, SoundEllipseTablesAgreeToThePrintedDigits) {
  const ThesisResult& r = result();
  for (const ThesisTable* t : {&r.velocity_puma_vertical, &r.velocity_puma_horizontal,
                               &r.acceleration_2r, &r.conditioning_2r}) {
    EXPECT_GT(t->comparisons(), 5) << t->id;
    EXPECT_EQ(t->disagreements(), 0) << t->id;
  }
  EXPECT_EQ(r.velocity_2r.comparisons(), 44);
  EXPECT_EQ(r.acceleration_2r.comparisons(), 44);
  EXPECT_EQ(r.velocity_puma_horizontal.comparisons(), 66);
  // Spot values against the thesis's printed numbers, typed here from its tables.
  EXPECT_NEAR(find(r.velocity_2r, "0.2500", "s_a").dhgen, 0.306186, 0.5e-6);
  EXPECT_NEAR(find(r.velocity_2r, "0.2500", "s_b").dhgen, 0.176777, 0.5e-6);
  EXPECT_NEAR(find(r.velocity_2r, "0.2500", "psi_cab").dhgen, 2.0944, 0.5e-4);
  EXPECT_NEAR(find(r.acceleration_2r, "0.49990", "s_a").dhgen, 20.8379, 0.5e-4);
  EXPECT_NEAR(find(r.velocity_puma_horizontal, "0.44155", "Psi_y").dhgen, 1.00877, 0.5e-5);
  EXPECT_NEAR(find(r.velocity_puma_vertical, "0.864477", "s_b").dhgen, 0.000468, 0.5e-6);
  EXPECT_NEAR(find(r.conditioning_2r, "best kappa_r", "kappa_r").dhgen, 0.618034, 0.5e-6);
  EXPECT_NEAR(find(r.conditioning_2r, "DCI maximum", "mu").dhgen, 0.00667318, 0.5e-8);
  EXPECT_NEAR(find(r.conditioning_2r, "DCI minimum", "mu").dhgen, 0.00016276, 0.5e-8);
}

TEST(ThesisReport, OnlyTheThreeKnownPsiCarMisprintsOfTable43Differ) {
  const ThesisTable& t = result().velocity_2r;
  std::set<std::string> differing;
  for (const ThesisRow& row : t.rows)
    for (const ThesisComparison& c : row.values)
      if (!c.agrees()) {
        differing.insert(row.key);
        EXPECT_EQ(c.column, "psi_car") << row.key;
        EXPECT_FALSE(c.note.empty()) << row.key;
        EXPECT_NEAR(c.dhgen, pi - find(t, row.key, "psi_cab").dhgen, 1e-12);  // the mirror image
      }
  EXPECT_EQ(differing, (std::set<std::string>{"0.2500", "0.34996", "0.4999"}));
}

TEST(ThesisReport, TrajectoryAveragesOfMethodsSection7) {
  const ThesisResult& r = result();
  // docs/methods.md §7, tf = 9 s: kappa_r means and omega means to the printed digits; the last
  // chord's omega is 0.1075 converged (printed 0.108).
  const char* const ids[6] = {"T5", "T6", "T7", "T8", "T9", "T10"};
  const double kappa[6] = {0.615, 0.562, 0.449, 0.335, 0.219, 0.046};
  const double omega[6] = {0.115, 0.088, 0.073, 0.062, 0.056, 0.1075};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(find(r.averages_slow, ids[i], "kappa_r_mean").dhgen, kappa[i], 0.5e-3) << ids[i];
    EXPECT_NEAR(find(r.averages_slow, ids[i], "omega_mean").dhgen, omega[i],
                i < 5 ? 0.5e-3 : 0.5e-4)
        << ids[i];
    EXPECT_TRUE(find(r.averages_slow, ids[i], "kappa_r_mean").agrees());
    EXPECT_TRUE(find(r.averages_fast, ids[i], "kappa_r_mean").agrees());
  }
  // Every difference in the averages tables carries its explanation.
  for (const ThesisTable* t : {&r.averages_slow, &r.averages_fast})
    for (const ThesisRow& row : t->rows)
      for (const ThesisComparison& c : row.values)
        if (!c.agrees()) {
          EXPECT_EQ(c.note.find("unexplained"), std::string::npos)
              << row.key << " " << c.column << ": " << c.note;
          EXPECT_FALSE(c.note.empty());
        }
}

TEST(ThesisReport, ChordRunsSucceedAndBalanceEnergy) {
  const ThesisResult& r = result();
  ASSERT_EQ(r.chords.size(), 24u);  // 6 chords x 2 durations x 2 branches
  for (const ChordRun& c : r.chords) {
    ASSERT_TRUE(c.error.empty()) << c.id << " " << c.branch << ": " << c.error;
    EXPECT_LT(std::abs(c.energy.energy_balance_residual), 1e-6 * (1 + std::abs(c.energy.E_signed)))
        << c.id << " " << c.branch << " tf " << c.duration;
  }
}

// The design stage against closed forms: Salisbury & Craig's isotropic 2R, l1 = √2 l2 at
// q2 = 3π/4 (κ_r = 1), and the thesis's arm l1 = l2, whose best κ_r is 1/φ (docs/methods.md §9).
TEST(ThesisReport, DesignFindsTheIsotropicLinkRatio) {
  const LinkRatioStudy& s = result().design.ratio;
  EXPECT_NEAR(s.isotropic_ratio, std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(s.isotropic_kappa, 1.0, 1e-8);
  EXPECT_NEAR(s.isotropic_q2, 3 * pi / 4, 1e-5);
  EXPECT_NEAR(s.thesis_kappa, (std::sqrt(5.0) - 1) / 2, 1e-8);
  ASSERT_EQ(s.sweep.failed, 0u);
  for (const SweepPoint& p : s.sweep.points) EXPECT_LT(p.value, 1 - 1e-3);  // none on the grid
}

// Each half-sine's optimum against its own scan of E over the amplitudes (which does not use
// the optimiser), the motion at the optimum run again, and the planar chords' outward bulge of
// about their arc's sagitta, which the report states.
TEST(ThesisReport, DesignHalfSinesBeatTheChordAndTheScan) {
  const ThesisResult& r = result();
  ASSERT_EQ(r.design.halfsines.size(), 16u);  // 6 chords x 2 durations, 2 PUMA chords x 2
  const Model planar = load_model(resolve_model_path("planar2r"));
  const auto kernels = make_kernels(planar, "generated");
  for (const HalfSineCase& c : r.design.halfsines) {
    ASSERT_TRUE(c.error.empty()) << c.chord << ": " << c.error;
    EXPECT_LE(c.E_halfsine, c.E_chord) << c.chord;
    ASSERT_GE(c.scan.size(), 21u) << c.chord;  // amplitudes beyond the reach are left out
    double scan_min = c.E_chord;
    for (const auto& point : c.scan) scan_min = std::min(scan_min, point.second);
    EXPECT_LE(c.E_halfsine, scan_min * (1 + 1e-9)) << c.chord << " tf " << c.duration;
    if (c.arm != "planar 2R") continue;
    EXPECT_LT(c.amplitude, 0) << c.chord;  // outward
    EXPECT_GT(-c.amplitude / c.sagitta, 0.8) << c.chord;
    EXPECT_LT(-c.amplitude / c.sagitta, 1.25) << c.chord;
    const double radius = c.sagitta / 2 + 0.005 / c.sagitta;  // (s² + (L/2)²) / 2s
    const auto E = [&](double amplitude) {
      Motion m;
      m.path = chord_on_circle(radius, 0.2);
      m.path.kind = PathKind::halfsine;
      m.path.amplitude = amplitude;
      m.duration = c.duration;
      m.samples = 400;
      TrajectoryOptions t;
      t.branch = "elbow-down";
      return energy(trajectory(planar, *kernels, m, t)).E;
    };
    const double at = E(c.amplitude);
    EXPECT_NEAR(at, c.E_halfsine, 1e-9 * c.E_chord) << c.chord;
    // A local minimum: both neighbours 0.1 mm away cost more.
    EXPECT_GT(E(c.amplitude - 1e-4), at) << c.chord << " tf " << c.duration;
    EXPECT_GT(E(c.amplitude + 1e-4), at) << c.chord << " tf " << c.duration;
    EXPECT_NEAR(E(0), c.E_chord, 1e-9 * c.E_chord) << c.chord;
  }
}

// What the report's prose says of the half-sines (apps/thesis/report.template): the saving is
// largest on T10 at both durations, and Diken's downward or outward bulge is the cheapest for
// the slow horizontal chord and the fast vertical one only.
TEST(ThesisReport, DesignHalfSinesAreAsTheReportSays) {
  const auto& cases = result().design.halfsines;
  for (double tf : {9.0, 0.1}) {
    const HalfSineCase* best = nullptr;
    for (const HalfSineCase& c : cases)
      if (c.arm == "planar 2R" && c.duration == tf && (!best || c.saving() > best->saving()))
        best = &c;
    ASSERT_NE(best, nullptr);
    EXPECT_EQ(best->chord.substr(0, 3), "T10") << tf;
  }
  for (const HalfSineCase& c : cases) {
    if (c.arm != "PUMA-3") continue;
    const bool diken = (c.chord.rfind("horizontal", 0) == 0) == (c.duration == 2.0);
    EXPECT_EQ(c.amplitude > 0, diken) << c.chord << " tf " << c.duration << ": " << c.amplitude;
  }
}

TEST(ThesisReport, ErrataRowsDifferFromTheCorrectEnergiesAndTheErrataReproduceThem) {
  const ThesisResult& r = result();
  int errata = 0;
  for (const ThesisTable* t : thesis_errata_tables(r))
    for (const ThesisRow& row : t->rows)
      for (const ThesisComparison& c : row.values) {
        ASSERT_TRUE(c.thesis.has_value());
        if (c.erratum) {
          ++errata;
          // dhgen's correct energy is not the thesis's: by more than 10 printed units.
          EXPECT_GT(std::abs(c.difference()), 10 * c.thesis->tolerance())
              << t->id << " " << row.key << " " << c.column;
        } else {
          // The same motion with case b, the tau2 sign and N = 20 gives the thesis's number.
          EXPECT_LT(std::abs(c.difference()), 2e-5 * std::abs(c.thesis->value))
              << t->id << " " << row.key << " " << c.column;
        }
      }
  EXPECT_EQ(errata, 36);  // E1, E2, E of six chords at two durations
  // At tf = 9 s the case-b rule raises the slow chords' E1 by about half (docs/methods.md §4).
  EXPECT_GT(
      find(r.energies_slow, "T5", "E1").thesis->value / find(r.energies_slow, "T5", "E1").dhgen,
      1.4);
}

TEST(ThesisReport, CaseBFlipsLinkTwosWeightInJointOneWhereItPointsLeft) {
  const ThesisResult& r = result();
  const double m2 = 1, lc2 = 0.125, g0 = 9.81;  // robots/planar2r.yaml
  EXPECT_DOUBLE_EQ(r.m2, m2);
  EXPECT_DOUBLE_EQ(r.lc2, lc2);
  EXPECT_DOUBLE_EQ(r.g0, g0);
  int in_case_b = 0;
  for (const StaticTorqueCase& c : r.static_torque) {
    const test::Planar2RClosedForm cf = test::planar2r_closed_form(c.q, Eigen::Vector2d::Zero());
    EXPECT_LT((c.g - cf.g).norm(), 1e-12);  // the correct g is dV/dq of docs/methods.md §2
    const double c12 = std::cos(c.q(0) + c.q(1));
    EXPECT_EQ(c.case_b, c12 < 0);
    const double expected = c12 < 0 ? cf.g(0) - 2 * m2 * lc2 * g0 * c12 : cf.g(0);
    EXPECT_NEAR(c.g_case_b(0), expected, 1e-12);
    EXPECT_DOUBLE_EQ(c.g_case_b(1), c.g(1));
    in_case_b += c.case_b;
  }
  EXPECT_GT(in_case_b, 10);
  EXPECT_LT(in_case_b, static_cast<int>(r.static_torque.size()) - 10);
  // The tau2 sign: tau2 - 2 h qd1^2.
  EXPECT_NEAR(
      thesis_tau2(1.0, Eigen::Vector2d(0.3, pi / 2), Eigen::Vector2d(10, 0), 1, 0.25, 0.125),
      1.0 - 2 * 0.25 * 0.125 * 100, 1e-12);
}

TEST(ThesisReport, FitsMatchTheExactValuesAndAreComparedByValue) {
  const ThesisResult& r = result();
  ASSERT_EQ(r.fits.size(), 6u);
  for (const FitComparison& f : r.fits) {
    EXPECT_GE(f.fit.r2, 0.999) << f.arm << " " << f.quantity;
    EXPECT_EQ(f.radii.size(), 11u);
    // Both curves follow the exact values closely (a few per cent of the range at worst).
    const double range = *std::max_element(f.exact.begin(), f.exact.end()) -
                         *std::min_element(f.exact.begin(), f.exact.end());
    EXPECT_LT(f.max_dhgen_error(), 0.05 * range) << f.arm << " " << f.quantity;
    EXPECT_LT(f.max_thesis_error(), 0.05 * range) << f.arm << " " << f.quantity;
    // The thesis's equation is the same least-squares fit on the same points, its coefficients
    // rounded to six digits: the two curves agree far better than either follows the data.
    EXPECT_LT(f.max_curve_difference(), 1e-3 * range) << f.arm << " " << f.quantity;
  }
  // The thesis's eq. 4.26 is a0 + a1 r + ... with a0 = 0.249816 (evaluated at r = 0).
  EXPECT_NEAR(r.fits[0].thesis_polynomial(0), 0.249816, 1e-12);
}

TEST(ReportWriter, EscapesTextForHtmlAndMarkdown) {
  report::Document doc;
  doc.title = "<script>alert('x')</script> & co";
  doc.blocks.push_back(report::Paragraph{"a < b > c, `x|y<z>` and *bold*"});
  report::Table t;
  t.columns = {"a|b", "c"};
  t.rows = {{"1 | 2", "<td>"}};
  doc.blocks.push_back(t);
  const std::string html = report::to_html(doc), md = report::to_markdown(doc);
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; co"),
            std::string::npos);
  EXPECT_NE(html.find("<code>x|y&lt;z&gt;</code>"), std::string::npos);
  EXPECT_EQ(html.find("<td><td>"), std::string::npos);
  EXPECT_NE(md.find("| a\\|b | c |"), std::string::npos);
  EXPECT_NE(md.find("| 1 \\| 2 | \\<td\\> |"), std::string::npos);
  EXPECT_NE(md.find("`x\\|y<z>`"), std::string::npos);
  EXPECT_NE(md.find("\\*bold\\*"), std::string::npos);
  EXPECT_EQ(report::html_escape("\"'&"), "&quot;&#39;&amp;");
}

TEST(ReportWriter, RejectsARaggedTable) {
  report::Document doc;
  report::Table t;
  t.columns = {"a", "b"};
  t.rows = {{"1"}};
  doc.blocks.push_back(t);
  EXPECT_THROW(report::to_html(doc), std::invalid_argument);
  EXPECT_THROW(report::to_markdown(doc), std::invalid_argument);
}

/// The files report.md lists (and links: "- [name](file)") under "## Files".
std::vector<std::string> listed_files(const fs::path& md) {
  std::ifstream in(md);
  std::string line;
  std::vector<std::string> files;
  bool in_files = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0)
      in_files = line == "## Files";
    else if (in_files && line.rfind("- ", 0) == 0) {
      const std::size_t target = line.find("](");
      EXPECT_EQ(line.rfind("- [", 0), 0u) << line;
      EXPECT_NE(target, std::string::npos) << line;
      if (target != std::string::npos)
        files.push_back(line.substr(target + 2, line.size() - target - 3));
    }
  }
  return files;
}

void expect_writes_every_listed_file(bool figures) {
  const fs::path dir = fs::temp_directory_path() /
                       ("dhgen_thesis_" + std::to_string(::getpid()) + (figures ? "_f" : "_n"));
  fs::remove_all(dir);
  // A symlink planted under a figure's name (issue #24) is replaced, its target left alone.
  const fs::path victim = dir.string() + ".victim";
  test::write_text(victim, "precious\n");
  fs::create_directories(dir);
  fs::create_symlink(victim, dir / "fits_2r.png");
  std::vector<std::string> argv = {DHGEN_BINARY, "thesis", "--out", dir.string()};
  if (!figures) argv.push_back("--no-figures");
  ProcessOptions options;
  options.log = dir.string() + ".log";
  options.timeout_seconds = 120;
  ASSERT_TRUE(run_process(argv, options).ok());
  const std::vector<std::string> files = listed_files(dir / "report.md");
  EXPECT_GE(files.size(), 17u);
  for (const std::string& f : files) {
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
    EXPECT_GT(fs::file_size(dir / f), 0u) << f;
  }
  bool png = false;
  for (const std::string& f : files)
    if (f.size() > 4 && f.substr(f.size() - 4) == ".png") {
      png = true;
      std::ifstream in(dir / f, std::ios::binary);
      char magic[8] = {};
      in.read(magic, 8);
      EXPECT_EQ(std::string(magic + 1, 3), "PNG") << f;
    }
  EXPECT_EQ(png, figures);
  // The 3D views of both arms (dhgen view), where three.js is installed.
  if (fs::exists(fs::path(default_three_dir) / "three.min.js")) {
    for (const char* view : {"view_planar2r.html", "view_puma3.html"})
      EXPECT_NE(std::find(files.begin(), files.end(), view), files.end()) << view;
  }
  EXPECT_EQ(test::read_text(victim), "precious\n");
  EXPECT_EQ(fs::is_regular_file(fs::symlink_status(dir / "fits_2r.png")), figures);
  EXPECT_TRUE(test::folders_in(dir).empty());
  std::ifstream html(dir / "report.html");
  std::stringstream text;
  text << html.rdbuf();
  EXPECT_NE(text.str().find("</html>"), std::string::npos);
  EXPECT_EQ(text.str().find("src=\"/"), std::string::npos);  // figures are relative links
  EXPECT_NE(text.str().find("<li><a href=\"report.md\">report.md</a></li>"), std::string::npos);
  fs::remove_all(dir);
  fs::remove(options.log);
  fs::remove(victim);
}

TEST(ThesisCommand, WritesEveryFileItListsWithoutFigures) {
  expect_writes_every_listed_file(false);
}

TEST(ThesisCommand, WritesEveryFileItListsWithFigures) {
  if (!find_on_path("gnuplot")) GTEST_SKIP() << "gnuplot is not installed";
  expect_writes_every_listed_file(true);
}

TEST(ReportTemplate, ReadsEachKindOfBlockAndFillsItsPlaces) {
  TemplateValues v;
  v.text["x"] = "1.5";
  v.blocks["table"] = {report::Paragraph{"from the code"}};
  v.lists["runs"] = {{{"id", "a"}}, {{"id", "b"}}};
  v.figures = false;
  const report::Document doc = fill_template(
      "# a comment\n= Title\n\n## Head {{x}}\n\nline one\nline two = {{x}}\n\n- item one\n"
      "  continued\n- item two\n\n{{table}}\n\n!note a note\nits text\n\n!figure fig\ncaption\n\n"
      "!each runs\nrun {{id}}\n\n!without-figures figures\nnot drawn\n",
      v);
  EXPECT_EQ(doc.title, "Title");
  ASSERT_EQ(doc.blocks.size(), 7u);
  EXPECT_EQ(std::get<report::Heading>(doc.blocks[0]).text, "Head 1.5");
  EXPECT_EQ(std::get<report::Paragraph>(doc.blocks[1]).text, "line one line two = 1.5");
  EXPECT_EQ(std::get<report::List>(doc.blocks[2]).items,
            (std::vector<std::string>{"item one continued", "item two"}));
  EXPECT_EQ(std::get<report::Paragraph>(doc.blocks[3]).text, "from the code");
  EXPECT_EQ(std::get<report::Callout>(doc.blocks[4]).title, "a note");
  EXPECT_EQ(std::get<report::List>(doc.blocks[5]).items,
            (std::vector<std::string>{"run a", "run b"}));  // the figure is left out
  EXPECT_EQ(std::get<report::Callout>(doc.blocks[6]).text, "not drawn");
}

TEST(ReportTemplate, APhraseIsNotShownAndIsFilledWhereTheCodePicksIt) {
  const std::string text =
      "= T\n\ntext\n\n!phrase trend\n{{name}} = {{c}}: placements\n  cost more\n";
  EXPECT_EQ(fill_template(text, TemplateValues{}).blocks.size(), 1u);
  EXPECT_EQ(template_phrase(text, "trend", {{"name", "corr"}, {"c", "+0.77"}}),
            "corr = +0.77: placements cost more");
  EXPECT_THROW(template_phrase(text, "absent"), std::logic_error);
  EXPECT_THROW(template_phrase(text, "trend", {{"name", "corr"}}), std::logic_error);
  // Every phrase the report picks is in the embedded template.
  for (const char* name : {"chord", "kappa_r_mean", "kappa_r_mean_predictor", "torque_middle",
                           "torque_middle_predictor", "strong", "moderate"})
    EXPECT_NO_THROW(template_phrase(thesis_report_template(), name, {{"id", "T9"}, {"r", "0.44"}}))
        << name;
}

TEST(ReportTemplate, APlaceWithoutAValueNamesItsLine) {
  try {
    fill_template("= T\n\ntext {{missing}}\n", TemplateValues{});
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "apps/thesis/report.template:3: no value for {{missing}}");
  }
}

}  // namespace
}  // namespace dhgen
