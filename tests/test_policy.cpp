// The stages between derivation and printing (generator/program.hpp, policy.hpp): the
// recorder shares common subexpressions as they are formed, dead temporaries are dropped,
// each policy keeps what it promises, and forward differentiation of a program agrees with
// GiNaC's derivative of the same expression written out.
#include <gtest/gtest.h>

#include "policy.hpp"
#include "program.hpp"

namespace dhgen {
namespace {

using GiNaC::cos;
using GiNaC::ex;
using GiNaC::sin;
using GiNaC::symbol;

const symbol q("q"), r("r"), a("a"), b("b");

/// The program's outputs with every temporary substituted back: closed forms in the inputs.
std::vector<ex> inline_program(const Program& p) {
  GiNaC::exmap values;
  for (const Temp& t : p.temps) values[t.name] = t.value.subs(values);
  std::vector<ex> out;
  for (const ex& o : p.outputs) out.push_back(o.subs(values).expand());
  return out;
}

TEST(Recorder, TrivialValuesAreNotRecorded) {
  Recorder rec;
  for (const ex& e : {ex(3), ex(q), ex(-q), ex(sin(q)), ex(-cos(q + r))})
    EXPECT_TRUE(rec.intern(e).is_equal(e));
  EXPECT_TRUE(rec.temps().empty());
}

TEST(Recorder, SharesIdenticalDefinitionsUpToSign) {
  Recorder rec;
  const ex t = rec.intern(a * b);
  EXPECT_TRUE(rec.intern(a * b).is_equal(t));
  EXPECT_TRUE(rec.intern(-a * b).is_equal(-t));
  const ex u = rec.intern(t + q);
  EXPECT_FALSE(u.is_equal(t));
  ASSERT_EQ(rec.temps().size(), 2u);
  EXPECT_TRUE(rec.temps()[0].value.is_equal(a * b));
  EXPECT_TRUE(rec.temps()[1].value.is_equal(t + q));  // uses the earlier temporary
}

TEST(Recorder, ProgramKeepsOnlyWhatTheOutputsNeed) {
  Recorder rec;
  const ex t0 = rec.intern(a * b);
  rec.intern(a * q);  // dead
  const ex t2 = rec.intern(t0 + r);
  const Program p = rec.program({t2});
  ASSERT_EQ(p.temps.size(), 2u);
  EXPECT_TRUE(ex(p.temps[0].name).is_equal(t0));
  EXPECT_TRUE(ex(p.temps[1].name).is_equal(t2));
  EXPECT_TRUE(inline_program(p)[0].is_equal(a * b + r));
}

TEST(Policy, EachPolicyKeepsWhatItPromises) {
  const ex e = a * (b + q) + a * (b + q) * (sin(q) * sin(q) + cos(q) * cos(q));
  Policy identity = Policy::identity();
  EXPECT_TRUE(identity.reduce(e).is_equal(e.expand()));  // expanded, nothing recorded
  EXPECT_TRUE(identity.program({identity.reduce(e)}).temps.empty());

  Policy cse = Policy::cse();
  const ex t = cse.reduce(e);
  EXPECT_TRUE(GiNaC::is_a<symbol>(t));
  const Program p = cse.program({t});
  ASSERT_EQ(p.temps.size(), 1u);
  EXPECT_TRUE(p.temps[0].value.is_equal(e.expand()));  // not simplified

  Policy trig = Policy::cse_trig();
  const Program pt = trig.program({trig.reduce(e)});
  ASSERT_EQ(pt.temps.size(), 1u);
  EXPECT_TRUE(pt.temps[0].value.is_equal((2 * a * (b + q)).expand()));  // s^2 + c^2 = 1

  Policy closed = Policy::closed_form(12);
  EXPECT_TRUE(closed.reduce(e).is_equal((2 * a * (b + q)).expand()));
  EXPECT_THROW(closed.reduce(GiNaC::pow(a + b + q + r, 3)), ClosedFormTooLarge);
}

TEST(Budget, TermsAreBoundedBeforeExpanding) {
  // A sum adds, a product multiplies, a power of a sum is a multinomial count, a negative
  // power or a function is one term whose expansion counts as inner work.
  const ex s = a + b + q + r, t = a + b + q - r;
  double inner = 0;
  EXPECT_DOUBLE_EQ(expanded_terms(s * (a + b) + q, 1000, inner), 9);
  EXPECT_DOUBLE_EQ(expanded_terms(GiNaC::pow(s, 3), 1000, inner), 20);  // (6 choose 3)
  EXPECT_DOUBLE_EQ(inner, 0);
  EXPECT_DOUBLE_EQ(expanded_terms(a * GiNaC::pow(s, -2) + sin(s * t), 1000, inner), 2);
  EXPECT_DOUBLE_EQ(inner, 10 + 16);
  // The count stops past the limit, so a huge expression costs no more than a small one.
  EXPECT_DOUBLE_EQ(expanded_terms(GiNaC::pow(s, 60) * GiNaC::pow(t, 60), 100, inner), 101);
}

TEST(Budget, EveryPolicyRefusesAnExpressionBeyondItBeforeExpandingIt) {
  const ex s = a + b + q + r, t = a + b + q - r, u = a + 2 * b + q + r;
  for (Policy policy : {Policy::identity({20, 1000}), Policy::cse_trig({20, 1000}),
                        Policy::closed_form(1000, {20, 1000})}) {
    EXPECT_NO_THROW(policy.reduce(GiNaC::pow(s, 3)));  // 20 terms
    try {
      policy.reduce(s * t * u);  // 64 terms before like terms combine
      ADD_FAILURE() << "accepted";
    } catch (const ExpressionTooLarge& e) {
      EXPECT_STREQ(e.what(),
                   "an expression would expand to more than 20 terms, the budget of one "
                   "expression");
    }
  }
  // And the terms of one derivation in all: 20, 21, then 16 more.
  Policy policy = Policy::cse({1000, 50});
  policy.reduce(GiNaC::pow(s, 3));
  policy.reduce(GiNaC::pow(s, 3) + q);
  try {
    policy.reduce(s * t);
    ADD_FAILURE() << "accepted";
  } catch (const ExpressionTooLarge& e) {
    EXPECT_STREQ(e.what(),
                 "its expressions would expand to more than 50 terms in all, the budget of one "
                 "derivation");
  }
}

TEST(Differentiate, AgreesWithTheDerivativeOfTheWrittenOutExpression) {
  // f = (a sin q + b)^2 cos(q + r) through shared temporaries; d/dq and d/dt with q' = r.
  Policy policy = Policy::cse();
  const ex s = policy.reduce(a * sin(q) + b);
  const ex f = policy.reduce(policy.reduce(s * s) * cos(q + r));
  const ex g = policy.reduce(s * q);
  const Program p = policy.program({f, g});
  ASSERT_GE(p.temps.size(), 3u);
  const std::vector<ex> closed = inline_program(p);

  const std::vector<ex> by_q = differentiate(p, {{q, 1}}, policy);
  const symbol qd("qd");
  const std::vector<ex> by_t = differentiate(p, {{q, qd}}, policy);
  const Program dq = policy.program(by_q), dt = policy.program(by_t);
  const std::vector<ex> dq_closed = inline_program(dq), dt_closed = inline_program(dt);
  for (std::size_t i = 0; i < closed.size(); ++i) {
    EXPECT_TRUE((dq_closed[i] - closed[i].diff(q)).expand().is_zero()) << i;
    EXPECT_TRUE((dt_closed[i] - closed[i].diff(q) * qd).expand().is_zero()) << i;
  }
}

TEST(Differentiate, WithoutCseGivesClosedForms) {
  Policy policy = Policy::closed_form(1000);
  const ex f = policy.reduce(GiNaC::pow(a * sin(q) + b, 2));
  const std::vector<ex> d = differentiate(policy.program({f}), {{q, 1}}, policy);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_TRUE((d[0] - (2 * (a * sin(q) + b) * a * cos(q))).expand().is_zero());
  EXPECT_TRUE(policy.program(d).temps.empty());
}

}  // namespace
}  // namespace dhgen
