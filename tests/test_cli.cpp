// The `dhgen` program as a user runs it: exit codes, JSON keys, messages.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "kernels.hpp"
#include "support.hpp"

namespace {

struct Outcome {
  int status;
  std::string out;  // stdout and stderr
};

/// Runs dhgen with `args` (a fixed string from this file), capturing stdout and, unless
/// `quiet_stderr`, stderr too.
Outcome dhgen(const std::string& args, bool quiet_stderr = false) {
  const std::string command = std::string(DHGEN_BINARY) + " " + args + (quiet_stderr ? " 2>/dev/null" : " 2>&1");
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// An empty folder of this test process's own.
std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

nlohmann::json json_of(const std::string& args) {
  const Outcome r = dhgen(args, true);
  EXPECT_EQ(r.status, 0) << r.out;
  return nlohmann::json::parse(r.out);
}

TEST(Cli, GenerateJsonNamesEveryKernel) {
  const auto out_dir = fresh_dir("dhgen_test_cli");
  const nlohmann::json j = json_of("generate puma560 --json -o " + out_dir.string());
  EXPECT_EQ(j["robot"], "puma560");
  EXPECT_GT(j["seconds"].get<double>(), 0.0);
  EXPECT_EQ(j["kernels"].size(), dhgen::kernel_names().size());
  for (const std::string& name : dhgen::kernel_names()) {
    ASSERT_TRUE(j["kernels"].contains(name)) << name;
    for (const char* key : {"mul", "add", "calls"}) EXPECT_TRUE(j["kernels"][name].contains(key));
  }
  // The issue's operation budgets for the PUMA 560 (counts are exact, not timings).
  const auto flops = [&](const char* k) { return j["kernels"][k]["mul"].get<int>() + j["kernels"][k]["add"].get<int>(); };
  EXPECT_LE(flops("inverse_dynamics"), 450);
  EXPECT_LE(flops("mass_matrix"), 300);
  // What it wrote is what is committed.
  for (const char* ext : {".hpp", ".cpp"}) {
    std::ifstream a(out_dir / "puma560" / (std::string("puma560") + ext)),
        b(std::string(DHGEN_SOURCE_DIR) + "/generated/puma560/puma560" + ext);
    const std::string ta((std::istreambuf_iterator<char>(a)), {}), tb((std::istreambuf_iterator<char>(b)), {});
    EXPECT_FALSE(ta.empty());
    EXPECT_EQ(ta, tb) << ext;
  }
}

TEST(Cli, GenerateLatex) {
  const auto out_dir = fresh_dir("dhgen_test_cli_tex");
  const Outcome r = dhgen("generate planar2r --latex -o " + out_dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream tex(out_dir / "planar2r" / "planar2r.tex");
  const std::string text((std::istreambuf_iterator<char>(tex)), {});
  EXPECT_NE(text.find("\\begin{document}"), std::string::npos);
  EXPECT_NE(text.find("mass\\_matrix"), std::string::npos);
  EXPECT_NE(text.find("\\end{document}"), std::string::npos);
}

TEST(Cli, EvalJsonKeysAndBackendsAgree) {
  const std::string state = "puma560 --q 0.1,0.2,0.3,0.4,0.5,0.6 --qd 1,-1,0.5,0.2,0.1,-0.3 --qdd 0.3,0.2,0.1,0,-0.1,-0.2 --json";
  const nlohmann::json gen = json_of("eval " + state);
  const nlohmann::json num = json_of("eval " + state + " --backend numeric");
  const nlohmann::json kdl = json_of("eval " + state + " --backend kdl");
  for (const char* key : {"q", "qd", "qdd", "fk", "R", "J", "Jgeo", "Jdot", "M", "C", "g", "tau", "T", "V"})
    ASSERT_TRUE(gen.contains(key)) << key;
  EXPECT_EQ(gen["backend"], "generated");
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(gen["tau"][i].get<double>(), num["tau"][i].get<double>(), 1e-9);
    EXPECT_NEAR(gen["tau"][i].get<double>(), kdl["tau"][i].get<double>(), 1e-9);
    for (std::size_t j = 0; j < 6; ++j)
      EXPECT_NEAR(gen["M"][i][j].get<double>(), kdl["M"][i][j].get<double>(), 1e-9);
  }
  EXPECT_NEAR(gen["T"].get<double>(), num["T"].get<double>(), 1e-9);
}

// Matrices stay arrays of rows even for a one-joint arm (J is m x 1).
TEST(Cli, EvalJsonMatricesAreRowsForOneJoint) {
  const auto model = fresh_dir("dhgen_test_cli_one") / "one.yaml";
  std::ofstream(model) << "name: one\ngravity: [0, -9.81, 0]\ntask: [x, y]\nlinks:\n"
                          "  - {joint: revolute, a: 0.3, alpha: 0, d: 0, theta: 0, mass: 1,"
                          " com: [-0.15, 0, 0], inertia: [0, 0.0075, 0.0075]}\n";
  ::setenv("DHGEN_CACHE", (model.parent_path() / "cache").c_str(), 1);
  const nlohmann::json j = json_of("eval " + model.string() + " --q 0.5 --backend numeric --json");
  ::unsetenv("DHGEN_CACHE");
  ASSERT_TRUE(j["J"].is_array());
  ASSERT_EQ(j["J"].size(), 2u);
  EXPECT_TRUE(j["J"][0].is_array());
  EXPECT_NEAR(j["J"][0][0].get<double>(), -0.3 * std::sin(0.5), 1e-15);
  EXPECT_TRUE(j["M"][0].is_array());
  EXPECT_TRUE(j["g"].is_array());
  EXPECT_NEAR(j["g"][0].get<double>(), 9.81 * 0.15 * std::cos(0.5), 1e-12);
}

TEST(Cli, ErrorsGoToStderrWithNonZeroExit) {
  Outcome r = dhgen("eval nosuchrobot --q 0");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("no model file 'nosuchrobot'"), std::string::npos) << r.out;
  r = dhgen("eval planar2r --q 0.1");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("--q: expected 2 comma-separated values, got 1"), std::string::npos) << r.out;
  r = dhgen("eval planar2r --q 0.1,abc");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("'abc' is not a number"), std::string::npos) << r.out;
  const auto bad = fresh_dir("dhgen_test_cli_bad") / "dhgen_bad_model.yaml";
  std::ofstream(bad) << "name: bad\ngravity: [0, 0, -9.81]\nlinks:\n  - joint: revolute\n    a: 1\n    alpha: 0\n    d: 0\n    theta: 0\n    mass: -1\n    com: [0, 0, 0]\n    inertia: [0, 0, 0]\n";
  r = dhgen("generate " + bad.string() + " -o " + bad.parent_path().string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("dhgen_bad_model.yaml:9"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mass"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(bad.parent_path() / "bad"));
}

// A target that cannot be replaced leaves nothing half-written.
TEST(Cli, GenerateWritesAllFilesOrNone) {
  const auto dir = fresh_dir("dhgen_test_cli_blocked");
  std::filesystem::create_directories(dir / "planar2r" / "planar2r.cpp");
  const Outcome r = dhgen("generate planar2r -o " + dir.string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("planar2r.cpp: it exists and is not a regular file"), std::string::npos)
      << r.out;
  // Nothing else was written, not even a temporary.
  for (const auto& file : std::filesystem::directory_iterator(dir / "planar2r"))
    EXPECT_EQ(file.path().filename(), "planar2r.cpp");
}

}  // namespace

namespace {

TEST(Cli, CompareIsACheckWithATolerance) {
  const nlohmann::json j = json_of("compare planar2r --samples 20 --json");
  EXPECT_EQ(j["check"]["tolerance"].get<double>(), 1e-9);
  EXPECT_TRUE(j["check"]["passed"].get<bool>()) << j["check"].dump();
  for (const auto& [kernel, row] : j["kernels"].items())
    EXPECT_LE(row["error"]["numeric"].get<double>(), 1e-9) << kernel;
  // The generated and numeric kernels differ by rounding, which a tolerance below the
  // rounding level must catch: exit status 1 and the failed kernels on stderr.
  const Outcome strict = dhgen("compare planar2r --samples 20 --tolerance 1e-300");
  EXPECT_EQ(strict.status, 1) << strict.out;
  EXPECT_NE(strict.out.find("FAILED"), std::string::npos) << strict.out;
  EXPECT_NE(dhgen("compare planar2r --samples 2 --tolerance -1").status, 0);
}

// dhgen energy: the issue's JSON keys, for the thesis's first chord (docs/methods.md §7).
TEST(Cli, EnergyJson) {
  const nlohmann::json j =
      json_of("energy planar2r --from 0.175697,0.113754 --to 0,0.209307 --time 9 --branch elbow-down --json");
  for (const char* key : {"E_joint", "E", "kappa_r_mean", "omega_mean", "kappa_a_r_mean", "alpha_mean", "peak_power",
                          "peak_torque", "samples", "energy_balance_residual"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["samples"], 2000);
  EXPECT_NEAR(j["E"].get<double>(), j["E_joint"][0].get<double>() + j["E_joint"][1].get<double>(), 1e-12);
  EXPECT_NEAR(j["kappa_r_mean"].get<double>(), 0.615, 5e-4);
  EXPECT_LT(std::abs(j["energy_balance_residual"].get<double>()), 1e-6);
  const Outcome odd = dhgen("energy planar2r --from 0.3,0.1 --to 0.3,0.2 --time 1 --samples 11");
  EXPECT_EQ(odd.status, 1);
  EXPECT_NE(odd.out.find("must be even"), std::string::npos) << odd.out;
}

// dhgen place: the thesis's chord family as a placement sweep writes its files.
TEST(Cli, PlaceChordsWritesTheMap) {
  const auto dir = fresh_dir("dhgen_test_cli_place");
  const Outcome r = dhgen("place planar2r --time 9 --chords --radii 0.209307,0.267426,0.325544,0.383663,0.441781,0.4999 "
                          "--angles 1.5707963267948966 --branch elbow-down --json --no-figures --out " + dir.string(),
                          true);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["placements"], 6);
  EXPECT_EQ(j["failed"], 0);
  EXPECT_LT(j["cheapest"]["E"].get<double>(), j["dearest"]["E"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(dir / "placements.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "placement.json"));
}

}  // namespace
