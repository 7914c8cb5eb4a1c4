#include "support.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#if defined(__SANITIZE_ADDRESS__)
// LeakSanitizer's suppressions also when a test runs outside ctest's environment (as
// gtest_discover_tests does at build time, listing the tests): CLN's block kept until exit.
extern "C" const char* __lsan_default_options() {
  return "suppressions=" DHGEN_SOURCE_DIR "/tests/lsan.supp:print_suppressions=0";
}
#endif

namespace dhgen::test {

std::string robot_path(const std::string& name) {
  return std::string(DHGEN_SOURCE_DIR) + "/robots/" + name + ".yaml";
}

std::string test_model_path(const std::string& name) {
  return std::string(DHGEN_SOURCE_DIR) + "/tests/models/" + name + ".yaml";
}

std::vector<std::string> bundled_model_names() {
  std::vector<std::string> names;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(DHGEN_SOURCE_DIR) + "/robots"))
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::vector<std::string> folders_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_directory() && !entry.is_symlink()) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

ProgramRun run_dhgen(const std::string& args, const std::string& shell_prefix) {
  const std::string command = shell_prefix + " " + DHGEN_BINARY + " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return {-1, "cannot run " + command};
  std::string out;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

Eigen::VectorXd RandomStates::vector(int n, double range) {
  std::uniform_real_distribution<double> u(-range, range);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(engine_);
  return v;
}

Planar2RClosedForm planar2r_closed_form(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const double a1 = 0.25, a2 = 0.25, m1 = 1, m2 = 1, g0 = 9.81;
  const double lc1 = a1 / 2, lc2 = a2 / 2, I1 = m1 * a1 * a1 / 12, I2 = m2 * a2 * a2 / 12;
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), c2 = std::cos(q[1]);
  const double s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
  const double h = m2 * a1 * lc2 * std::sin(q[1]);
  Planar2RClosedForm f;
  f.M(0, 0) = I1 + I2 + m1 * lc1 * lc1 + m2 * (a1 * a1 + lc2 * lc2 + 2 * a1 * lc2 * c2);
  f.M(0, 1) = f.M(1, 0) = I2 + m2 * (lc2 * lc2 + a1 * lc2 * c2);
  f.M(1, 1) = I2 + m2 * lc2 * lc2;
  f.Cqd << -h * (2 * qd[0] * qd[1] + qd[1] * qd[1]), h * qd[0] * qd[0];
  f.C << -h * qd[1], -h * (qd[0] + qd[1]), h * qd[0], 0;
  f.g << (m1 * lc1 + m2 * a1) * g0 * c1 + m2 * lc2 * g0 * c12, m2 * lc2 * g0 * c12;
  f.V = g0 * (m1 * lc1 * s1 + m2 * (a1 * s1 + lc2 * s12));
  f.J << -a1 * s1 - a2 * s12, -a2 * s12, a1 * c1 + a2 * c12, a2 * c12;
  return f;
}

double puma3_det_J(const Eigen::VectorXd& q) {
  const double k = 0.432, f = 0.432, l = 0.02032;
  return k * (f * std::sin(q[2]) - l * std::cos(q[2])) *
         (k * std::cos(q[1]) + f * std::cos(q[1] + q[2]) + l * std::sin(q[1] + q[2]));
}

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  if (scale == 0.0) return 0.0;
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

std::int64_t ulps(double a, double b) {
  const auto ordered = [](double v) {
    std::int64_t i;
    std::memcpy(&i, &v, sizeof i);
    return i < 0 ? std::numeric_limits<std::int64_t>::min() - i : i;
  };
  const std::int64_t d = ordered(a) - ordered(b);
  return d < 0 ? -d : d;
}

}  // namespace dhgen::test
