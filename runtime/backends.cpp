#include "backends.hpp"

#include <algorithm>
#include <limits>
#include <filesystem>
#include <stdexcept>

#include "jit/kernel_cache.hpp"
#include "kernels/bundled.hpp"
#include "kernels/generated_backend.hpp"
#include "kernels/kdl_backend.hpp"
#include "kernels/numeric_reference.hpp"
#include "system/data_dir.hpp"
#include "text.hpp"

namespace dhgen {

namespace fs = std::filesystem;

std::unique_ptr<Kernels> make_kernels(const Model& model, const std::string& backend,
                                      const std::vector<double>& params) {
  require_joint_count(model.name, model.dof());  // before a kernel library is compiled
  if (backend == "generated") {
    // The table's defaults are the file's values; the model's may have been changed
    // (with_parameters), so they are always passed.
    const std::vector<double> values = params.empty() ? model.default_parameters() : params;
    const dhgen_kernel_table* bundled = find_bundled(model.name);
    if (bundled && model.sha256 == bundled->model_sha256) return bundled_kernels(model, values);
    return cached_kernels(model, values);
  }
  const NumericModel numeric = evaluate_model(model, params);
  if (backend == "numeric") return std::make_unique<NumericReference>(numeric);
  if (backend == "kdl") {
    std::string why;
    if (!KdlKernels::can_represent(numeric, &why))
      throw std::runtime_error("the kdl backend cannot represent " + model.name + ": " + why);
    std::vector<double> lower, upper;  // for its inverse kinematics
    for (const Link& link : model.links)
      if (link.joint != JointType::fixed) {
        lower.push_back(link.q_min.value_or(-std::numeric_limits<double>::infinity()));
        upper.push_back(link.q_max.value_or(std::numeric_limits<double>::infinity()));
      }
    return std::make_unique<KdlKernels>(numeric, std::move(lower), std::move(upper));
  }
  throw std::runtime_error("unknown backend '" + backend + "'; expected generated, numeric or kdl");
}

std::unique_ptr<Kernels> kernels_with_parameters(const Kernels& base, const Model& model) {
  if (const auto* generated = dynamic_cast<const GeneratedKernels*>(&base))
    return generated->with_params(model.default_parameters());
  return make_kernels(model, base.backend());
}

static fs::path robots_dir() { return data_dir() / "robots"; }

std::vector<std::string> bundled_model_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(robots_dir(), ec))
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string resolve_model_path(const std::string& robot) {
  const fs::path bundled = robots_dir() / (robot + ".yaml");
  const bool plain_name = !robot.empty() && robot.find_first_of("/.") == std::string::npos;
  if (plain_name && fs::is_regular_file(bundled)) return bundled.string();
  if (fs::is_regular_file(robot)) return robot;
  throw ModelError(
      robot, 0, "",
      "no such file, and no bundled robot of that name (bundled robots: " + join(bundled_model_names()) + ")");
}

}  // namespace dhgen
