// The printer (generator/printer.hpp): parentheses from precedence, operands in a fixed
// order, operation counts of exactly the printed text, LaTeX with exact rationals, and
// matrix outputs labelled with their entry.
#include <gtest/gtest.h>

#include "printer.hpp"

namespace dhgen {
namespace {

using GiNaC::ex;
using GiNaC::pow;
using GiNaC::symbol;

const symbol a("a"), b("b"), c("c"), x("x");

NameMap names() { return {{a, "a"}, {b, "b"}, {c, "c"}, {x, "x"}}; }

using ExSet = Printer::ExSet;

std::string cpp(const ex& e) {
  const NameMap n = names();
  return Printer(n).print(e);
}

/// The text of an exact constant in C++ (its nearest double).
std::string number(const ex& e) {
  return double_literal(GiNaC::ex_to<GiNaC::numeric>(e.evalf()).to_double());
}

std::string tex(const ex& e) {
  const NameMap n = names();
  return Printer(n, Syntax::latex).print(e);
}

TEST(Printer, ParenthesesComeFromPrecedence) {
  EXPECT_EQ(cpp(a + b), "a + b");  // no parentheses around a whole sum
  EXPECT_EQ(cpp(-a), "-a");        // nor around a whole negation
  EXPECT_EQ(cpp(-2 * a * b), "-2.0*a*b");
  EXPECT_EQ(cpp(c * (a + b)), "(a + b)*c");  // a sum inside a product
  EXPECT_EQ(cpp(a - b * c), "a - b*c");      // a product inside a sum
  EXPECT_EQ(cpp(pow(x, 2)), "x*x");
  EXPECT_EQ(cpp(a * pow(x, 2)), "(x*x)*a");  // x*x evaluated first, as before
  EXPECT_EQ(cpp(pow(x, 2) + pow(a, 2)), "a*a + x*x");
  EXPECT_EQ(cpp(a / b), "a/b");
  EXPECT_EQ(cpp(a / (b * c)), "a/b/c");
  EXPECT_EQ(cpp(1 / (a + b)), "1.0/(a + b)");
  EXPECT_EQ(cpp(GiNaC::sqrt(a + b)), "dhgen::lanes::sqrt(a + b)");
  EXPECT_EQ(cpp(ex(GiNaC::numeric(1, 4))), "0.25");
}

TEST(Printer, OrderDoesNotDependOnGinacsTermOrder) {
  // Positive terms first, each group by text; factors by text ('(' before letters).
  EXPECT_EQ(cpp(c - a + b), "b + c - a");
  EXPECT_EQ(cpp(c * b * a), "a*b*c");
}

TEST(Printer, CountsTheOperationsItPrints) {
  const NameMap n = names();
  Printer p(n);
  EXPECT_EQ(p.print(a * b + c * pow(x, 3) - GiNaC::sqrt(a)),
            "(x*x*x)*c + a*b - dhgen::lanes::sqrt(a)");
  EXPECT_EQ(p.ops().mul, 4);  // a*b, x*x*x (2), (..)*c
  EXPECT_EQ(p.ops().add, 2);
  EXPECT_EQ(p.ops().calls, 1);
}

TEST(Printer, Latex) {
  EXPECT_EQ(tex(a * x / 3), "\\frac{1}{3} a x");
  EXPECT_EQ(tex(a * pow(x, 2) - b), "a x^{2} - b");
  EXPECT_EQ(tex(a / (b + c)), "\\frac{a}{b + c}");
  EXPECT_EQ(tex(GiNaC::sin(x) * ex(GiNaC::numeric(5, 2))), "\\frac{5}{2} \\sin x");
  EXPECT_EQ(tex(GiNaC::sin(x) * ex(GiNaC::numeric(1, 4))), "0.25 \\sin x");
  EXPECT_EQ(tex(ex(GiNaC::numeric(1, 40000))), "2.5 \\cdot 10^{-5}");
  EXPECT_EQ(tex(GiNaC::sqrt(a)), "\\sqrt{a}");
}

TEST(Printer, LatexReadsAsAPaperWritesIt) {
  const symbol qd("qd1");
  NameMap n = names();
  n[qd] = "\\dot q_{1}";
  const auto print = [&](const ex& e) { return Printer(n, Syntax::latex).print(e); };
  // sin of a symbol without parentheses, of anything else with; powers on the function.
  EXPECT_EQ(print(GiNaC::sin(x)), "\\sin x");
  EXPECT_EQ(print(GiNaC::cos(a + x)), "\\cos(a + x)");
  EXPECT_EQ(print(a * pow(GiNaC::cos(x), 2)), "a \\cos^{2} x");
  EXPECT_EQ(print(a * pow(GiNaC::sin(a + x), 3)), "a \\sin^{3}(a + x)");
  // Number, parameters, rates, sums, then sines and cosines; numbers after the other terms.
  EXPECT_EQ(print(GiNaC::sin(x) * GiNaC::cos(a) * qd * (b + c) * a * 3),
            "3 a \\dot q_{1} (b + c) \\cos a \\sin x");
  EXPECT_EQ(print(2 * pow(GiNaC::cos(x), 2) - 1), "2 \\cos^{2} x - 1");
  EXPECT_EQ(print(a + 1), "a + 1");
  // The terms where a long sum breaks, in the order print writes them.
  Printer p(n, Syntax::latex);
  const std::vector<Printer::Term> terms = p.print_terms(b - a * qd + 2);
  ASSERT_EQ(terms.size(), 3u);
  EXPECT_EQ(terms[0].text, "b");
  EXPECT_EQ(terms[1].text, "2");
  EXPECT_EQ(terms[2].text, "a \\dot q_{1}");
  EXPECT_TRUE(terms[2].negative);
  EXPECT_EQ(p.print_terms(-a * b).size(), 1u);
  EXPECT_TRUE(p.print_terms(-a * b)[0].negative);
}

TEST(Printer, TextKeepsConstantsExactAndWritesProductsWithSpaces) {
  const NameMap n = names();
  Printer p(n, Syntax::text);
  const symbol l("l");  // unnamed: written by its own name
  EXPECT_EQ(p.print(2 * pow(a, 2) + GiNaC::Pi * b - GiNaC::sqrt(ex(2))), "2 a^2 + b pi - sqrt(2)");
  EXPECT_EQ(p.print(GiNaC::numeric(1, 3) * l), "1/3 l");
  EXPECT_EQ(p.print(GiNaC::numeric(1, 8) * a), "0.125 a");
  EXPECT_EQ(p.print(pow(a + b, 3)), "(a + b)^3");
  EXPECT_EQ(p.print(pow(a, GiNaC::numeric(1, 3))), "a^(1/3)");
  EXPECT_EQ(p.print(GiNaC::sin(a) * c), "c sin(a)");
  // As a factor, a sum is parenthesised and a product is not.
  EXPECT_EQ(p.print_factor(a + b), "(a + b)");
  EXPECT_EQ(p.print_factor(2 * a * b), "2 a b");
  EXPECT_EQ(p.ops().flops(), 0);  // nothing is counted
  EXPECT_TRUE(is_negative(-2 * a));
  EXPECT_FALSE(is_negative(b - a));
}

TEST(PrintKernel, MatrixOutputsCarryTheirEntry) {
  const symbol q("q0");
  Program p;
  p.outputs = {a, b, -c, ex(0)};  // 2 x 2, column-major
  const PrintedKernel k = print_kernel(p, names(), {q}, 2, "M");
  ASSERT_EQ(k.lines.size(), 4u);
  EXPECT_EQ(k.lines[0], "out[0] = a;  // M(0, 0)");
  EXPECT_EQ(k.lines[1], "out[1] = b;  // M(1, 0)");
  EXPECT_EQ(k.lines[2], "out[2] = -c;  // M(0, 1)");
  EXPECT_EQ(k.lines[3], "out[3] = 0.0;  // M(1, 1)");
  // A vector's outputs need no label.
  EXPECT_EQ(print_kernel(p, names(), {q}, 4, "g").lines[2], "out[2] = -c;");
}

TEST(PrintKernel, SinesAndCosinesOnceEachInAFixedOrder) {
  const symbol q0("q0"), q1("q1");
  NameMap n = names();
  n[q0] = "q[0]";
  n[q1] = "q[1]";
  Program p;
  const symbol t("t");
  p.temps = {{t, a * GiNaC::cos(q0 + q1) + GiNaC::sin(q0)}};
  p.outputs = {t * GiNaC::cos(q0 + q1)};
  const PrintedKernel k = print_kernel(p, n, {q0, q1});
  const std::vector<std::string> angles = {"q[0]", "q[0] + q[1]"};
  EXPECT_EQ(k.angles, angles);
  const std::vector<std::string> expected = {"const auto s1 = sin_a[0];",
                                             "const auto c12 = cos_a[1];",
                                             "const auto t0 = a*c12 + s1;", "out[0] = c12*t0;"};
  EXPECT_EQ(k.lines, expected);
  // From the joint angles' sines and cosines: a sum by the angle-sum identities.
  const std::vector<std::string> from_sincos = {
      "sin_a[0] = sin_q[0];", "cos_a[0] = cos_q[0];", "sin_a[1] = sin_q[0];",
      "cos_a[1] = cos_q[0];", "dhgen::trig::add_angle(sin_a[1], cos_a[1], sin_q[1], cos_q[1]);"};
  EXPECT_EQ(k.from_sincos, from_sincos);
  EXPECT_EQ(k.ops.calls, 2);
  EXPECT_EQ(k.ops.mul, 2);
  EXPECT_EQ(k.ops.add, 2);  // q[0] + q[1] and a*c12 + s1
  // What the printed statements read, which decides the parameters named (emit.cpp): the body
  // reads a, sin_a and cos_a, not q, which only the angles read; from_sincos reads sin_q, cos_q.
  EXPECT_EQ(k.reads, (ExSet{a}));
  EXPECT_TRUE(k.reads_sin_a);
  EXPECT_TRUE(k.reads_cos_a);
  EXPECT_EQ(k.angle_reads, (ExSet{q0, q1}));
  EXPECT_TRUE(k.reads_sin_q);
  EXPECT_EQ(k.angle_calls, 2);
}

TEST(PrintKernel, ReadsAreThoseOfThePrintedStatements) {
  const symbol q0("q0"), q1("q1");
  NameMap n = names();
  n[q0] = "q[0]";
  n[q1] = "q[1]";
  Program p;
  // q1 outside a cosine (as a prismatic joint's), a parameter in the only angle, which is no
  // sum of joint angles: the body reads q and x but not sin_a; from_sincos not sin_q.
  p.outputs = {GiNaC::cos(2 * q0 + b) * x + q1};
  const PrintedKernel k = print_kernel(p, n, {q0, q1});
  EXPECT_EQ(k.reads, (ExSet{q1, x}));
  EXPECT_FALSE(k.reads_sin_a);
  EXPECT_TRUE(k.reads_cos_a);
  EXPECT_EQ(k.angle_reads, (ExSet{b, q0}));
  EXPECT_FALSE(k.reads_sin_q);
  EXPECT_EQ(k.angle_calls, 1);
}

TEST(PrintKernel, DifferencesOffsetsAndOtherAnglesFromSinesAndCosines) {
  const symbol q0("q0"), q1("q1");
  NameMap n = names();
  n[q0] = "q[0]";
  n[q1] = "q[1]";
  Program p;
  const ex offset = GiNaC::numeric(1, 2);
  p.outputs = {GiNaC::sin(q0 - q1 + offset), GiNaC::cos(2 * q1), GiNaC::sin(q1 + a)};
  const PrintedKernel k = print_kernel(p, n, {q0, q1});
  const std::vector<std::string> angles = {"2.0*q[1]", "a + q[1]", "0.5 + q[0] - q[1]"};
  ASSERT_EQ(k.angles, angles);
  const std::vector<std::string> from_sincos = {
      // 2 q1 is no sum of joint angles: from q
      "sin_a[0] = std::sin(2.0*q[1]);", "cos_a[0] = std::cos(2.0*q[1]);",
      // an offset of named parameters: their sine and cosine
      "sin_a[1] = sin_q[1];", "cos_a[1] = cos_q[1];",
      "dhgen::trig::add_angle(sin_a[1], cos_a[1], std::sin(a), std::cos(a));",
      // a difference, and a numeric offset as the numbers sin 0.5 and cos 0.5
      "sin_a[2] = sin_q[0];", "cos_a[2] = cos_q[0];",
      "dhgen::trig::add_angle(sin_a[2], cos_a[2], -sin_q[1], cos_q[1]);",
      "dhgen::trig::add_angle(sin_a[2], cos_a[2], " + number(GiNaC::sin(offset)) + ", " +
          number(GiNaC::cos(offset)) + ");"};
  EXPECT_EQ(k.from_sincos, from_sincos);
  // Only plain sums of joint angles are named by their joints.
  EXPECT_EQ(k.lines[0], "const auto cn0 = cos_a[0];");
  EXPECT_EQ(k.lines[1], "const auto sn1 = sin_a[1];");
  EXPECT_EQ(k.lines[2], "const auto sn2 = sin_a[2];");
}

TEST(PrintKernel, ALongProgramIsSplitIntoPartsSharingSlots) {
  // Five temporaries in parts of two: t0 and t1 are last read by part 2, t2 by the outputs
  // (part 3), t3 by part 3, t4 is part 3's own. A part stores what later parts read after
  // its own reads, so t2 and t3 take the slots of t1 and t0.
  const symbol q0("q0");
  NameMap n = names();
  n[q0] = "q[0]";
  const symbol t0("t0"), t1("t1"), t2("t2"), t3("t3"), t4("t4");
  Program p;
  p.temps = {{t0, a * GiNaC::sin(q0) + b},
             {t1, 2 * t0 + c},
             {t2, t0 * x + a},
             {t3, t1 * b + c},
             {t4, t3 * t3 + a}};
  p.outputs = {t4 + t2, x};
  const PrintedKernel k = print_kernel(p, n, {q0}, 1, "out", {4, 2});
  // sin q0 comes from sin_a, as unsplit, into the first slot of v.
  ASSERT_EQ(k.angles, std::vector<std::string>{"q[0]"});
  const std::vector<std::string> preamble = {
      "V v[3];  // sines, cosines and temporaries that the parts share", "v[0] = sin_a[0];"};
  EXPECT_EQ(k.lines, preamble);
  EXPECT_EQ(k.shared, 3u);
  ASSERT_EQ(k.parts.size(), 3u);
  const std::vector<std::string> part1 = {
      "const auto t0 = a*v[0] + b;", "const auto t1 = 2.0*t0 + c;",
      "v[1] = dhgen::lanes::as<V>(t0);", "v[2] = dhgen::lanes::as<V>(t1);"};
  const std::vector<std::string> part2 = {
      "const auto t2 = a + v[1]*x;", "const auto t3 = b*v[2] + c;",
      "v[2] = dhgen::lanes::as<V>(t2);", "v[1] = dhgen::lanes::as<V>(t3);"};
  const std::vector<std::string> part3 = {"const auto t4 = v[1]*v[1] + a;", "out[0] = t4 + v[2];",
                                          "out[1] = x;"};
  EXPECT_EQ(k.parts[0].lines, part1);
  EXPECT_EQ(k.parts[1].lines, part2);
  EXPECT_EQ(k.parts[2].lines, part3);
  // The inputs each part reads (sin(q0) comes from v).
  EXPECT_EQ(k.parts[0].symbols, (std::set<ex, GiNaC::ex_is_less>{a, b, c}));
  EXPECT_EQ(k.parts[2].symbols, (std::set<ex, GiNaC::ex_is_less>{a, x}));
  EXPECT_EQ(k.reads, (ExSet{a, b, c, x}));
  // The same operations as unsplit.
  const PrintedKernel whole = print_kernel(p, n, {q0});
  EXPECT_TRUE(whole.parts.empty());
  EXPECT_EQ(k.ops.mul, whole.ops.mul);
  EXPECT_EQ(k.ops.add, whole.ops.add);
  EXPECT_EQ(k.ops.calls, whole.ops.calls);
}

}  // namespace
}  // namespace dhgen
