// dhgen eval ROBOT --q ... [--qd ...] [--qdd ...] [--tau ...] [--param name=value] [--only M,g]
// [--frames] [--backend ...] [--json]: every kernel (or the chosen ones) at one state, with
// units; with --tau also the forward dynamics qdd(q, qd, tau).
#include <fmt/format.h>

#include <algorithm>
#include <iostream>

#include "analysis/compare.hpp"
#include "backends.hpp"
#include "cli.hpp"
#include "text.hpp"

namespace dhgen::cli {
namespace {

using nlohmann::json;

/// One quantity of the output: its JSON key, its text label (with units) and its value.
struct Quantity {
  std::string key, label;
  Eigen::MatrixXd value;  // a vector as one row
  enum Shape { vector, matrix, scalar } shape = vector;
};

/// `revolute` when every joint is revolute, `prismatic` when every one is prismatic, else both,
/// naming the prismatic joints (1-based).
std::string unit(const Model& model, const std::string& revolute, const std::string& prismatic) {
  std::string joints;
  int j = 0, count = 0;
  for (const Link& l : model.links) {
    if (l.joint == JointType::fixed) continue;
    ++j;
    if (l.joint == JointType::prismatic) joints += fmt::format("{}{}", count++ ? ", " : "", j);
  }
  if (count == 0) return revolute;
  if (count == model.dof()) return prismatic;
  return fmt::format("{}; {} for prismatic joint{} {}", revolute, prismatic, count == 1 ? "" : "s",
                     joints);
}

/// Keys of the quantities in output order; the last `asked_for_only` only when asked for.
const std::vector<std::string>& quantity_keys() {
  static const std::vector<std::string> keys = {
      "q", "qd", "qdd", "fk", "R", "J", "Jgeo", "Jdot", "M", "C", "g", "tau", "tau_f", "T", "V",
      "forward_dynamics", "jacobian_hessian", "manipulability_gradient", "frames"};
  return keys;
}
constexpr std::ptrdiff_t asked_for_only = 3;

/// --only "M,g" -> {"M", "g"}; empty text: every quantity but the frames and the Jacobian's
/// derivatives (NaN at a singular q), which --only names and `frames` adds.
std::vector<std::string> chosen_keys(const std::string& only, bool frames) {
  std::vector<std::string> keys;
  if (only.empty()) {
    keys.assign(quantity_keys().begin(), quantity_keys().end() - asked_for_only);
  } else {
    for (const std::string& key : split_list(only)) {
      if (std::find(quantity_keys().begin(), quantity_keys().end(), key) == quantity_keys().end()) {
        throw std::runtime_error("--only: unknown quantity '" + key + "'; expected some of " +
                                 join(quantity_keys()));
      }
      keys.push_back(key);
    }
  }
  if (frames && std::find(keys.begin(), keys.end(), "frames") == keys.end())
    keys.push_back("frames");
  return keys;
}

/// Every DH frame after row i: position (m) and rotation, one JSON object each.
json frames_json(const Kernels& kernels, const Eigen::VectorXd& q) {
  Eigen::VectorXd out(12 * kernels.frame_count());
  kernels.frames(q.data(), out.data());
  json frames = json::array();
  for (int i = 0; i < kernels.frame_count(); ++i)
    frames.push_back(
        {{"position", to_json(out.segment(12 * i, 3))},
         {"R", to_json_rows(Eigen::Map<const Eigen::Matrix3d>(out.data() + 12 * i + 3))}});
  return frames;
}

std::vector<Quantity> quantities(const Model& model, const Kernels& k, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                                 const Eigen::VectorXd* tau) {
  const auto u = [&](const std::string& revolute, const std::string& prismatic) {
    return unit(model, revolute, prismatic);
  };
  const auto scalar = [](double x) { return Eigen::MatrixXd::Constant(1, 1, x); };
  const std::string mass = u("kg m^2", "kg");
  const std::string mass_unit = mass == "kg m^2" || mass == "kg"
                                    ? mass
                                    : mass + "; kg m between a revolute and a prismatic joint";
  std::vector<Quantity> out = {
      {"q", "q (" + u("rad", "m") + ")", q.transpose()},
      {"qd", "qd (" + u("rad/s", "m/s") + ")", qd.transpose()},
      {"qdd", "qdd (" + u("rad/s^2", "m/s^2") + ")", qdd.transpose()},
      {"fk", "fk: end point (m)", k.position(q).transpose()},
      {"R", "R: end orientation (rotation matrix, dimensionless)", k.orientation(q),
       Quantity::matrix},
      {"J", "J: task-row Jacobian (" + u("m/rad", "m/m") + ")", k.J(q), Quantity::matrix},
      {"Jgeo",
       "Jgeo: geometric Jacobian [v; w] (" + u("v m/rad, w rad/rad", "v m/m, w rad/m") + ")",
       k.Jgeo(q), Quantity::matrix},
      {"Jdot", "Jdot (" + u("m/(rad s)", "1/s") + ")", k.Jdot(q, qd), Quantity::matrix},
      {"M", "M: mass matrix (" + mass_unit + ")", k.M(q), Quantity::matrix},
      {"C", "C: Coriolis matrix, Christoffel form (" + u("kg m^2/s", "kg/s") + ")", k.C(q, qd),
       Quantity::matrix},
      {"g", "g: gravity torque (" + u("N m", "N") + ")", k.g(q).transpose()},
      {"tau", "tau = M qdd + C qd + g + tau_f (" + u("N m", "N") + ")",
       k.tau(q, qd, qdd).transpose()},
      {"tau_f", "tau_f: joint friction (" + u("N m", "N") + ")", k.tau_f(q, qd).transpose()},
      {"T", "T: kinetic energy (J)", scalar(k.T(q, qd)), Quantity::scalar},
      {"V", "V: potential energy (J)", scalar(k.V(q)), Quantity::scalar},
      {"jacobian_hessian",
       "jacobian_hessian: dJ/dq_k, k = 1..n side by side (J's units per unit of q_k)", k.dJ(q),
       Quantity::matrix},
      {"manipulability_gradient",
       "manipulability_gradient: dw/dq, w = sqrt(det(J J^T)) (NaN where J is singular)",
       k.dw(q).transpose()}};
  if (tau)
    out.push_back({"forward_dynamics",
                   "forward_dynamics: qdd = M^-1 (tau - C qd - g - tau_f) at --tau (" +
                       u("rad/s^2", "m/s^2") + ")",
                   k.acceleration(q, qd, *tau).transpose()});
  return out;
}

void print_frames(const Model& model, const json& frames) {
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const json& f = frames[i];
    std::cout << fmt::format("frame {} (after row {}, {}): origin ({:.6g}, {:.6g}, {:.6g}) m\n",
                             i + 1, i + 1, model.links[i].name, f["position"][0].get<double>(),
                             f["position"][1].get<double>(), f["position"][2].get<double>());
    for (const json& row : f["R"])
      std::cout << fmt::format("    [{:>11.6g}  {:>11.6g}  {:>11.6g}]\n", row[0].get<double>(),
                               row[1].get<double>(), row[2].get<double>());
  }
}

struct Options {
  std::string robot, q, qd, qdd, tau, only, backend = "generated";
  std::vector<std::string> params;
  bool json = false, frames = false;
};

int run_eval(const Options& o) {
  const Model model = load(o.robot, o.params);
  std::vector<std::string> keys = chosen_keys(o.only, o.frames);
  const auto fd = std::find(keys.begin(), keys.end(), "forward_dynamics");
  if (o.tau.empty() && fd != keys.end()) {
    if (!o.only.empty()) throw std::runtime_error("--only forward_dynamics: needs --tau");
    keys.erase(fd);
  }
  const auto kernels = make_kernels(model, o.backend);
  const int n = kernels->dof();
  const Eigen::VectorXd q = parse_vector(o.q, n, "--q");
  const Eigen::VectorXd qd =
      o.qd.empty() ? Eigen::VectorXd::Zero(n) : parse_vector(o.qd, n, "--qd");
  const Eigen::VectorXd qdd =
      o.qdd.empty() ? Eigen::VectorXd::Zero(n) : parse_vector(o.qdd, n, "--qdd");
  // The generated code evaluates the model's constants exactly, the numeric reference in
  // double precision: they must agree, or what is printed would depend on the backend.
  if (kernels->backend() == "generated") {
    const std::string differs = disagreement(*kernels, *make_kernels(model, "numeric"), q);
    if (!differs.empty())
      throw std::runtime_error(
          "the generated kernels and the numeric reference disagree at this "
          "q (" +
          differs +
          "); the model means different things in exact "
          "and in double-precision arithmetic");
  }
  const Eigen::VectorXd tau = o.tau.empty() ? Eigen::VectorXd() : parse_vector(o.tau, n, "--tau");
  const std::vector<Quantity> all =
      quantities(model, *kernels, q, qd, qdd, o.tau.empty() ? nullptr : &tau);
  const auto chosen = [&](const std::string& key) {
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  };
  const json frames = chosen("frames") ? frames_json(*kernels, q) : json();

  if (o.json) {
    json out = {{"robot", model.name}, {"backend", kernels->backend()}};
    for (const Quantity& x : all)
      if (chosen(x.key))
        out[x.key] = x.shape == Quantity::scalar   ? json(x.value(0, 0))
                     : x.shape == Quantity::matrix ? to_json_rows(x.value)
                                                   : to_json(x.value.transpose());
    if (chosen("frames")) out["frames"] = frames;
    std::cout << json_text(out) << "\n";
    return 0;
  }
  const Eigen::IOFormat fmt(6, 0, "  ", "\n", "    [", "]");
  std::cout << model.name << " (" << kernels->backend() << " backend)\n";
  for (const std::string& key : keys) {
    if (key == "frames") {
      print_frames(model, frames);
      continue;
    }
    const Quantity& x =
        *std::find_if(all.begin(), all.end(), [&](const Quantity& y) { return y.key == key; });
    // Adding 0.0 turns -0.0 into 0.0, which is what a reader expects to see.
    if (x.shape == Quantity::scalar)
      std::cout << fmt::format("{} = {:.6g}\n", x.label, x.value(0, 0) + 0.0);
    else
      std::cout << x.label << " =\n" << (x.value.array() + 0.0).matrix().format(fmt) << "\n";
  }
  return 0;
}

}  // namespace

Action add_eval(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("eval", "evaluate every kernel at one state");
  cmd->add_option("robot", o->robot, "model file, or a bundled robot's name")->required();
  cmd->add_option("--q", o->q, "joint positions, comma-separated (rad or m)")->required();
  cmd->add_option("--qd", o->qd, "joint rates (default 0)");
  cmd->add_option("--qdd", o->qdd, "joint accelerations (default 0)");
  cmd->add_option("--tau", o->tau,
                  "joint torques (N m or N): also print the forward dynamics qdd(q, qd, tau)");
  add_param_option(*cmd, o->params);
  cmd->add_option("--only", o->only,
                  "print only these, comma-separated: q, qd, qdd, fk, R, J, Jgeo, Jdot, M, C, g, "
                  "tau, tau_f, T, V, forward_dynamics (with --tau), jacobian_hessian, "
                  "manipulability_gradient, frames");
  cmd->add_flag("--frames", o->frames,
                "also print every DH frame (origin and rotation in the base frame)");
  cmd->add_option("--backend", o->backend, "generated, numeric or kdl")
      ->check(CLI::IsMember({"generated", "numeric", "kdl"}));
  cmd->add_flag("--json", o->json, "print one JSON object");
  return [o] { return run_eval(*o); };
}

}  // namespace dhgen::cli
