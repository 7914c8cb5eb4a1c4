// The kernel table (templates/abi/kernel_abi.h) and the Kernels interface made from it: every row
// reachable through Kernels::call with the size the table gives, equal to the named kernel;
// the Eigen wrappers reject arguments of the wrong size.
#include <gtest/gtest.h>

#include "backends.hpp"
#include "kernels.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

TEST(KernelTable, NamesAreTheTablesInOrder) {
  ASSERT_EQ(kernel_table().size(), 19u);
  EXPECT_EQ(kernel_names()[11], "friction");
  EXPECT_EQ(kernel_names()[14], "inverse_dynamics_derivatives");
  EXPECT_EQ(kernel_names()[16], "regressor_base");
  EXPECT_EQ(kernel_names().back(), "manipulability_gradient");
  EXPECT_EQ(kernel_table()[17].size(7, 6, 7), 6 * 49);  // jacobian_hessian: m x n^2
  EXPECT_EQ(kernel_table()[18].size(7, 6, 7), 7);       // manipulability_gradient: n
  EXPECT_EQ(kernel_names().front(), "fk");
  EXPECT_EQ(kernel_names()[5], "mass_matrix");
  EXPECT_EQ(kernel_table()[5].size(6, 3, 6), 36);   // n x n
  EXPECT_EQ(kernel_table()[1].size(6, 3, 7), 84);   // frames: 12 L
  EXPECT_EQ(kernel_table()[2].size(6, 3, 6), 18);   // jacobian: m x n
  EXPECT_EQ(kernel_table()[8].inputs, 3);           // inverse_dynamics takes q, qd, qdd
  EXPECT_EQ(kernel_table()[14].size(6, 3, 6), 72);  // inverse_dynamics_derivatives: n x 2n
}

TEST(KernelTable, CallReachesEveryKernelWithTheTablesSize) {
  const Model model = load_model(test::robot_path("puma560"));
  const auto k = make_kernels(model, "numeric");
  const int n = k->dof(), m = k->task_rows(), L = k->frame_count();
  test::RandomStates random;
  const Eigen::VectorXd q = random.vector(n), qd = random.vector(n), qdd = random.vector(n);
  for (std::size_t i = 0; i < kernel_table().size(); ++i) {
    const int size = kernel_table()[i].size(n, m, L, static_cast<int>(k->base_columns().size()));
    // One entry past the table's size stays untouched: the size is the kernel's own.
    std::vector<double> out(size + 1, -7.25);
    k->call(i, q.data(), qd.data(), qdd.data(), out.data());
    EXPECT_EQ(out[size], -7.25) << kernel_table()[i].name;
  }
  std::vector<double> M(n * n);
  k->call(5, q.data(), nullptr, nullptr, M.data());
  EXPECT_MATRIX_NEAR(Eigen::Map<Eigen::MatrixXd>(M.data(), n, n), k->M(q), 0.0);
  std::vector<double> tau(n);
  k->call(8, q.data(), qd.data(), qdd.data(), tau.data());
  EXPECT_MATRIX_NEAR(Eigen::Map<Eigen::VectorXd>(tau.data(), n), k->tau(q, qd, qdd), 0.0);
  EXPECT_THROW(k->call(kernel_table().size(), q.data(), qd.data(), qdd.data(), M.data()),
               std::out_of_range);
}

TEST(KernelWrappers, RejectArgumentsOfTheWrongSize) {
  const Model model = load_model(test::robot_path("puma560"));
  const auto k = make_kernels(model, "numeric");
  const Eigen::VectorXd q6 = Eigen::VectorXd::Zero(6), q5 = Eigen::VectorXd::Zero(5);
  try {
    k->M(q5);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "M: q has 5 entries, expected 6");
  }
  EXPECT_THROW(k->tau(q6, q6, q5), std::invalid_argument);
  EXPECT_THROW(k->C(q6, q5), std::invalid_argument);
  EXPECT_THROW(k->position(Eigen::VectorXd::Zero(7)), std::invalid_argument);
  EXPECT_NO_THROW(k->tau(q6, q6, q6));
}

}  // namespace
}  // namespace dhgen
