// What `dhgen generate` writes, used as a user uses it: the raw entry points with a null
// parameter pointer (the model file's values), and the sources compiled with nothing but Eigen
// on the include path (the C table's header is inside every generated header).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "planar2r/planar2r.hpp"
#include "support.hpp"
#include "system/process.hpp"

namespace dhgen {
namespace {

namespace fs = std::filesystem;
namespace p2r = generated::planar2r;

// planar2r has named parameters (l1, l2, m1, m2): every raw kernel must read the file's values
// through a null p, and they are the thin rods of docs/methods.md §2.
TEST(GeneratedStandalone, NullParameterPointerMeansTheFileDefaults) {
  test::RandomStates rs(21);
  const auto defaults = p2r::to_array(p2r::Params{});
  const dhgen_kernel_table* table = dhgen_planar2r_kernels();
  for (int s = 0; s < 20; ++s) {
    const Eigen::Vector2d q = rs.vector(2), qd = rs.vector(2), qdd = rs.vector(2);
    const test::Planar2RClosedForm exact = test::planar2r_closed_form(q, qd);
    Eigen::Matrix2d M, C, J;
    Eigen::Vector2d g, tau;
    p2r::mass_matrix(q.data(), nullptr, M.data());  // the README's call
    p2r::coriolis(q.data(), qd.data(), nullptr, C.data());
    p2r::gravity(q.data(), nullptr, g.data());
    p2r::inverse_dynamics(q.data(), qd.data(), qdd.data(), nullptr, tau.data());
    p2r::jacobian(q.data(), nullptr, J.data());
    EXPECT_MATRIX_NEAR(M, exact.M, 1e-12);
    EXPECT_MATRIX_NEAR(C, exact.C, 1e-12);
    EXPECT_MATRIX_NEAR(g, exact.g, 1e-12);
    EXPECT_MATRIX_NEAR(J, exact.J, 1e-12);
    EXPECT_MATRIX_NEAR(tau, exact.M * qdd + exact.Cqd + exact.g, 1e-12);

    // Every kernel of the C table, with null and with explicit defaults, bit for bit.
#define DHGEN_TABLE_FIELD(name, ...) table->name,
    const dhgen_kernel_fn kernels[] = {DHGEN_KERNELS(DHGEN_TABLE_FIELD)};
#undef DHGEN_TABLE_FIELD
    for (dhgen_kernel_fn kernel : kernels) {
      double with_null[64] = {}, with_defaults[64] = {};
      kernel(q.data(), qd.data(), qdd.data(), nullptr, with_null);
      kernel(q.data(), qd.data(), qdd.data(), defaults.data(), with_defaults);
      for (int i = 0; i < 64; ++i) ASSERT_EQ(with_null[i], with_defaults[i]);
    }
  }
}

/// A fresh directory under the system's temporary folder, removed by the test.
fs::path temp_dir(const std::string& prefix) {
  std::string name = (fs::temp_directory_path() / (prefix + "XXXXXX")).string();
  if (!::mkdtemp(name.data())) throw std::runtime_error("mkdtemp failed");
  return name;
}

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `dhgen generate` into an empty folder, then a user's program compiled with only Eigen and
// that folder on the include path; it prints M and g at one state with the file's parameters
// (raw entry points with p = nullptr, and the Eigen wrappers).
TEST(GeneratedStandalone, GenerateOutputCompilesWithOnlyEigen) {
  const fs::path dir = temp_dir("dhgen-standalone-");
  const ProcessResult generated =
      run_process({DHGEN_BINARY, "generate", test::robot_path("planar2r"), "-o",
                   (dir / "out").string(), "--quiet"});
  ASSERT_TRUE(generated.ok());
  EXPECT_FALSE(fs::exists(dir / "out" / "planar2r" / "kernel_abi.h"));  // not needed
  std::ofstream(dir / "main.cpp") << R"(#include <cstdio>
#include "planar2r/planar2r.hpp"
namespace robot = dhgen::generated::planar2r;
int main() {
  Eigen::Matrix<double, robot::dof, 1> q(0.3, 1.1);
  double M[4], g[2];
  robot::mass_matrix(q.data(), nullptr, M);
  robot::gravity(q.data(), nullptr, g);
  const Eigen::Matrix2d M2 = robot::mass_matrix(q);
  std::printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", M[0], M[1], M[2], M[3], g[0], g[1],
              (M2 - Eigen::Map<Eigen::Matrix2d>(M)).norm());
  return dhgen_planar2r_kernels()->dof == 2 ? 0 : 1;
}
)";
  const char* cxx = std::getenv("CXX");
  const auto compiler = find_on_path(cxx && *cxx ? cxx : "c++");
  ASSERT_TRUE(compiler) << "no C++ compiler";
  ProcessOptions options;
  options.log = dir / "compile.log";
  options.timeout_seconds = 300;
  const ProcessResult compiled = run_process(
      {compiler->string(), "-std=c++17", "-O1", "-I/usr/include/eigen3",
       "-I" + (dir / "out").string(), (dir / "main.cpp").string(),
       (dir / "out" / "planar2r" / "planar2r.cpp").string(), "-o", (dir / "a.out").string()},
      options);
  ASSERT_TRUE(compiled.ok()) << read(dir / "compile.log");
  options.log = dir / "run.log";
  ASSERT_TRUE(run_process({(dir / "a.out").string()}, options).ok());
  std::istringstream out(read(dir / "run.log"));
  Eigen::Matrix2d M;
  Eigen::Vector2d g;
  double wrapper_difference = 1;
  out >> M(0, 0) >> M(1, 0) >> M(0, 1) >> M(1, 1) >> g(0) >> g(1) >> wrapper_difference;
  ASSERT_TRUE(out) << read(dir / "run.log");
  const test::Planar2RClosedForm exact =
      test::planar2r_closed_form(Eigen::Vector2d(0.3, 1.1), Eigen::Vector2d::Zero());
  EXPECT_MATRIX_NEAR(M, exact.M, 1e-12);
  EXPECT_MATRIX_NEAR(g, exact.g, 1e-12);
  EXPECT_EQ(wrapper_difference, 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dhgen
