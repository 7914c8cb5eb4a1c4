// Choosing an implementation of the kernel interface by name, and finding model files.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "kernels.hpp"
#include "model.hpp"

namespace dhgen {

/// "generated": the compiled-in kernels when the model file is the one they were generated
/// from, otherwise kernels generated, compiled and loaded on demand (kernel_cache.hpp);
/// "numeric": the reference model; "kdl": Orocos KDL. `params` in Model::parameters order;
/// empty means the model's values (Parameter::value).
/// Throws std::runtime_error naming the backend and why it cannot serve this model.
std::unique_ptr<Kernels> make_kernels(const Model& model, const std::string& backend,
                                      const std::vector<double>& params = {});

/// Kernels for `model`, the model `base` was made for with other parameter values
/// (with_parameters), on base's backend. Generated kernels share base's kernel table, so nothing
/// is loaded or compiled again (a design sweep makes thousands); the other backends are made
/// anew from the model (make_kernels).
std::unique_ptr<Kernels> kernels_with_parameters(const Kernels& base, const Model& model);

/// `robot` as a path if such a file exists, else the bundled robots/<robot>.yaml.
/// Throws std::runtime_error listing the bundled names when neither exists.
std::string resolve_model_path(const std::string& robot);

/// Names of the bundled model files (robots/ under data_dir()), sorted.
std::vector<std::string> bundled_model_names();

}  // namespace dhgen
