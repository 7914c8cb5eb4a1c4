// simplify_trig (generator/simplify.hpp): the Pythagorean identity wherever it makes an
// expression smaller, never a change of value.
#include <gtest/gtest.h>

#include <cmath>

#include "simplify.hpp"

namespace dhgen {
namespace {

using GiNaC::cos;
using GiNaC::ex;
using GiNaC::pow;
using GiNaC::sin;
using GiNaC::symbol;

const symbol x("x"), y("y"), a("a"), b("b");

double at(const ex& e, double vx, double vy, double va, double vb) {
  const ex v = e.subs(GiNaC::lst{x == vx, y == vy, a == va, b == vb}).evalf();
  return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
}

TEST(SimplifyTrig, PythagoreanIdentityCollapses) {
  EXPECT_TRUE(simplify_trig((pow(sin(x), 2) + pow(cos(x), 2)).expand()).is_equal(1));
  EXPECT_TRUE(
      simplify_trig((a * pow(sin(x), 2) + a * pow(cos(x), 2) + b).expand()).is_equal(a + b));
  // Each angle on its own: x's squares cancel, y's only appear once.
  const ex mixed = (pow(sin(x), 2) + pow(cos(x), 2) + pow(sin(y), 2)).expand();
  EXPECT_TRUE(simplify_trig(mixed).is_equal(1 + pow(sin(y), 2)));
}

TEST(SimplifyTrig, ChoosesTheSmallerSubstitution) {
  // 2 s^2 + c^2 = 1 + s^2 (replacing c^2) has fewer nodes than 2 - c^2 ... both are 2 terms;
  // 3 s^2 + c^2 + a c^2 is smaller as 1 + 2 s^2 + a c^2 or 3 + a c^2 - 2 c^2: never larger.
  const ex e = (3 * pow(sin(x), 2) + pow(cos(x), 2) + a * pow(cos(x), 2)).expand();
  const ex s = simplify_trig(e);
  EXPECT_LT(expression_size(s), expression_size(e));
  for (double vx : {-2.0, 0.3, 1.7}) EXPECT_NEAR(at(s, vx, 0, 0.7, 0), at(e, vx, 0, 0.7, 0), 1e-14);
}

TEST(SimplifyTrig, LeavesWhatItCannotShrink) {
  for (const ex& e : {ex(pow(sin(x), 2) + a), ex(sin(x) * cos(x)),
                      ex(pow(sin(x), 2) * pow(cos(y), 2)), ex(a * b + x)})
    EXPECT_TRUE(simplify_trig(e).is_equal(e)) << e;
}

TEST(SimplifyTrig, KeepsTheValue) {
  const ex e = (pow(a * sin(x) + b * cos(x), 2) + pow(a * cos(x) - b * sin(x), 2) +
                sin(x) * cos(y) * pow(sin(y), 2))
                   .expand();
  const ex s = simplify_trig(e);
  EXPECT_LT(expression_size(s), expression_size(e));
  for (double vx : {-2.5, 0.1, 1.2})
    for (double vy : {-0.4, 2.2})
      EXPECT_NEAR(at(s, vx, vy, 0.3, -1.1), at(e, vx, vy, 0.3, -1.1), 1e-13);
}

TEST(ContractAngleSums, ProductsOfSinesAndCosinesBecomeAngleSums) {
  // cos x cos y - sin x sin y = cos(x + y), sin x cos y + cos x sin y = sin(x + y), with the
  // rest of each term and its coefficient alike; a sum of three angles in two steps.
  EXPECT_TRUE(contract_angle_sums(a * cos(x) * cos(y) - a * sin(x) * sin(y) + b)
                  .is_equal(a * cos(x + y) + b));
  EXPECT_TRUE(
      contract_angle_sums(3 * sin(x) * cos(y) + 3 * cos(x) * sin(y)).is_equal(3 * sin(x + y)));
  const symbol z("z");
  const ex three = cos(x + y + z);
  const ex expanded =
      (cos(x) * (cos(y) * cos(z) - sin(y) * sin(z)) - sin(x) * (sin(y) * cos(z) + cos(y) * sin(z)))
          .expand();
  EXPECT_TRUE(contract_angle_sums(expanded).is_equal(three)) << contract_angle_sums(expanded);
}

TEST(ContractAngleSums, LeavesTermsThatDoNotPair) {
  for (const ex& e : {ex(cos(x) * cos(y) - 2 * sin(x) * sin(y)), ex(cos(x) * cos(y)),
                      ex(sin(x) * cos(x)), ex(a * cos(x) * cos(y) - b * sin(x) * sin(y))})
    EXPECT_TRUE(contract_angle_sums(e).is_equal(e.expand())) << e;
  const ex e = (a * sin(x) * cos(y) + a * cos(x) * sin(y) + pow(sin(x), 2) * cos(y)).expand();
  for (double vx : {-1.3, 0.4})
    for (double vy : {0.2, 2.9})
      EXPECT_NEAR(at(contract_angle_sums(e), vx, vy, 0.8, 0), at(e, vx, vy, 0.8, 0), 1e-14);
}

TEST(ExpressionSize, CountsNodes) {
  EXPECT_EQ(expression_size(x), 1u);
  EXPECT_EQ(expression_size(x + y), 3u);      // add(x, y)
  EXPECT_EQ(expression_size(sin(x)), 2u);     // sin(x)
  EXPECT_EQ(expression_size(pow(x, 2)), 3u);  // power(x, 2)
}

}  // namespace
}  // namespace dhgen
