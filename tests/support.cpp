#include "support.hpp"

#include <algorithm>
#include <filesystem>

namespace dhgen::test {

std::string robot_path(const std::string& name) {
  return std::string(DHGEN_SOURCE_DIR) + "/robots/" + name + ".yaml";
}

std::vector<std::string> bundled_model_names() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(DHGEN_SOURCE_DIR) + "/robots"))
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

Eigen::VectorXd RandomStates::vector(int n, double range) {
  std::uniform_real_distribution<double> u(-range, range);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(engine_);
  return v;
}

double relative_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  const double scale = std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
  if (scale == 0.0) return 0.0;
  return (a - b).cwiseAbs().maxCoeff() / scale;
}

}  // namespace dhgen::test
