// dhgen: one program, subcommands (DESIGN.md, The command line).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "backends.hpp"
#include "emit.hpp"
#include "model.hpp"

namespace {

using nlohmann::json;

/// "0.1, 0.2,0.3" -> {0.1, 0.2, 0.3}; `what` names the option in errors.
Eigen::VectorXd parse_vector(const std::string& text, int expected, const std::string& what) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(v))
      throw std::runtime_error(what + ": '" + item + "' is not a number");
    values.push_back(v);
  }
  if (static_cast<int>(values.size()) != expected)
    throw std::runtime_error(what + ": expected " + std::to_string(expected) +
                             " comma-separated values, got " + std::to_string(values.size()));
  return Eigen::Map<Eigen::VectorXd>(values.data(), expected);
}

json to_json(const Eigen::MatrixXd& m) {
  if (m.cols() == 1) return std::vector<double>(m.data(), m.data() + m.rows());
  json rows = json::array();
  for (int i = 0; i < m.rows(); ++i) {
    std::vector<double> row(m.cols());
    for (int j = 0; j < m.cols(); ++j) row[j] = m(i, j);
    rows.push_back(row);
  }
  return rows;
}

dhgen::Model load(const std::string& robot) {
  std::vector<std::string> warnings;
  dhgen::Model model = dhgen::load_model(dhgen::resolve_model_path(robot), &warnings);
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  return model;
}

int run_generate(const std::string& robot, const std::string& out_dir, bool latex, bool as_json,
                 bool quiet) {
  const dhgen::Model model = load(robot);
  const dhgen::Generated g = dhgen::generate(model);
  dhgen::write_generated(g, out_dir, latex);
  if (as_json) {
    json kernels = json::object();
    for (const auto& k : g.kernels)
      kernels[k.name] = {{"mul", k.ops.mul}, {"add", k.ops.add}, {"calls", k.ops.calls}};
    std::cout << json{{"robot", g.robot}, {"seconds", g.seconds}, {"kernels", kernels}}.dump(2)
              << "\n";
    return 0;
  }
  if (quiet) return 0;
  std::cout << fmt::format("{}: {} joints, {} DH rows; derived, simplified and printed in {:.2f} s\n",
                           g.robot, model.dof(), model.links.size(), g.seconds);
  std::cout << fmt::format("wrote {}/{}/{}.hpp, {}.cpp{}\n\n", out_dir, g.robot, g.robot, g.robot,
                           latex ? ", " + g.robot + ".tex" : "");
  std::cout << fmt::format("{:<20} {:>7} {:>7} {:>7} {:>7}\n", "kernel", "mul", "add", "flops", "calls");
  for (const auto& k : g.kernels)
    std::cout << fmt::format("{:<20} {:>7} {:>7} {:>7} {:>7}\n", k.name, k.ops.mul, k.ops.add,
                             k.ops.flops(), k.ops.calls);
  return 0;
}

int run_eval(const std::string& robot, const std::string& q_text, const std::string& qd_text,
             const std::string& qdd_text, const std::string& backend, bool as_json) {
  const dhgen::Model model = load(robot);
  const auto kernels = dhgen::make_kernels(model, backend);
  const int n = kernels->dof();
  const Eigen::VectorXd q = parse_vector(q_text, n, "--q");
  const Eigen::VectorXd qd = qd_text.empty() ? Eigen::VectorXd::Zero(n) : parse_vector(qd_text, n, "--qd");
  const Eigen::VectorXd qdd = qdd_text.empty() ? Eigen::VectorXd::Zero(n) : parse_vector(qdd_text, n, "--qdd");

  // The kdl backend has no Christoffel matrix (it gives only C qd); it is reported as absent.
  json C = nullptr;
  try {
    C = to_json(kernels->C(q, qd));
  } catch (const std::logic_error&) {
  }
  const json out = {{"robot", model.name},
                    {"backend", kernels->backend()},
                    {"q", to_json(q)},
                    {"qd", to_json(qd)},
                    {"qdd", to_json(qdd)},
                    {"fk", to_json(kernels->position(q))},
                    {"R", to_json(kernels->orientation(q))},
                    {"J", to_json(kernels->J(q))},
                    {"Jgeo", to_json(kernels->Jgeo(q))},
                    {"Jdot", to_json(kernels->Jdot(q, qd))},
                    {"M", to_json(kernels->M(q))},
                    {"C", C},
                    {"g", to_json(kernels->g(q))},
                    {"tau", to_json(kernels->tau(q, qd, qdd))},
                    {"T", kernels->T(q, qd)},
                    {"V", kernels->V(q)}};
  if (as_json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  const Eigen::IOFormat fmt(6, 0, "  ", "\n", "    [", "]");
  const auto show = [&](const std::string& name, const Eigen::MatrixXd& m) {
    std::cout << name << " =\n" << m.format(fmt) << "\n";
  };
  std::cout << model.name << " (" << kernels->backend() << " backend)\n";
  show("q", q.transpose());
  show("qd", qd.transpose());
  show("qdd", qdd.transpose());
  show("fk: end point (m)", kernels->position(q).transpose());
  show("R: end orientation", kernels->orientation(q));
  show("J: task-row Jacobian", kernels->J(q));
  show("Jgeo: geometric Jacobian [v; w]", kernels->Jgeo(q));
  show("Jdot", kernels->Jdot(q, qd));
  show("M: mass matrix", kernels->M(q));
  if (!C.is_null()) show("C: Coriolis matrix (Christoffel)", kernels->C(q, qd));
  show("g: gravity torque", kernels->g(q).transpose());
  show("tau = M qdd + C qd + g", kernels->tau(q, qd, qdd).transpose());
  std::cout << "T = " << kernels->T(q, qd) << " J\nV = " << kernels->V(q) << " J\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dhgen: closed-form kinematics and dynamics kernels from a DH table"};
  app.require_subcommand(1);

  std::string robot, out_dir = "generated", q, qd, qdd, backend = "generated";
  bool latex = false, as_json = false, quiet = false;

  auto* gen = app.add_subcommand("generate", "derive and emit the kernels of a model");
  gen->add_option("robot", robot, "model file, or a bundled robot's name")->required();
  gen->add_option("-o,--out", out_dir, "output folder (kernels go to DIR/<robot>/)");
  gen->add_flag("--latex", latex, "also write the closed forms as <robot>.tex");
  gen->add_flag("--json", as_json, "print the summary as JSON");
  gen->add_flag("--quiet", quiet, "print nothing on success");

  auto* eval = app.add_subcommand("eval", "evaluate every kernel at one state");
  eval->add_option("robot", robot, "model file, or a bundled robot's name")->required();
  eval->add_option("--q", q, "joint positions, comma-separated")->required();
  eval->add_option("--qd", qd, "joint rates (default 0)");
  eval->add_option("--qdd", qdd, "joint accelerations (default 0)");
  eval->add_option("--backend", backend, "generated, numeric or kdl")
      ->check(CLI::IsMember({"generated", "numeric", "kdl"}));
  eval->add_flag("--json", as_json, "print one JSON object");

  CLI11_PARSE(app, argc, argv);
  try {
    if (gen->parsed()) return run_generate(robot, out_dir, latex, as_json, quiet);
    if (eval->parsed()) return run_eval(robot, q, qd, qdd, backend, as_json);
  } catch (const std::exception& e) {
    std::cerr << "dhgen: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
