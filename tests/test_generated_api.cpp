// The emitted C++ as a user includes it: Eigen wrappers, the Params struct, the C table.
#include <gtest/gtest.h>

#include "kernels/numeric_reference.hpp"
#include "planar2r/planar2r.hpp"
#include "puma560/puma560.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

namespace p2r = generated::planar2r;

TEST(GeneratedApi, ParamsDefaultToTheModelFile) {
  const p2r::Params defaults;
  EXPECT_EQ(defaults.l1, 0.25);
  EXPECT_EQ(defaults.m2, 1.0);
  const dhgen_kernel_table* table = dhgen_planar2r_kernels();
  ASSERT_EQ(table->param_count, 4);
  EXPECT_STREQ(table->param_names[0], "l1");
  EXPECT_EQ(table->param_defaults[0], 0.25);
}

// A design study: change link lengths and masses without regenerating.
TEST(GeneratedApi, NamedParametersVaryTheKernels) {
  const Model model = load_model(test::robot_path("planar2r"));
  p2r::Params params;
  params.l1 = 0.4;
  params.l2 = 0.15;
  params.m1 = 2.5;
  params.m2 = 0.7;
  const NumericReference reference(model, {params.l1, params.l2, params.m1, params.m2});
  test::RandomStates rs(3);
  for (int s = 0; s < 50; ++s) {
    const Eigen::Vector2d q = rs.vector(2), qd = rs.vector(2), qdd = rs.vector(2);
    EXPECT_MATRIX_NEAR(p2r::mass_matrix(q, params), reference.M(q), 1e-12);
    EXPECT_MATRIX_NEAR(p2r::inverse_dynamics(q, qd, qdd, params), reference.tau(q, qd, qdd), 1e-12);
    EXPECT_MATRIX_NEAR(p2r::fk(q, params).head<3>(), reference.position(q), 1e-12);
  }
}

TEST(GeneratedApi, FixedSizeTypesAndRawEntryPointsAgree) {
  const Eigen::Matrix<double, 6, 1> q = Eigen::Matrix<double, 6, 1>::LinSpaced(0.1, 0.6);
  const Eigen::Matrix<double, 6, 6> M = generated::puma560::mass_matrix(q);
  double raw[36];
  dhgen_puma560_kernels()->mass_matrix(q.data(), nullptr, nullptr, nullptr, raw);
  const Eigen::Matrix<double, 6, 6> from_table = Eigen::Map<const Eigen::Matrix<double, 6, 6>>(raw);
  EXPECT_EQ(M, from_table);
  EXPECT_STREQ(dhgen_puma560_kernels()->robot, "puma560");
  EXPECT_EQ(dhgen_puma560_kernels()->dof, 6);
}

}  // namespace
}  // namespace dhgen
