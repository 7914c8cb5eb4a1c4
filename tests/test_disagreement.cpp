// The cross-backend check `dhgen eval` runs: two backends holding the same model agree, and
// a model that differs in one constant is reported by the quantity that differs.
#include <gtest/gtest.h>

#include "analysis/compare.hpp"
#include "backends.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

TEST(Disagreement, SameModelAgreesDifferentModelIsNamed) {
  const Model puma = load_model(test::robot_path("puma560"));
  const auto generated = make_kernels(puma, "generated");
  const auto numeric = make_kernels(puma, "numeric");
  const Eigen::VectorXd q = test::RandomStates(3).vector(6);
  EXPECT_EQ(disagreement(*generated, *numeric, q), "");

  // planar2r with l1 = 0.25 against l1 = 0.25 + 1e-6: fk moves by 1e-6 m.
  const Model planar = load_model(test::robot_path("planar2r"));
  const auto a = make_kernels(planar, "numeric");
  const auto b = make_kernels(planar, "numeric", {0.25 + 1e-6, 0.25, 1.0, 1.0});
  const Eigen::Vector2d q2(0.3, 1.2);
  const std::string text = disagreement(*a, *b, q2);
  EXPECT_EQ(text.rfind("fk: relative difference ", 0), 0u) << text;
  EXPECT_EQ(disagreement(*a, *b, q2, 1e-3), "");
}

}  // namespace
}  // namespace dhgen
