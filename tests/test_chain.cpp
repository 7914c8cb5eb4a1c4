// The chain builder evaluates a model's constants exactly, as the generated code will use
// them: what it accepts means the same in exact and in double-precision arithmetic, and
// whatever GiNaC cannot evaluate is a model error naming file, line and field.
#include <gtest/gtest.h>

#include <cmath>

#include "chain.hpp"
#include "printer.hpp"

namespace dhgen {
namespace {

// A valid one-link model; line 8 holds `a`, line 12 the parameters.
const std::string base =
    "name: arm\n"
    "gravity: [0, 0, -9.81]\n"
    "links:\n"
    "  - mass: 1\n"
    "    com: [0, 0, 0]\n"
    "    inertia: [0, 0, 0]\n"
    "    joint: revolute\n"
    "    a: A\n"
    "    alpha: 0\n"
    "    d: 0\n"
    "    theta: 0\n"
    "parameters: {l1: 0.3, big: 1e-300}\n";

std::string with_a(const std::string& a) {
  std::string text = base;
  return text.replace(text.find("a: A") + 3, 1, a);
}

/// Asserts that the loader accepts `a` (its double-precision checks pass) and build_chain
/// rejects it at bad.yaml:8, field links[1].a, with `message`.
void expect_chain_rejects(const std::string& a, const std::string& message) {
  SCOPED_TRACE(a);
  const Model model = load_model_text(with_a(a), "bad.yaml");
  try {
    build_chain(model);
    ADD_FAILURE() << "accepted";
  } catch (const ModelError& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("bad.yaml:8: field 'links[1].a' (lists count from 1): ", 0), 0u)
        << e.what();
    EXPECT_NE(e.message.find(message), std::string::npos) << e.what();
  }
}

TEST(ChainExactArithmetic, GinacErrorsAreLocatedModelErrors) {
  // 0.1 + 0.2 - 0.3 is 5.6e-17 in double precision and exactly 0 for the generator.
  expect_chain_rejects("1/(0.1+0.2-0.3)",
                       "cannot be evaluated exactly: power::eval(): division by zero");
  expect_chain_rejects("0^0", "cannot be evaluated exactly: 0^0 is undefined");
  expect_chain_rejects("(0.1+0.2-0.3)^(-2)", "cannot be evaluated exactly: 0^-2 is undefined");
}

TEST(ChainExactArithmetic, ConstantsAreRealInExactArithmetic) {
  // sqrt(5.6e-17 - 5e-17) is real in double precision, sqrt(-5e-17) exactly: the generated
  // fk would silently differ from the numeric one.
  expect_chain_rejects("1+1e8*sqrt(0.1+0.2-0.3-5e-17)", "is not real in exact arithmetic");
  expect_chain_rejects("l1+sqrt(0.1+0.2-0.3-5e-17)", "is not real in exact arithmetic");
  expect_chain_rejects("sqrt(0.1+0.2-l1-5e-17)", "in exact arithmetic, not a real number");
}

TEST(ChainExactArithmetic, DoubleAndExactValuesAgree) {
  expect_chain_rejects("1e8*sqrt(0.1+0.2-0.3)",
                       "it is 0.0 in exact arithmetic (as the generated code computes it) but "
                       "0.745");
  // Rounding that stays at rounding level is fine: 0.1 + 0.2 - 0.3 is 0 here and 5.6e-17
  // in the numeric backends.
  for (const char* a : {"0.1+0.2-0.3", "sqrt(2)/2", "l1^2*cos(pi/7)", "(l1-0.3)*1e6", "sin(1e5)"})
    EXPECT_NO_THROW(build_chain(load_model_text(with_a(a), "bad.yaml"))) << a;
}

TEST(ChainExactArithmetic, FoldedConstantsAreBounded) {
  // 1e308 * l1 is finite for the loader, but products such as m a^2 would print as inf.
  expect_chain_rejects("1e308*big", "exceeds 1e15 in magnitude");
  expect_chain_rejects("2^64", "exceeds 1e15 in magnitude");
  EXPECT_NO_THROW(build_chain(load_model_text(with_a("1e15*big"), "bad.yaml")));
}

TEST(ChainExactArithmetic, ConstantsBeyondTheBudgetAreLocatedModelErrors) {
  // Every value has 64 terms, within the loader's bound; the link's first moment m c has
  // 64 * 64 = 4096 and its inertia m |c|^2 about 260000, beyond the budget of an expression.
  const auto sum = [](const std::string& name) {
    std::string out;
    for (int i = 1; i <= 8; ++i) out += (i > 1 ? "+" : "") + name + std::to_string(i);
    return out;
  };
  std::string params = "parameters: {";
  for (const char* name : {"w", "x", "y", "z"})
    for (int i = 1; i <= 8; ++i) params += std::string(name) + std::to_string(i) + ": 0.01, ";
  params.replace(params.size() - 2, 2, "}\n");
  std::string text = with_a("0.5");
  text = text.substr(0, text.find("parameters:")) + params;
  text.replace(text.find("mass: 1"), 7, "mass: (" + sum("w") + ")*(" + sum("x") + ")");
  text.replace(text.find("com: [0"), 7, "com: [(" + sum("y") + ")*(" + sum("z") + ")");
  const Model model = load_model_text(text, "bad.yaml");
  try {
    build_chain(model);
    ADD_FAILURE() << "accepted";
  } catch (const ModelError& e) {
    // Located at the largest value (the first of those with 64 terms: mass, line 4).
    EXPECT_EQ(
        std::string(e.what()).rfind("bad.yaml:4: field 'links[1].mass' (lists count from 1): ", 0),
        0u)
        << e.what();
    EXPECT_NE(e.message.find("the exact constants of links[1] (line 4): an expression would "
                             "expand to more than 20000 terms, the budget of one expression; "
                             "the model's largest values once expanded: links[1].mass (64 terms), "
                             "links[1].com[1] (64 terms)"),
              std::string::npos)
        << e.what();
  }
}

TEST(ChainExactArithmetic, ThePrinterNeverEmitsInfOrNan) {
  EXPECT_THROW(double_literal(HUGE_VAL), std::domain_error);
  EXPECT_THROW(double_literal(std::nan("")), std::domain_error);
  EXPECT_EQ(double_literal(0.1), "0.1");
}

}  // namespace
}  // namespace dhgen
