// The subcommands of `dhgen`, one file each, and what they share.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "model.hpp"

namespace dhgen::cli {

/// What a subcommand runs once its options are parsed; returns the exit code.
using Action = std::function<int()>;

// Each adds its subcommand to `app` and returns the action to run when it was chosen.
Action add_generate(CLI::App& app);
Action add_eval(CLI::App& app);
Action add_compare(CLI::App& app);
Action add_ellipse(CLI::App& app);

/// Loads a model file or bundled robot, printing the loader's warnings on stderr.
Model load(const std::string& robot);
/// "0.1, 0.2,0.3" -> {0.1, 0.2, 0.3}; `option` names the option in errors.
Eigen::VectorXd parse_vector(const std::string& text, int expected, const std::string& option);
/// Vectors as arrays, matrices as arrays of rows.
nlohmann::json to_json(const Eigen::MatrixXd& m);

}  // namespace dhgen::cli
