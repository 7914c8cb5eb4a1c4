// The Low items of issue #24 (docs/security.md), each as its reproduction: a path that is not
// UTF-8, temporaries left by a killed run, a run that fails after writing some of its files,
// the file system's root as the kernel cache, parameter values beyond the model file's bounds,
// a file that shadows a bundled robot's name, and non-finite inputs of forward dynamics.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "backends.hpp"
#include "kernels.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

namespace fs = std::filesystem;

/// An empty folder of this test process's own.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// The id of a process that has ended (and was reaped): no process runs under it.
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

constexpr const char* kSmallMap = "map planar2r --radii 0.1:0.4:4 --angles 4";

TEST(HostileCli, MapWritesAPathThatIsNotUtf8) {
  // #24 item 10: nlohmann's type_error 316 on the command line recorded in map.json, and
  // nothing written. The bad byte becomes U+FFFD in the JSON; the files are where asked.
  const fs::path base = fresh_dir("dhgen_hostile_utf8");
  const fs::path model = base / "arm\xff.yaml", out = base / "out\xfe";
  fs::copy_file(test::robot_path("planar2r"), model);
  const test::ProgramRun r = test::run_dhgen(
      "map '" + model.string() + "' --radii 0.1:0.4:4 --angles 4 --backend numeric --out '" +
      out.string() + "'");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto json = nlohmann::json::parse(test::read_text(out / "map.json"));
  const std::string command = json["command"];
  EXPECT_TRUE(contains(command, "arm\xef\xbf\xbd.yaml")) << command;  // U+FFFD
  EXPECT_TRUE(contains(command, "out\xef\xbf\xbd")) << command;
  EXPECT_TRUE(fs::is_regular_file(out / "map.csv"));
  fs::remove_all(base);
}

TEST(HostileCli, TemporariesOfKilledRunsAreRemoved) {
  // #24 item 11: `kill -9` during `map --out` left map.csv.tmp-PID-RAND for ever (and a
  // figure run's private folder). The next run in that folder removes those of processes
  // that are gone, and only those: a live process's, a folder and a file of another name stay.
  const fs::path dir = fresh_dir("dhgen_hostile_tmp");
  const std::string dead = "map.csv.tmp-" + std::to_string(dead_pid()) + "-123456";
  const std::string live = "map.csv.tmp-" + std::to_string(::getpid()) + "-42";
  const std::string other = "notes.tmp-" + std::to_string(dead_pid()) + "-x";
  for (const std::string& name : {dead, live, other}) test::write_text(dir / name, "partial");
  fs::create_directory(dir / ("fits.dat.tmp-" + std::to_string(dead_pid()) + "-1"));
  const std::string dead_folder = ".dhgen-figures-" + std::to_string(dead_pid()) + "-aB3xYz";
  const std::string live_folder = ".dhgen-figures-" + std::to_string(::getpid()) + "-aB3xYz";
  for (const std::string& name : {dead_folder, live_folder}) {
    fs::create_directory(dir / name);
    test::write_text(dir / name / "figures.gp", "# partial");
  }
  const test::ProgramRun r = test::run_dhgen(std::string(kSmallMap) + " --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_FALSE(fs::exists(dir / dead));
  EXPECT_TRUE(fs::exists(dir / live));
  EXPECT_TRUE(fs::exists(dir / other));
  EXPECT_FALSE(fs::exists(dir / dead_folder));
  // The folder named like a temporary file, and the live process's private folder.
  EXPECT_EQ(test::folders_in(dir).size(), 2u);
  EXPECT_TRUE(fs::exists(dir / live_folder / "figures.gp"));
  fs::remove_all(dir);
}

TEST(HostileCli, AFailedFigureSaysWhichFilesWereKept) {
  // #24 item 11: a run whose figures fail after its data files were written ended with exit 1
  // and no word of those files. It now names them.
  const fs::path dir = fresh_dir("dhgen_hostile_kept");
  fs::create_directories(dir / "heat_kappa_r.svg" / "occupied");  // a figure cannot go there
  const test::ProgramRun r = test::run_dhgen(std::string(kSmallMap) + " --out " + dir.string());
  EXPECT_NE(r.status, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "heat_kappa_r.svg")) << r.out;
  EXPECT_TRUE(contains(r.out, "kept in " + dir.string() + ": map.json, map.csv")) << r.out;
  for (const char* kept : {"map.csv", "map.json", "figures.gp"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / kept)) << kept;
    EXPECT_TRUE(contains(r.out, kept)) << kept;
  }
  fs::remove_all(dir);
}

TEST(HostileCli, TheRootIsNoKernelCache) {
  // #24 item 12: DHGEN_CACHE=/ was accepted when run as root. A model that is not bundled
  // needs the cache.
  for (const char* root : {"/", "//", "/tmp/.."}) {
    const test::ProgramRun r =
        test::run_dhgen("eval " + test::test_model_path("iiwa14") + " --q 0,0,0,0,0,0,0",
                        std::string("DHGEN_CACHE=") + root);
    EXPECT_NE(r.status, 0) << root;
    EXPECT_TRUE(contains(r.out, "it is the file system's root")) << r.out;
  }
}

TEST(HostileCli, ParameterValuesHaveTheFileBounds) {
  // #24 item 12: --param m2=1e308 printed inf and NaN with exit 0, while a model file's
  // constants are capped at 1e15.
  const test::ProgramRun huge = test::run_dhgen("eval planar2r --q 0.3,0.2 --param m2=1e308");
  EXPECT_NE(huge.status, 0) << huge.out;
  EXPECT_TRUE(contains(huge.out, "at most 1e15 in magnitude")) << huge.out;
  EXPECT_FALSE(contains(huge.out, "inf")) << huge.out;
  const test::ProgramRun big = test::run_dhgen("eval planar2r --q 0.3,0.2 --param m2=1e15");
  EXPECT_EQ(big.status, 0) << big.out;

  // The library's with_parameters (which the Python module uses too) refuses the same.
  const Model planar = load_model(test::robot_path("planar2r"));
  for (const double bad : {1e16, -2e15, 1e-310, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()})
    EXPECT_THROW(with_parameters(planar, {{"m2", bad}}), std::invalid_argument) << bad;
  EXPECT_EQ(with_parameters(planar, {{"m2", 0.0}}).parameters[3].value, 0.0);
  EXPECT_EQ(with_parameters(planar, {{"l2", 2.5e-308}}).parameters[1].value, 2.5e-308);
}

TEST(HostileCli, APlainNameIsTheBundledRobot) {
  // #24 item 12: a file named planar2r in the current folder silently replaced the bundled
  // robot. A plain name is the bundled robot; ./planar2r is the file (docs/guide.md).
  const fs::path dir = fresh_dir("dhgen_hostile_shadow");
  fs::copy_file(test::test_model_path("iiwa14"), dir / "planar2r");
  const std::string cd = "cd '" + dir.string() + "' &&";
  const test::ProgramRun bundled = test::run_dhgen("eval planar2r --q 0.3,0.2 --json", cd);
  ASSERT_EQ(bundled.status, 0) << bundled.out;
  EXPECT_TRUE(contains(bundled.out, "\"robot\": \"planar2r\"")) << bundled.out;
  const test::ProgramRun own =
      test::run_dhgen("eval ./planar2r --q 0,0,0,0,0,0,0 --backend numeric --json", cd);
  ASSERT_EQ(own.status, 0) << own.out;
  EXPECT_TRUE(contains(own.out, "\"robot\": \"iiwa14\"")) << own.out;
  fs::remove_all(dir);
}

TEST(HostileCli, NonFiniteInputIsNotASingularMassMatrix) {
  // #24 item 12: forward dynamics and M^-1 at a NaN q said "M(q) is singular".
  const Model planar = load_model(test::robot_path("planar2r"));
  const auto kernels = make_kernels(planar, "generated");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector2d finite(0.3, 0.2), bad_q(0.3, nan);
  const auto message = [](const auto& f) {
    try {
      f();
    } catch (const std::domain_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { kernels->M_inverse(bad_q); }), "M inverse: q[1] is not finite (nan)");
  EXPECT_EQ(message([&] { kernels->acceleration(finite, finite, Eigen::Vector2d(nan, 0)); }),
            "forward dynamics: tau[0] is not finite (nan)");
  // A massless arm at a finite q is still the singular case.
  const Model massless = with_parameters(planar, {{"m1", 0.0}, {"m2", 0.0}});
  const auto none = make_kernels(massless, "generated");
  EXPECT_TRUE(contains(message([&] { none->M_inverse(finite); }), "M(q) is singular"));
}

}  // namespace
}  // namespace dhgen
