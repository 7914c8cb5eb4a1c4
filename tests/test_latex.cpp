// The LaTeX document of `dhgen generate --latex` (generator/latex.hpp): names and subscripts
// typeset, summaries as mathematics, long sums broken, and the planar 2R's M, C and g term by
// term the thesis's closed forms (docs/methods.md §2). That pdflatex compiles every bundled
// arm's document is the ctest latex_compiles.<robot> (tests/latex_compiles.sh).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "derive.hpp"
#include "emit.hpp"
#include "kernels.hpp"
#include "latex.hpp"
#include "model.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

const Generated& planar_document() {
  static const Generated g = generate(
      load_model_text(test::read_text(test::robot_path("planar2r")), "planar2r.yaml"), {true});
  return g;
}

/// The right-hand side of `entry` ("M_{1,1}") in the document, its continuation rows joined.
std::string right_hand_side(const std::string& tex, const std::string& entry) {
  const std::string head = "\n" + entry + " &= ";
  std::size_t at = tex.find(head);
  if (at == std::string::npos) return "";
  at += head.size();
  std::string out;
  const std::string continuation = "&\\quad {} ";
  for (;;) {
    std::size_t end = tex.find('\n', at);
    std::string row = tex.substr(at, end - at);
    if (row.size() >= 3 && row.compare(row.size() - 3, 3, " \\\\") == 0) row.resize(row.size() - 3);
    out += (out.empty() ? "" : " ") + row;
    if (tex.compare(end + 1, continuation.size(), continuation) != 0) return out;
    at = end + 1 + continuation.size();
  }
}

/// A sum's terms, each with its sign ("+x", "-x"): split at the + and - outside braces and
/// parentheses.
std::multiset<std::string> terms(const std::string& sum) {
  std::multiset<std::string> out;
  std::string term = sum[0] == '-' ? "-" : "+";
  int depth = 0;
  for (std::size_t i = sum[0] == '-' ? 1 : 0; i < sum.size(); ++i) {
    const char c = sum[i];
    depth += (c == '{' || c == '(') - (c == '}' || c == ')');
    if (depth == 0 && (sum.compare(i, 3, " + ") == 0 || sum.compare(i, 3, " - ") == 0)) {
      out.insert(term);
      term = sum[i + 1];
      i += 2;
      continue;
    }
    term += c;
  }
  out.insert(term);
  return out;
}

TEST(Latex, Planar2rMatchesTheThesisClosedFormsTermByTerm) {
  // docs/methods.md §2, with the model's a_i = l_i, lc_i = l_i / 2, I_i = m_i l_i^2 / 12 and
  // g0 = 9.81, multiplied out by hand:
  //   M11 = I1 + I2 + m1 lc1^2 + m2 (a1^2 + lc2^2 + 2 a1 lc2 cos q2)
  //       = m1 l1^2 (1/12 + 1/4) + m2 l2^2 (1/12 + 1/4) + m2 l1^2 + m2 l1 l2 cos q2
  //   M12 = I2 + m2 (lc2^2 + a1 lc2 cos q2) = m2 l2^2 / 3 + m2 l1 l2 cos q2 / 2 = M21
  //   M22 = I2 + m2 lc2^2 = m2 l2^2 / 3
  //   g1  = (m1 lc1 + m2 a1) g0 cos q1 + m2 lc2 g0 cos(q1 + q2)
  //       = 4.905 m1 l1 cos q1 + 9.81 m2 l1 cos q1 + 4.905 m2 l2 cos(q1 + q2)
  //   g2  = m2 lc2 g0 cos(q1 + q2) = 4.905 m2 l2 cos(q1 + q2)
  // and C in the Christoffel form (§4) whose product C qd is the thesis's
  // [-h (2 qd1 qd2 + qd2^2), h qd1^2], h = m2 a1 lc2 sin q2 = m2 l1 l2 sin q2 / 2:
  //   C11 = -h qd2, C12 = -h (qd1 + qd2), C21 = h qd1, C22 = 0.
  const std::string h = "\\frac{1}{2} l_{1} l_{2} m_{2} ";
  const std::vector<std::pair<std::string, std::multiset<std::string>>> expected = {
      {"M_{1,1}",
       {"+\\frac{1}{3} l_{1}^{2} m_{1}", "+\\frac{1}{3} l_{2}^{2} m_{2}", "+l_{1}^{2} m_{2}",
        "+l_{1} l_{2} m_{2} \\cos q_{2}"}},
      {"M_{2,1}", {"+\\frac{1}{3} l_{2}^{2} m_{2}", "+" + h + "\\cos q_{2}"}},
      {"M_{1,2}", {"+M_{2,1}"}},
      {"M_{2,2}", {"+\\frac{1}{3} l_{2}^{2} m_{2}"}},
      {"C_{1,1}", {"-" + h + "\\dot q_{2} \\sin q_{2}"}},
      {"C_{2,1}", {"+" + h + "\\dot q_{1} \\sin q_{2}"}},
      {"C_{1,2}", {"-" + h + "\\dot q_{1} \\sin q_{2}", "-" + h + "\\dot q_{2} \\sin q_{2}"}},
      {"C_{2,2}", {"+0"}},
      {"g_{1}",
       {"+4.905 l_{1} m_{1} \\cos q_{1}", "+9.81 l_{1} m_{2} \\cos q_{1}",
        "+4.905 l_{2} m_{2} \\cos(q_{1} + q_{2})"}},
      {"g_{2}", {"+4.905 l_{2} m_{2} \\cos(q_{1} + q_{2})"}},
  };
  const std::string& tex = planar_document().latex;
  for (const auto& [entry, want] : expected) {
    const std::string value = right_hand_side(tex, entry);
    ASSERT_FALSE(value.empty()) << entry << " is not in the document";
    EXPECT_EQ(terms(value), want) << entry << " &= " << value;
  }
}

TEST(Latex, NamesCarryTheirSubscripts) {
  EXPECT_EQ(tex_parameter_name("l1"), "l_{1}");
  EXPECT_EQ(tex_parameter_name("m2"), "m_{2}");
  EXPECT_EQ(tex_parameter_name("Izz3"), "I_{zz,3}");
  EXPECT_EQ(tex_parameter_name("lc_2"), "l_{c,2}");
  EXPECT_EQ(tex_parameter_name("g"), "g");
  EXPECT_EQ(tex_parameter_name("alpha1"), "\\alpha_{1}");
  EXPECT_EQ(tex_parameter_name("payload"), "\\mathrm{payload}");
  EXPECT_EQ(tex_parameter_name("m_tool_2"), "m_{tool,2}");
  EXPECT_EQ(tex_parameter_name("k2x"), "\\mathrm{k2x}");

  const std::string& tex = planar_document().latex;
  EXPECT_NE(tex.find("\n\\tau_{f,1} &= 0"), std::string::npos);  // not \tau_f_{1}
  EXPECT_EQ(tex.find("\\mathrm{l1}"), std::string::npos);
  EXPECT_EQ(tex.find("_f_"), std::string::npos);
  KernelProgram base;
  base.tex = "Y_b";
  base.rows = 2;
  base.cols = 3;
  EXPECT_EQ(entry_name(base, 3), "(Y_b)_{2,2}");
}

TEST(Latex, SummariesAreMathematicsOrText) {
  for (const std::string& name : kernel_names()) {
    SCOPED_TRACE(name);
    const std::string summary = tex_summary(name);
    EXPECT_EQ(std::count(summary.begin(), summary.end(), '$') % 2, 0);
    // Outside $...$ nothing that needs math mode.
    bool math = false;
    for (const char c : summary) {
      if (c == '$') math = !math;
      if (!math) {
        EXPECT_EQ(std::string("_^").find(c), std::string::npos) << summary;
      }
    }
  }
  const std::string& tex = planar_document().latex;
  EXPECT_NE(tex.find("\\subsection*{\\texttt{inverse\\_dynamics}: $\\tau = M \\ddot q + C \\dot q "
                     "+ g + \\tau_f$"),
            std::string::npos);
  EXPECT_EQ(tex.find("tau = M qdd"), std::string::npos);
}

TEST(Latex, LongSumsBreakAcrossRowsAndLongProgramsAcrossEnvironments) {
  const Generated puma = generate(
      load_model_text(test::read_text(test::robot_path("puma560")), "puma560.yaml"), {true});
  // fk_{4} of the PUMA 560 is a sum of six products of five sines and cosines: two rows.
  const std::size_t fk4 = puma.latex.find("\n\\mathrm{fk}_{4} &= ");
  ASSERT_NE(fk4, std::string::npos);
  const std::size_t next_row = puma.latex.find('\n', fk4 + 1) + 1;
  EXPECT_EQ(puma.latex.compare(next_row, 10, "&\\quad {} "), 0);
  // No environment of more than 40 rows.
  std::size_t begin = 0;
  while ((begin = puma.latex.find("\\begin{align*}\n", begin)) != std::string::npos) {
    const std::size_t end = puma.latex.find("\\end{align*}", begin);
    ASSERT_NE(end, std::string::npos);
    EXPECT_LE(std::count(puma.latex.begin() + begin, puma.latex.begin() + end, '\n'), 41);
    begin = end;
  }
}

}  // namespace
}  // namespace dhgen
