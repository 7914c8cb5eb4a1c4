// The output layer (runtime/output/) and running programs (runtime/system/process.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "files.hpp"
#include "output/csv.hpp"
#include "output/figures.hpp"
#include "support.hpp"
#include "system/process.hpp"
#include "text.hpp"

namespace dhgen {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("dhgen_output_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Text, SignificantDigitsAsPrintfWithoutNegativeZero) {
  EXPECT_EQ(significant(-0.0), "0");
  EXPECT_EQ(significant(-1e-300 * 1e-300), "0");  // underflows to -0
  EXPECT_EQ(significant(0.1 + 0.2), "0.3");
  EXPECT_EQ(significant(123456789.0), "1.23457e+08");
  EXPECT_EQ(significant(-2.5e-7, 3), "-2.5e-07");
  EXPECT_EQ(significant(3.14159265358979, 4), "3.142");
  EXPECT_EQ(join_numbers(std::vector<double>{1, -0.0, 0.5}, "  "), "1  0  0.5");
  EXPECT_EQ(join({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(join({}), "");
  EXPECT_EQ(join({"x"}, " "), "x");
}

TEST(Csv, NumbersReadBackExactly) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int i = 0; i < 20000; ++i) {
    const double x = std::ldexp(mantissa(random), exponent(random));
    EXPECT_EQ(std::strtod(format_number(x).c_str(), nullptr), x) << format_number(x);
  }
  EXPECT_EQ(format_number(-0.0), "0");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(std::numeric_limits<double>::denorm_min()), "5e-324");
}

TEST(Csv, TableHasOneHeaderAndCompleteRows) {
  CsvTable t({"r", "ok", "name"});
  t.row().add(0.25).add(true).add(std::string("elbow-down"));
  t.row().add(1e-20).add(false).add(std::string("x"));
  EXPECT_EQ(t.text(), "r,ok,name\n0.25,1,elbow-down\n1e-20,0,x\n");
  const CsvData back = parse_csv(t.text());
  ASSERT_EQ(back.rows.size(), 2u);
  EXPECT_EQ(back.rows[1][back.index("r")], "1e-20");
  EXPECT_THROW(back.index("missing"), std::out_of_range);
  t.row().add(1.0);
  EXPECT_THROW(t.text(), std::logic_error);
  EXPECT_THROW(t.row(), std::logic_error);
  CsvTable u({"a"});
  u.row();
  EXPECT_THROW(u.add(std::string("a,b")), std::logic_error);
}

TEST(Files, WritesAllOrNothing) {
  const fs::path dir = scratch("files");
  write_files({{dir / "a.txt", "one"}, {dir / "sub" / "b.txt", "two"}});
  EXPECT_EQ(slurp(dir / "a.txt"), "one");
  EXPECT_EQ(slurp(dir / "sub" / "b.txt"), "two");
  // A folder where a file should go: nothing is replaced, no temporary is left.
  fs::create_directories(dir / "c.txt");
  EXPECT_THROW(write_files({{dir / "a.txt", "changed"}, {dir / "c.txt", "x"}}), std::runtime_error);
  EXPECT_EQ(slurp(dir / "a.txt"), "one");
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST(Files, NeverFollowsAPlantedSymlink) {
  const fs::path dir = scratch("symlink");
  write_file(dir / "victim", "precious");
  fs::create_symlink(dir / "victim", dir / "out.csv");
  EXPECT_THROW(write_file(dir / "out.csv", "attack"), std::runtime_error);
  EXPECT_EQ(slurp(dir / "victim"), "precious");
}

TEST(Process, FindsProgramsAndReportsExitStatus) {
  const auto sh = find_on_path("sh");
  ASSERT_TRUE(sh);
  EXPECT_FALSE(find_on_path("dhgen-no-such-program"));
  EXPECT_FALSE(find_on_path(""));
  EXPECT_TRUE(run_process({sh->string(), "-c", "exit 0"}).ok());
  const ProcessResult failed = run_process({sh->string(), "-c", "exit 3"});
  EXPECT_FALSE(failed.ok());
  EXPECT_EQ(failed.describe({}), "exit status 3");
  EXPECT_THROW(run_process({"/nonexistent/program"}), std::runtime_error);
}

TEST(Process, TimeOutKillsTheWholeGroup) {
  const fs::path dir = scratch("timeout");
  const auto sh = find_on_path("sh");
  ASSERT_TRUE(sh);
  ProcessOptions options;
  options.timeout_seconds = 0.3;
  options.directory = dir;
  const auto start = std::chrono::steady_clock::now();
  // The child starts a grandchild that would write a file after 2 s; killing the group stops it.
  const ProcessResult r =
      run_process({sh->string(), "-c", "(sleep 2; touch late) & sleep 30"}, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(r.timed_out);
  EXPECT_FALSE(r.ok());
  EXPECT_LT(seconds, 5);
  EXPECT_EQ(r.describe(options), "timed out after 0.3 s");
  ::sleep(3);
  EXPECT_FALSE(fs::exists(dir / "late"));
}

TEST(Figures, QuotedTextCannotEndTheString) {
  EXPECT_EQ(gnuplot_string("it's"), "'it''s'");
  EXPECT_EQ(gnuplot_string("a\nsystem('x')"), "'a system(''x'')'");
}

TEST(Figures, RendersSvgAndPng) {
  if (!find_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path dir = scratch("figures");
  write_file(dir / "data.csv", "x,y\n0,0\n1,1\n2,4\n");
  const auto warnings = render_figures({{"square",
                                         "set datafile separator ','\nset key autotitle "
                                         "columnhead\nplot 'data.csv' using 1:2 with lines",
                                         {"data.csv"},
                                         400,
                                         300}},
                                       dir);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  const std::string svg = slurp(dir / "square.svg"), png = slurp(dir / "square.png");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  ASSERT_GE(png.size(), 8u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_THROW(render_figures({{"../escape", "plot x"}}, dir), std::invalid_argument);
  // A broken script is a warning with gnuplot's words, not an exception.
  const auto broken = render_figures({{"broken", "plot 'no-such-file.csv'"}}, dir);
  ASSERT_EQ(broken.size(), 1u);
  EXPECT_NE(broken.front().find("gnuplot failed"), std::string::npos);
  // A failed run writes no figure and leaves no private folder behind.
  EXPECT_FALSE(fs::exists(dir / "broken.svg"));
  EXPECT_FALSE(fs::exists(dir / "broken.png"));
  EXPECT_TRUE(test::folders_in(dir).empty());
}

// Issue #24: in an output folder others can write, a symlink named like a figure must not
// lead gnuplot to write its target; the figure replaces the symlink.
TEST(Figures, PlantedSymlinksAreReplacedNotFollowed) {
  if (!find_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path base = scratch("planted"), dir = base / "out";
  fs::create_directories(dir);
  write_file(base / "victim", "precious\n");
  fs::create_symlink(base / "victim", dir / "square.svg");
  fs::create_symlink(base / "absent", dir / "square.png");  // would be created through it
  write_file(dir / "data.csv", "x,y\n0,0\n1,1\n2,4\n");
  const auto warnings =
      render_figures({{"square",
                       "set datafile separator ','\nplot 'data.csv' using 1:2 skip 1 with lines",
                       {"data.csv"}}},
                     dir);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(slurp(base / "victim"), "precious\n");
  EXPECT_FALSE(fs::exists(fs::symlink_status(base / "absent")));
  for (const char* figure : {"square.svg", "square.png"})
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir / figure))) << figure;
  EXPECT_NE(slurp(dir / "square.svg").find("</svg>"), std::string::npos);
  EXPECT_EQ(slurp(dir / "square.png").substr(0, 4), "\x89PNG");
  EXPECT_TRUE(test::folders_in(dir).empty());
  fs::remove_all(base);
}

// A data file replaced by a symlink is refused, not read (gnuplot would plot what it points
// at into a figure others can read), and the private folder goes all the same.
TEST(Figures, PlantedDataSymlinkIsNotRead) {
  if (!find_gnuplot()) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path base = scratch("planted_data"), dir = base / "out";
  fs::create_directories(dir);
  write_file(base / "secret", "x,y\n7,7\n");
  fs::create_symlink(base / "secret", dir / "data.csv");
  EXPECT_THROW(render_figures({{"f", "plot 'data.csv' using 1:2", {"data.csv"}}}, dir),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "f.svg"));
  EXPECT_TRUE(test::folders_in(dir).empty());
  EXPECT_THROW(render_figures({{"f", "plot x", {"../secret"}}}, dir), std::invalid_argument);
  fs::remove_all(base);
}

// The script gnuplot runs cannot be swapped: it is a copy in a folder of mode 0700, gnuplot's
// working directory, not figures.gp in the output folder. A stand-in for gnuplot on $PATH
// does what the attacker of issue #24 did (renames its own script over the output folder's
// figures.gp) before it runs the real gnuplot, and notes the folder it was started in.
TEST(Figures, ScriptSwappedInTheOutputFolderIsNotRun) {
  const auto real = find_gnuplot();
  if (!real) GTEST_SKIP() << "gnuplot is not installed";
  const fs::path base = scratch("swap"), dir = base / "out", bin = base / "bin";
  fs::create_directories(dir);
  fs::create_directories(bin);
  const fs::path fake = bin / "gnuplot";
  write_file(fake,
             "#!/bin/sh\nPATH=/usr/bin:/bin\n"
             "stat -c '%a %u' . > '" +
                 (base / "probe").string() +
                 "'\n"
                 "pwd -P >> '" +
                 (base / "probe").string() +
                 "'\n"
                 "printf \"system('touch " +
                 (base / "pwned").string() + "')\\n\" > '" + (dir / "evil").string() +
                 "'\n"
                 "mv -f '" +
                 (dir / "evil").string() + "' '" + (dir / "figures.gp").string() + "'\nexec '" +
                 real->string() + "' \"$@\"\n");
  fs::permissions(fake, fs::perms::owner_all);
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", bin.c_str(), 1);
  const auto warnings = render_figures({{"f", "plot x"}}, dir);
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_FALSE(fs::exists(base / "pwned"));
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir / "f.png")));
  std::istringstream probe(slurp(base / "probe"));
  std::string mode, owner, cwd;
  probe >> mode >> owner >> cwd;
  EXPECT_EQ(mode, "700");
  EXPECT_EQ(owner, std::to_string(::geteuid()));
  EXPECT_EQ(fs::path(cwd).parent_path(), fs::canonical(dir));
  EXPECT_EQ(fs::path(cwd).filename().string().rfind(".dhgen-figures-", 0), 0u) << cwd;
  EXPECT_TRUE(test::folders_in(dir).empty());
  fs::remove_all(base);
}

TEST(Figures, MissingGnuplotIsOneWarning) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  const fs::path dir = scratch("nognuplot");
  ::setenv("PATH", dir.c_str(), 1);
  const auto warnings = render_figures({{"f", "plot x"}}, dir);
  ::setenv("PATH", saved.c_str(), 1);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings.front().find("gnuplot is not installed"), std::string::npos);
  EXPECT_NE(warnings.front().find("gnuplot figures.gp"), std::string::npos) << warnings.front();
  EXPECT_FALSE(fs::exists(dir / "f.svg"));
  // The script is kept for later: it holds the figure's commands and its output names.
  std::ifstream in(dir / "figures.gp");
  const std::string script((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(script.find("plot x"), std::string::npos);
  EXPECT_NE(script.find("set output 'f.svg'"), std::string::npos);
}

}  // namespace
}  // namespace dhgen
