// Shared test helpers: bundled model paths, reproducible random states, matrix closeness.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "backends.hpp"
#include "model.hpp"

namespace dhgen::test {

/// Path of robots/<name>.yaml in the source tree.
std::string robot_path(const std::string& name);
/// Path of tests/models/<name>.yaml: arms that are not bundled (iiwa14, a redundant arm).
std::string test_model_path(const std::string& name);
/// Names of every model file under robots/, sorted.
std::vector<std::string> bundled_model_names();

/// The bytes of a file ("" when it cannot be read).
std::string read_text(const std::filesystem::path& path);
/// Replaces a file's contents with `text`.
void write_text(const std::filesystem::path& path, const std::string& text);
/// Names of the folders in `dir`, sorted (where a figure run's private folder would be left).
std::vector<std::string> folders_in(const std::filesystem::path& dir);

/// What running the dhgen program gave: its exit status (-1 if killed) and its output.
struct ProgramRun {
  int status;
  std::string out;
};
/// Runs `shell_prefix dhgen args 2>&1` through the shell (`shell_prefix` sets variables or
/// changes folder, e.g. "cd /tmp &&"; every part a fixed string of the test).
ProgramRun run_dhgen(const std::string& args, const std::string& shell_prefix = "");

/// Reproducible random joint vectors: uniform in [-range, range].
class RandomStates {
 public:
  explicit RandomStates(unsigned seed = 12345) : engine_(seed) {}
  Eigen::VectorXd vector(int n, double range = 3.14159);

 private:
  std::mt19937_64 engine_;
};

/// docs/methods.md §2: the planar 2R's closed form (a1 = a2 = 0.25 m, m1 = m2 = 1 kg, uniform
/// rods, g0 = 9.81), written out independently of every backend.
struct Planar2RClosedForm {
  Eigen::Matrix2d M, C, J;  // C in Christoffel form
  Eigen::Vector2d Cqd, g;
  double V;
};
Planar2RClosedForm planar2r_closed_form(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

/// docs/methods.md §2: det J of the thesis's PUMA, k (f s3 - l c3)(k c2 + f c23 + l s23).
double puma3_det_J(const Eigen::VectorXd& q);

/// Max-norm of (a - b) relative to the larger max-norm of the two; 0 when both are 0.
double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

/// A bundled robot, the test's parameter, on the generated and the numeric backend.
class GeneratedAndNumeric : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model = load_model(robot_path(GetParam()));
    generated = make_kernels(model, "generated");
    numeric = make_kernels(model, "numeric");
  }
  Model model;
  std::unique_ptr<Kernels> generated, numeric;
};

/// Distance of a and b in representable doubles (0: the same number; -0 and +0 are 0 apart).
std::int64_t ulps(double a, double b);

}  // namespace dhgen::test

/// Asserts relative_error(a, b) <= rtol, printing both matrices when it fails. An absolute
/// floor of 1e-14 covers quantities that are zero in exact arithmetic.
#define EXPECT_MATRIX_NEAR(a, b, rtol)                                                           \
  do {                                                                                           \
    const Eigen::MatrixXd dhgen_a_ = (a), dhgen_b_ = (b);                                        \
    ASSERT_EQ(dhgen_a_.rows(), dhgen_b_.rows());                                                 \
    ASSERT_EQ(dhgen_a_.cols(), dhgen_b_.cols());                                                 \
    const double dhgen_abs_ = (dhgen_a_ - dhgen_b_).cwiseAbs().maxCoeff();                       \
    EXPECT_TRUE(dhgen_abs_ <= 1e-14 ||                                                           \
                ::dhgen::test::relative_error(dhgen_a_, dhgen_b_) <= (rtol))                     \
        << #a " vs " #b ": relative error " << ::dhgen::test::relative_error(dhgen_a_, dhgen_b_) \
        << "\n" #a " =\n"                                                                        \
        << dhgen_a_ << "\n" #b " =\n"                                                            \
        << dhgen_b_;                                                                             \
  } while (0)
