// dhgen compare ROBOT [--samples N] [--seed S] [--json]: generated vs numeric vs KDL.
#include <fmt/format.h>

#include <iostream>

#include "cli.hpp"
#include "compare.hpp"

namespace dhgen::cli {
namespace {

int run_compare(const std::string& robot, int samples, unsigned seed, bool as_json) {
  if (samples < 1) throw std::runtime_error("--samples: expected at least 1, got " + std::to_string(samples));
  const Comparison c = compare_backends(load(robot), samples, seed);
  if (as_json) {
    nlohmann::json kernels = nlohmann::json::object();
    for (const KernelComparison& k : c.kernels) kernels[k.kernel] = {{"error", k.error}, {"ns", k.ns}};
    const nlohmann::json out = {
        {"robot", c.robot}, {"samples", c.samples}, {"backends", c.backends}, {"kernels", kernels},
        {"identities", {{"mass_matrix_symmetry", c.symmetry_error},
                        {"mass_matrix_min_eigenvalue", c.min_mass_eigenvalue},
                        {"mdot_minus_2c_skew", c.skew_error},
                        {"tau_minus_lagrange_form", c.lagrange_error}}}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << fmt::format("{}: {} random states; errors relative to the generated kernels, "
                           "time per call as the median of 5 rounds\n\n", c.robot, c.samples);
  std::string header = fmt::format("{:<20}", "kernel");
  for (std::size_t b = 1; b < c.backends.size(); ++b) header += fmt::format(" {:>12}", c.backends[b] + " err");
  for (const std::string& b : c.backends) header += fmt::format(" {:>10}", b + " ns");
  std::cout << header << "\n";
  for (const KernelComparison& k : c.kernels) {
    std::string line = fmt::format("{:<20}", k.kernel);
    for (std::size_t b = 1; b < c.backends.size(); ++b) line += fmt::format(" {:>12.1e}", k.error.at(c.backends[b]));
    for (const std::string& b : c.backends) line += fmt::format(" {:>10.0f}", k.ns.at(b));
    std::cout << line << "\n";
  }
  std::cout << fmt::format("\nidentities of the generated kernels (worst over the states):\n"
                           "  M symmetric               {:.1e}\n"
                           "  M positive definite       smallest eigenvalue {:.4g}\n"
                           "  Mdot - 2C skew-symmetric  {:.1e} (Mdot by central differences)\n"
                           "  tau = M qdd + C qd + g    {:.1e}\n",
                           c.symmetry_error, c.min_mass_eigenvalue, c.skew_error, c.lagrange_error);
  return 0;
}

}  // namespace

Action add_compare(CLI::App& app) {
  struct Options {
    std::string robot;
    int samples = 200;
    unsigned seed = 1;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("compare", "generated vs numeric vs KDL: errors, identities, ns per call");
  cmd->add_option("robot", o->robot, "model file, or a bundled robot's name")->required();
  cmd->add_option("--samples", o->samples, "random states (default 200)");
  cmd->add_option("--seed", o->seed, "random seed (default 1)");
  cmd->add_flag("--json", o->json, "print one JSON object");
  return [o] { return run_compare(o->robot, o->samples, o->seed, o->json); };
}

}  // namespace dhgen::cli
