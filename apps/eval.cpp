// dhgen eval ROBOT --q ... [--qd ...] [--qdd ...] [--backend ...] [--json]: every kernel at
// one state.
#include <iostream>

#include "backends.hpp"
#include "compare.hpp"
#include "cli.hpp"

namespace dhgen::cli {
namespace {

using nlohmann::json;

int run_eval(const std::string& robot, const std::string& q_text, const std::string& qd_text,
             const std::string& qdd_text, const std::string& backend, bool as_json) {
  const Model model = load(robot);
  const auto kernels = make_kernels(model, backend);
  const int n = kernels->dof();
  const Eigen::VectorXd q = parse_vector(q_text, n, "--q");
  const Eigen::VectorXd qd = qd_text.empty() ? Eigen::VectorXd::Zero(n) : parse_vector(qd_text, n, "--qd");
  const Eigen::VectorXd qdd = qdd_text.empty() ? Eigen::VectorXd::Zero(n) : parse_vector(qdd_text, n, "--qdd");
  // The generated code evaluates the model's constants exactly, the numeric reference in
  // double precision: they must agree, or what is printed would depend on the backend.
  if (kernels->backend() == "generated") {
    const std::string differs = disagreement(*kernels, *make_kernels(model, "numeric"), q);
    if (!differs.empty())
      throw std::runtime_error("the generated kernels and the numeric reference disagree at this "
                               "q (" + differs + "); the model means different things in exact "
                               "and in double-precision arithmetic");
  }

  const json C = to_json_rows(kernels->C(q, qd));
  const json out = {{"robot", model.name},
                    {"backend", kernels->backend()},
                    {"q", to_json(q)},
                    {"qd", to_json(qd)},
                    {"qdd", to_json(qdd)},
                    {"fk", to_json(kernels->position(q))},
                    {"R", to_json_rows(kernels->orientation(q))},
                    {"J", to_json_rows(kernels->J(q))},
                    {"Jgeo", to_json_rows(kernels->Jgeo(q))},
                    {"Jdot", to_json_rows(kernels->Jdot(q, qd))},
                    {"M", to_json_rows(kernels->M(q))},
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
    // Adding 0.0 turns -0.0 into 0.0, which is what a reader expects to see.
    std::cout << name << " =\n" << (m.array() + 0.0).matrix().format(fmt) << "\n";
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
  show("C: Coriolis matrix (Christoffel)", kernels->C(q, qd));
  show("g: gravity torque", kernels->g(q).transpose());
  show("tau = M qdd + C qd + g", kernels->tau(q, qd, qdd).transpose());
  std::cout << "T = " << kernels->T(q, qd) << " J\nV = " << kernels->V(q) << " J\n";
  return 0;
}

}  // namespace

Action add_eval(CLI::App& app) {
  struct Options {
    std::string robot, q, qd, qdd, backend = "generated";
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("eval", "evaluate every kernel at one state");
  cmd->add_option("robot", o->robot, "model file, or a bundled robot's name")->required();
  cmd->add_option("--q", o->q, "joint positions, comma-separated")->required();
  cmd->add_option("--qd", o->qd, "joint rates (default 0)");
  cmd->add_option("--qdd", o->qdd, "joint accelerations (default 0)");
  cmd->add_option("--backend", o->backend, "generated, numeric or kdl")
      ->check(CLI::IsMember({"generated", "numeric", "kdl"}));
  cmd->add_flag("--json", o->json, "print one JSON object");
  return [o] { return run_eval(o->robot, o->q, o->qd, o->qdd, o->backend, o->json); };
}

}  // namespace dhgen::cli
