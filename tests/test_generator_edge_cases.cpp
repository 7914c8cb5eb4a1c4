// The generator on model files unlike the bundled ones: fixed rows before the first joint
// and between joints, a prismatic first joint, twists and offsets that are not quarter
// turns, named parameters inside angles (and inside sin and cos there: `alpha: cos(tilt)`),
// full inertia tensors, both conventions. Each is compiled on demand (one compile per model)
// and held against the numeric reference.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "backends.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

const char* const kRows = R"(
parameters: {reach: 0.31, tilt: 0.2, m3: 1.7}
links:
  - {joint: fixed, a: 0.05, alpha: 0.3, d: 0.1, theta: 0.25, mass: 0.8, com: [0.01, 0.02, 0.03],
     inertia: [0.01, 0.012, 0.015, 0.001, 0.0005, -0.0007]}
  - {joint: prismatic, a: 0.1, alpha: -pi/2, d: 0.2, theta: pi/6, mass: 2.0, com: [0.0, 0.1, -0.05],
     inertia: [0.02, 0.03, 0.025, 0.002, -0.001, 0.0015]}
  - {joint: revolute, a: reach, alpha: tilt, d: 0.05, theta: 0.3, mass: 1.5, com: [-0.1, 0.01, 0.02],
     inertia: [0.004, 0.02, 0.021, 0.0003, 0.0002, 0.0001]}
  - {joint: fixed, a: 0.02, alpha: pi/2, d: 0.03, theta: -pi/2, mass: 0.3, com: [0.0, 0.0, 0.01],
     inertia: [0.001, 0.001, 0.0015]}
  - {joint: revolute, a: 0.2, alpha: 0, d: 0, theta: pi, mass: m3, com: [-0.1, 0, 0],
     inertia: [0.001, 0.006, 0.006, 0, 0, 0.0002]}
  - {joint: revolute, a: 0.0, alpha: sqrt(2)/2, d: 0.12, theta: sin(tilt)/2, mass: 0.4,
     com: [0, 0.02, 0.04], inertia: [0.0011, 0.0012, 0.0009]}
  - {joint: fixed, a: 0.0, alpha: cos(tilt), d: 0.08, theta: 0, mass: 0, com: [0, 0, 0],
     inertia: [0, 0, 0]}
)";

class EdgeCases : public ::testing::TestWithParam<std::string> {};

TEST_P(EdgeCases, GeneratedMatchesNumericReference) {
  namespace fs = std::filesystem;
  // Its own folder per process: suites running side by side must not remove each other's cache.
  const fs::path dir =
      fs::temp_directory_path() / ("dhgen_edge_" + GetParam() + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ::setenv("DHGEN_CACHE", (dir / "cache").c_str(), 1);
  const std::string text = "name: edge_" + GetParam() + "\nconvention: " + GetParam() +
                           "\ngravity: [0.5, -3.0, -9.0]\ntask: [x, z]\n" + kRows;
  const Model model = load_model_text(text, (dir / "edge.yaml").string());
  const auto generated = make_kernels(model, "generated");
  const auto numeric = make_kernels(model, "numeric");
  ASSERT_EQ(generated->dof(), 4);
  ASSERT_EQ(generated->frame_count(), 7);
  test::RandomStates rs(17);
  for (int s = 0; s < 100; ++s) {
    const Eigen::VectorXd q = rs.vector(4), qd = rs.vector(4, 2.0), qdd = rs.vector(4, 5.0);
    SCOPED_TRACE("state " + std::to_string(s));
    Eigen::VectorXd fg(12 * 7), fn(12 * 7);
    generated->frames(q.data(), fg.data());
    numeric->frames(q.data(), fn.data());
    EXPECT_MATRIX_NEAR(fg, fn, 1e-10);
    EXPECT_MATRIX_NEAR(generated->J(q), numeric->J(q), 1e-10);
    EXPECT_MATRIX_NEAR(generated->Jgeo(q), numeric->Jgeo(q), 1e-10);
    EXPECT_MATRIX_NEAR(generated->Jdot(q, qd), numeric->Jdot(q, qd), 1e-10);
    EXPECT_MATRIX_NEAR(generated->M(q), numeric->M(q), 1e-10);
    EXPECT_MATRIX_NEAR(generated->C(q, qd), numeric->C(q, qd), 1e-10);
    EXPECT_MATRIX_NEAR(generated->g(q), numeric->g(q), 1e-10);
    EXPECT_MATRIX_NEAR(generated->tau(q, qd, qdd), numeric->tau(q, qd, qdd), 1e-10);
    EXPECT_NEAR(generated->T(q, qd), numeric->T(q, qd), 1e-10 * (1 + std::abs(numeric->T(q, qd))));
    EXPECT_NEAR(generated->V(q), numeric->V(q), 1e-10 * (1 + std::abs(numeric->V(q))));
    if (HasFailure()) break;
  }
  ::unsetenv("DHGEN_CACHE");
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Conventions, EdgeCases, ::testing::Values("standard", "modified"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace dhgen
