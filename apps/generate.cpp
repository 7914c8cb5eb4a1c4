// dhgen generate ROBOT [-o DIR] [--latex] [--ikfast-api] [--json]: derive and emit a model's
// kernels.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "chain.hpp"
#include "cli.hpp"
#include "emit.hpp"
#include "files.hpp"
#include "generation_json.hpp"
#include "ikfast.hpp"

namespace dhgen::cli {
namespace {

/// A list of names, "none" when empty.
std::string listed(const std::vector<std::string>& names) {
  return names.empty() ? "none" : join(names);
}

/// The closed form --ikfast-api wraps, or an error naming why the arm has none.
IkStructure closed_form(const Model& model) {
  IkStructure ik = ik_structure(model, build_chain(model));
  if (!ik.closed)
    throw std::runtime_error("--ikfast-api: " + model.name + " has no closed-form inverse " +
                             "kinematics: " + ik.summary);
  if (ik.subchain)  // IKFast's Transform6D is a pose of six joints
    throw std::runtime_error("--ikfast-api: " + model.name + " is task-reduced (" + ik.summary +
                             "): IKFast's interface is for six-joint poses");
  return ik;
}

int run_generate(const std::string& robot, const std::string& out_dir, bool latex, bool ikfast,
                 bool as_json, bool quiet, bool out_given) {
  const Model model = load(robot, true);
  const IkStructure ik = ikfast ? closed_form(model) : IkStructure{};
  const Generated g = generate(model, {latex});
  write_generated(g, out_dir, latex);
  if (ikfast)
    write_files({{std::filesystem::path(out_dir) / g.robot / (g.robot + "_ikfast.cpp"),
                  ikfast_source(g.robot, model.sha256, ik)}});
  const std::string folder =
      (std::filesystem::absolute(out_dir) / g.robot).lexically_normal().string();
  if (!quiet)
    for (const std::string& note : g.notes) std::cerr << "note: " << note << "\n";
  if (as_json) {
    std::cout << json_text(generation_json(g, model, folder))
              << "\n";
    return 0;
  }
  if (quiet) return 0;
  std::cout << fmt::format(
      "{}: {} joints, {} DH rows; derived, simplified and printed in {:.2f} s\n", g.robot,
      model.dof(), model.links.size(), g.seconds);
  std::cout << "inverse kinematics: " << g.ik_summary << "\n";
  std::cout << fmt::format(
      "wrote {}.hpp, {}.cpp{}{} in {}{}\n\n", g.robot, g.robot,
      latex ? ", " + g.robot + ".tex" : "", ikfast ? ", " + g.robot + "_ikfast.cpp" : "",
      folder,
      out_given ? "" : " (the default without -o: generated/<robot>/ in the current folder)");
  std::cout << fmt::format("{:<28} {:>7} {:>7} {:>7} {:>7}\n", "kernel", "mul", "add", "flops",
                           "calls");
  for (const auto& k : g.kernels)
    std::cout << fmt::format("{:<28} {:>7} {:>7} {:>7} {:>7}\n", k.name, k.ops.mul, k.ops.add,
                             k.ops.flops(), k.ops.calls);
  const BaseGrouping& b = g.base;
  const std::vector<std::string> no_effect = removed_names(b, Removal::no_effect),
                                 numerically = removed_names(b, Removal::numeric);
  std::cout << fmt::format(
      "\nbase inertial parameters (docs/methods.md §8): {} of {} standard ones\n"
      "  grouping rules (Khalil & Bennis, exact): {} left{}\n"
      "  of those without effect (their columns of the symbolic regressor are exactly 0): {}\n"
      "  of those removed only numerically: {}\n"
      "  QR with column pivoting (regressor at {} random states): rank {}\n"
      "pi_b = K pi (the header's base_map), exact where the rules reach, [QR: ...] where not:\n",
      b.base.count(), parameters_per_body * model.dof(), b.rules_count,
      b.rules_apply ? "" : " (they disagree with the QR: not used)", listed(no_effect),
      listed(numerically), b.base.states, b.base.rank);
  for (int i = 0; i < b.base.count(); ++i)
    std::cout << fmt::format("  pi_b[{}] = {}\n", i, b.sums[i]);
  return 0;
}

}  // namespace

Action add_generate(CLI::App& app) {
  struct Options {
    std::string robot, out_dir = "generated";
    bool latex = false, ikfast = false, json = false, quiet = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("generate", "derive and emit the kernels of a model");
  cmd->add_option("robot", o->robot, "model file, or a bundled robot's name")->required();
  auto* out =
      cmd->add_option("-o,--out", o->out_dir,
                      "output folder; the kernels go to DIR/<robot>/ (default: ./generated, so "
                      "generated/<robot>/ in the current folder)");
  cmd->add_flag("--latex", o->latex, "also write the closed forms as <robot>.tex");
  cmd->add_flag("--ikfast-api", o->ikfast,
                "also write <robot>_ikfast.cpp: IKFast's solver functions (ComputeIk, ComputeFk, "
                "...) over the closed-form inverse kinematics, for MoveIt's IKFast plugin");
  cmd->add_flag("--json", o->json, "print the summary as JSON");
  cmd->add_flag("--quiet", o->quiet, "print nothing on success");
  return [o, out] {
    return run_generate(o->robot, o->out_dir, o->latex, o->ikfast, o->json, o->quiet,
                        out->count() > 0);
  };
}

}  // namespace dhgen::cli
