// check_comparison: what `dhgen compare --tolerance` counts as a failure.
#include <gtest/gtest.h>

#include "analysis/compare.hpp"

namespace dhgen {
namespace {

Comparison passing() {
  Comparison c;
  c.robot = "arm";
  c.backends = {"generated", "numeric"};
  c.kernels.push_back({"mass_matrix", {{"numeric", 1e-15}}, {}});
  c.symmetry_error = 0;
  c.min_mass_eigenvalue = 0.1;
  c.skew_error = 1e-8;
  c.lagrange_error = 1e-15;
  return c;
}

TEST(CompareCheck, EachKindOfFailureIsNamed) {
  EXPECT_TRUE(check_comparison(passing()).empty());

  Comparison kernel = passing();
  kernel.kernels[0].error["numeric"] = 2e-9;
  ASSERT_EQ(check_comparison(kernel).size(), 1u);
  EXPECT_NE(check_comparison(kernel)[0].find("mass_matrix vs numeric"), std::string::npos);
  EXPECT_TRUE(check_comparison(kernel, 1e-8).empty());

  Comparison indefinite = passing();
  indefinite.min_mass_eigenvalue = -1e-3;
  ASSERT_EQ(check_comparison(indefinite).size(), 1u);
  EXPECT_NE(check_comparison(indefinite)[0].find("positive definite"), std::string::npos);

  Comparison skew = passing();
  skew.skew_error = 1e-3;  // the skew check has its own, finite-difference bound
  EXPECT_EQ(check_comparison(skew, 1.0).size(), 1u);

  Comparison nan = passing();
  nan.lagrange_error = std::nan("");
  EXPECT_EQ(check_comparison(nan).size(), 1u);
}

}  // namespace
}  // namespace dhgen
