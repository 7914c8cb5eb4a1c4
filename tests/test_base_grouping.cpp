// The base parameters written exactly by the grouping rules (docs/methods.md §8) against the
// numeric QR map (found independently, on the regressor alone), against the torques of the
// numeric reference, and against groupings derived by hand from the DH values.
#include <gtest/gtest.h>

#include "base_grouping.hpp"
#include "derive.hpp"
#include "kernels/numeric_reference.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using GiNaC::ex;

class Grouping : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model = load_model(test::robot_path(GetParam()));
    chain = build_chain(model);
    grouping = base_grouping(chain);
  }
  Model model;
  Chain chain;
  BaseGrouping grouping;
};

// The exact map (rules, then the rank test's choice) and the QR's least-squares map agree to
// 1e-10 in every coefficient, on the same columns; on the bundled arms the rules reach every
// base parameter (no numeric part).
TEST_P(Grouping, ExactMapIsTheNumericOne) {
  const BaseParameters numeric = chain_base_parameters(chain);
  ASSERT_TRUE(grouping.rules_apply);
  EXPECT_EQ(grouping.base.columns, numeric.columns);
  ASSERT_EQ(grouping.base.map.rows(), numeric.map.rows());
  ASSERT_EQ(grouping.base.map.cols(), numeric.map.cols());
  EXPECT_LE((grouping.base.map - numeric.map).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_TRUE(grouping.numeric.isZero());
  EXPECT_GE(grouping.rules_count, grouping.base.count());
  for (int c : grouping.base.columns) EXPECT_EQ(grouping.removal[c], Removal::none);
  EXPECT_EQ(std::count(grouping.removal.begin(), grouping.removal.end(), Removal::none),
            grouping.base.count());
}

// Y_b pi_b = tau at random states to 1e-12 relative: Y_b from the numeric reference's own
// regressor (not the generator's), pi_b = K pi with the exact K, tau from its spatial RNE.
TEST_P(Grouping, BaseRegressorTimesExactBaseParametersIsTheTorque) {
  const NumericReference reference(model);
  const Eigen::VectorXd pi_b = grouping.base.map * reference.standard_parameters();
  const int n = reference.dof();
  test::RandomStates rs(21);
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    SCOPED_TRACE("state " + std::to_string(s));
    const Eigen::VectorXd tau = reference.tau(q, qd, qdd) - motor_torque(reference.model(), qd, qdd);
    EXPECT_MATRIX_NEAR(reference.Yb(q, qd, qdd) * pi_b, tau, 1e-12);
    if (HasFailure()) return;
  }
}

INSTANTIATE_TEST_SUITE_P(Bundled, Grouping, ::testing::ValuesIn(test::bundled_model_names()),
                         [](const auto& info) { return info.param; });

/// The base parameter led by the standard parameter `name`.
int row_of(const BaseGrouping& g, const std::string& name) {
  const std::vector<std::string> names =
      standard_parameter_names(static_cast<int>(g.removal.size()) / parameters_per_body);
  for (int i = 0; i < g.base.count(); ++i)
    if (names[g.base.columns[i]] == name) return i;
  ADD_FAILURE() << name << " leads no base parameter";
  return 0;
}

ex symbol(const BaseGrouping& g, const std::string& name) {
  for (const GiNaC::symbol& s : g.standard)
    if (s.get_name() == name) return s;
  ADD_FAILURE() << "no standard parameter " << name;
  return 0;
}

// PUMA 560 (docs/methods.md §8): Khalil & Bennis's rules leave 7 per revolute body, 42; body 1
// turns about a fixed axis along gravity, so of its 7 only Izz1 has an effect: 36, the
// published count (Gautier & Khalil 1990). The six of body 1 drop out exactly (zero columns).
// Groupings by hand: joint frame 3 sits at p = (a2, 0, d3) = (0.4318, 0, 0.15005) of joint
// frame 2 with R = 1, so body 3's shared part (M3' = m3 + ... + m6, (0, 0, mz3), diag(Iyy3',
// Iyy3', 0)) adds a2 M3' to mx2 and, in Izz, 2 d3 mz3 - 2 d3 mz3 + M3' a2^2 = 0.18645124 M3';
// joint frame 4 sits at (a3, d4, 0) = (0.0203, 0.4318, 0) of frame 3 with R z = y, so mx3 gains
// a3 M4' and my3 gains d4 M4' + mz4.
TEST(BaseGrouping, Puma560CountsAndHandDerivedGroupings) {
  const BaseGrouping g = base_grouping(build_chain(load_model(test::robot_path("puma560"))));
  EXPECT_EQ(g.rules_count, 42);
  EXPECT_EQ(g.base.count(), 36);
  EXPECT_EQ(removed_names(g, Removal::no_effect),
            (std::vector<std::string>{"mx1", "my1", "Ixx1", "Ixy1", "Ixz1", "Iyz1"}));
  EXPECT_TRUE(removed_names(g, Removal::numeric).empty());
  const auto s = [&](const std::string& name) { return symbol(g, name); };
  const ex M3 = s("m3") + s("m4") + s("m5") + s("m6"), M4 = s("m4") + s("m5") + s("m6");
  const GiNaC::numeric a2(4318, 10000), a3(203, 10000), d4(4318, 10000);
  const std::pair<std::string, ex> expected[] = {
      {"mx2", s("mx2") + a2 * M3},
      {"Izz2", s("Izz2") + a2 * a2 * M3},
      {"mx3", s("mx3") + a3 * M4},
      {"my3", s("my3") + d4 * M4 + s("mz4")},
      {"Izz6", s("Izz6")},
      {"Ixx6", s("Ixx6") - s("Iyy6")}};
  for (const auto& [name, sum] : expected)
    EXPECT_TRUE((g.exact[row_of(g, name)] - sum).expand().is_zero())
        << name << ": " << g.exact[row_of(g, name)];
  EXPECT_EQ(g.sums[row_of(g, "mx2")], "mx2 + 0.4318 (m3 + m4 + m5 + m6)");
  EXPECT_EQ(g.sums[row_of(g, "Izz2")], "Izz2 + 0.18645124 (m3 + m4 + m5 + m6)");
  EXPECT_EQ(g.sums[row_of(g, "my3")], "my3 + 0.4318 (m4 + m5 + m6) + mz4");
  EXPECT_EQ(g.sums[row_of(g, "Ixx6")], "Ixx6 - Iyy6");
}

// The planar 2R in its vertical plane: 7 per body by the rules, of which Ixx, Ixy, Ixz and Iyz
// of both bodies have no effect (the axes stay parallel); 3 per link are left, 6 (Khalil &
// Dombre 2002, ch. 10). The link length l1 is a named parameter in the DH row's a, and stays a
// symbol: mx1 + l1 m2 and Izz1 + l1^2 m2.
TEST(BaseGrouping, Planar2rKeepsItsNamedLinkLength) {
  const Chain chain = build_chain(load_model(test::robot_path("planar2r")));
  const BaseGrouping g = base_grouping(chain);
  EXPECT_EQ(g.rules_count, 14);
  EXPECT_EQ(g.base.count(), 6);
  EXPECT_EQ(removed_names(g, Removal::no_effect),
            (std::vector<std::string>{"Ixx1", "Ixy1", "Ixz1", "Iyz1", "Ixx2", "Ixy2", "Ixz2",
                                      "Iyz2"}));
  const ex l1 = chain.in.params.at(0);
  ASSERT_EQ(chain.in.params[0].get_name(), "l1");
  EXPECT_TRUE((g.exact[row_of(g, "mx1")] - symbol(g, "mx1") - l1 * symbol(g, "m2")).expand().is_zero());
  EXPECT_TRUE(
      (g.exact[row_of(g, "Izz1")] - symbol(g, "Izz1") - l1 * l1 * symbol(g, "m2")).expand().is_zero());
  EXPECT_EQ(g.sums[row_of(g, "mx1")], "mx1 + l1 m2");
  EXPECT_EQ(g.sums[row_of(g, "Izz1")], "Izz1 + l1^2 m2");
}

// A named parameter in a DH offset d: the exact map, with the parameter set to another value,
// is the QR's map of the model whose file gives that value.
std::string two_joint_arm(double h) {
  return "name: offset_arm\nconvention: standard\ngravity: [0, 0, -9.81]\n"
         "parameters:\n  h: " + std::to_string(h) + "\n  L: 0.4\n"
         "links:\n"
         "  - {joint: revolute, a: 0, alpha: pi/2, d: 0.3, theta: 0, mass: 2, "
         "com: [0, 0.1, 0], inertia: [0.1, 0.2, 0.3]}\n"
         "  - {joint: revolute, a: L, alpha: 0, d: h, theta: 0, mass: 1.5, "
         "com: [-0.2, 0.01, 0.05], inertia: [0.01, 0.02, 0.03]}\n"
         "  - {joint: revolute, a: 0.1, alpha: 0, d: 0, theta: 0, mass: 0.5, "
         "com: [-0.05, 0, 0.02], inertia: [0.001, 0.002, 0.003]}\n";
}

TEST(BaseGrouping, NamedDhOffsetStaysASymbol) {
  const Chain chain = build_chain(load_model_text(two_joint_arm(0.15), "offset_arm.yaml"));
  const BaseGrouping g = base_grouping(chain);
  ASSERT_TRUE(g.rules_apply);
  // Joint frame 3 at (L, 0, 0) of frame 2 (R = 1): Izz2 gains L^2 m3 as the PUMA's does.
  const GiNaC::symbol L = chain.in.params.at(1);
  EXPECT_EQ(L.get_name(), "L");
  EXPECT_EQ(g.sums[row_of(g, "Izz2")], "Izz2 + L^2 m3");
  // Body 2's shared part (m2 + m3, (0, 0, mz2 + mz3), diag(Iyy2 + Iyy3 + L^2 m3, ...)) seen
  // from joint frame 1 (R = Rot_x(pi/2), p = (0, -h, 0)) adds to Izz1 its Iyy, 2 h mz and h^2 m.
  const GiNaC::symbol h = chain.in.params.at(0);
  const auto s = [&](const std::string& name) { return symbol(g, name); };
  const ex Izz1 = s("Izz1") + s("Iyy2") + s("Iyy3") + L * L * s("m3") +
                  2 * h * (s("mz2") + s("mz3")) + h * h * (s("m2") + s("m3"));
  EXPECT_TRUE((g.exact[row_of(g, "Izz1")] - Izz1).expand().is_zero()) << g.exact[0];
  EXPECT_EQ(g.sums[row_of(g, "Izz1")],
            "Izz1 + h^2 m2 + 2 h (mz2 + mz3) + Iyy2 + (L^2 + h^2) m3 + Iyy3");
  // At h = 0.35 and L = 0.4 the exact map is the QR's of that model.
  const Chain other = build_chain(load_model_text(two_joint_arm(0.35), "offset_arm.yaml"));
  const BaseParameters numeric = chain_base_parameters(other);
  ASSERT_EQ(numeric.columns, g.base.columns);
  const GiNaC::exmap at = {{chain.in.params[0], GiNaC::numeric(35, 100)},
                           {chain.in.params[1], GiNaC::numeric(4, 10)}};
  for (int i = 0; i < g.base.count(); ++i)
    for (int j = 0; j < numeric.map.cols(); ++j) {
      const ex c = g.exact[i].expand().coeff(g.standard[j], 1).subs(at).evalf();
      EXPECT_NEAR(GiNaC::ex_to<GiNaC::numeric>(c).to_double(), numeric.map(i, j), 1e-10)
          << g.sums[i] << " at " << g.standard[j];
    }
}

// A SCARA (R R P R, axes vertical, along gravity), where the rules do not reach every
// dependency: the prismatic body 3 does not turn relative to body 2, so its mx3 and my3 act as
// body 2's do (Khalil & Dombre 2002's further rules for a prismatic joint parallel to the
// revolute ones), which only the QR finds; its part of the map is numeric, the rest exact, and
// the map still gives the torques.
TEST(BaseGrouping, ScaraNeedsTheNumericFallback) {
  const std::string text =
      "name: scara\nconvention: standard\ngravity: [0, 0, -9.81]\nlinks:\n"
      "  - {joint: revolute, a: 0.35, alpha: 0, d: 0.4, theta: 0, mass: 5, "
      "com: [-0.15, 0.01, 0.02], inertia: [0.05, 0.06, 0.07]}\n"
      "  - {joint: revolute, a: 0.3, alpha: 0, d: 0, theta: 0, mass: 3, "
      "com: [-0.12, 0.02, 0.01], inertia: [0.03, 0.04, 0.05]}\n"
      "  - {joint: prismatic, a: 0, alpha: 0, d: 0.1, theta: 0, mass: 1, "
      "com: [0.01, 0.02, -0.05], inertia: [0.004, 0.005, 0.006]}\n"
      "  - {joint: revolute, a: 0, alpha: 0, d: 0, theta: 0, mass: 0.5, "
      "com: [0.01, 0.005, 0.02], inertia: [0.001, 0.002, 0.003]}\n";
  const Model model = load_model_text(text, "scara.yaml");
  const Chain chain = build_chain(model);
  const BaseGrouping g = base_grouping(chain);
  ASSERT_TRUE(g.rules_apply);
  EXPECT_EQ(g.base.count(), 8);
  EXPECT_EQ(removed_names(g, Removal::numeric), (std::vector<std::string>{"mx3", "my3"}));
  EXPECT_FALSE(g.numeric.isZero());
  // pi_b = mx2 + mx3: a unit coefficient the QR finds (to its rounding).
  EXPECT_NEAR(g.numeric(row_of(g, "mx2"), 20 + 1), 1, 1e-10);
  EXPECT_EQ(g.sums[row_of(g, "mx2")], "mx2 + [QR: mx3]");
  EXPECT_LE((g.base.map - chain_base_parameters(chain).map).cwiseAbs().maxCoeff(), 1e-10);
  const NumericReference reference(model);
  const Eigen::VectorXd pi_b = g.base.map * reference.standard_parameters();
  test::RandomStates rs(22);
  for (int s = 0; s < 50; ++s) {
    const Eigen::VectorXd q = rs.vector(4), qd = rs.vector(4, 2.0), qdd = rs.vector(4, 5.0);
    EXPECT_MATRIX_NEAR(reference.Yb(q, qd, qdd) * pi_b, reference.tau(q, qd, qdd), 1e-12);
  }
}

// Exact numbers as decimals where they have one, otherwise as p/q; shared coefficients
// factored out, symbolic coefficients in parentheses where they are sums.
TEST(BaseGrouping, WrittenSums) {
  const std::vector<GiNaC::symbol> standard = {GiNaC::symbol("m1"), GiNaC::symbol("mx1"),
                                               GiNaC::symbol("m2"), GiNaC::symbol("m3")};
  const GiNaC::symbol l("l"), m2("m2");  // a named parameter named like a standard one
  const auto& [m1, mx1, s2, m3] = std::tie(standard[0], standard[1], standard[2], standard[3]);
  EXPECT_EQ(written_sum(mx1 + GiNaC::numeric(1, 4) * (s2 + m3), standard, {}),
            "mx1 + 0.25 (m2 + m3)");
  EXPECT_EQ(written_sum(mx1 - GiNaC::numeric(1, 3) * s2, standard, {}), "mx1 - 1/3 m2");
  EXPECT_EQ(written_sum(mx1 + GiNaC::numeric(1, 1024) * s2, standard, {}), "mx1 + 0.0009765625 m2");
  EXPECT_EQ(written_sum(mx1 + (l + GiNaC::numeric(1, 10)) * s2 - m3, standard, {l}),
            "mx1 + (l + 0.1) m2 - m3");
  EXPECT_EQ(written_sum(m1 + 2 * l * l * m3 + mx1 * m2, standard, {l, m2}),
            "m1 + params.m2 mx1 + 2 l^2 m3");
  EXPECT_EQ(written_sum(-m1 + GiNaC::sqrt(ex(2)) * s2, standard, {}), "-m1 + sqrt(2) m2");
}

}  // namespace
}  // namespace dhgen
