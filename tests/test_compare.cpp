// check_comparison: what `dhgen compare --tolerance` counts as a failure.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

#include "analysis/compare.hpp"
#include "model.hpp"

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

// A SCARA whose two axes are vertical (alpha1 = pi): its gravity torque is exactly zero on the
// generated backend and about 1e-16 on the others. That is agreement, not a relative error of
// 1 (issue #24); a real difference in another kernel is still caught.
TEST(CompareBackends, AQuantityThatIsZeroEverywhereIsNotAFailure) {
  std::string cache = (std::filesystem::temp_directory_path() / "dhgen-test-compare-XXXXXX").string();
  ASSERT_NE(::mkdtemp(cache.data()), nullptr);
  ::setenv("DHGEN_CACHE", cache.c_str(), 1);
  const Model scara = load_model_text(R"(name: scara_vertical
gravity: [0, 0, -9.81]
task: [x, y]
links:
  - {joint: revolute, a: 0.3, alpha: pi, d: 0, theta: 0, mass: 2, com: [-0.15, 0, 0], inertia: [0.01, 0.02, 0.02]}
  - {joint: revolute, a: 0.25, alpha: 0, d: 0, theta: 0, mass: 1, com: [-0.1, 0, 0], inertia: [0.005, 0.01, 0.01]}
)",
                                      "scara_vertical.yaml");
  const Comparison c = compare_backends(scara, 20);
  for (const KernelComparison& k : c.kernels) {
    if (k.kernel != "gravity") continue;
    for (const auto& [backend, error] : k.error) {
      EXPECT_LE(error, 1e-9) << backend;
    }
  }
  EXPECT_TRUE(check_comparison(c).empty()) << check_comparison(c).front();
  std::filesystem::remove_all(cache);
  ::unsetenv("DHGEN_CACHE");
}

}  // namespace
}  // namespace dhgen
