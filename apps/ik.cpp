// dhgen ik ROBOT (--pose x,y,z,roll,pitch,yaw | --point ...) [--seeds N] [--backend ...]
// [--json]: every inverse-kinematics branch that multi-start damped least squares finds
// (docs/methods.md §3; runtime/analysis/ik.hpp ik_branches).
#include "analysis/ik.hpp"

#include <fmt/format.h>

#include <iostream>

#include "analysis/ik_closed.hpp"
#include "backends.hpp"
#include "cli.hpp"
#include "ik_redundant.hpp"
#include "text.hpp"

namespace dhgen::cli {
namespace {

using nlohmann::json;

struct Options {
  std::string robot, pose, point, backend = "generated";
  std::string method;  // --method: closed, numeric; empty: closed where the arm has one
  std::vector<std::string> params;  // --param name=value
  int seeds = 64;
  std::optional<double> arm_angle;  // --arm-angle: psi of an S-R-S arm (rad)
  bool json = false;
};

std::string bracketed(const Eigen::VectorXd& v) {
  std::string s;
  for (int i = 0; i < v.size(); ++i) s += fmt::format("{}{:.10g}", i ? ", " : "", v(i) + 0.0);
  return "[" + s + "]";
}

json solution_json(const IkSolution& s, bool pose) {
  json out = {{"q", to_json(s.q)},
              {"converged", s.converged},
              {"residual", s.residual},
              {"iterations", s.iterations},
              {"min_singular_value", s.min_singular_value},
              {"near_singular", s.near_singular}};
  if (pose) out["rotation_error"] = s.rotation_error;
  if (!s.branch.empty() && s.branch != "numeric") out["branch"] = s.branch;
  return out;
}

std::string solution_text(const IkSolution& s, bool pose) {
  std::string line =
      fmt::format("q = {}\n      position error {:.3g} m", bracketed(s.q), s.residual);
  if (pose) line += fmt::format(", orientation error {:.3g} rad", s.rotation_error);
  line +=
      fmt::format(", {}, {} iterations", s.converged ? "converged" : "NOT converged", s.iterations);
  if (s.near_singular)
    line += fmt::format(", near-singular (sigma_min = {:.3g})", s.min_singular_value);
  if (s.branch != "numeric" && !s.branch.empty()) line += "\n      branch: " + s.branch;
  return line;
}

/// The robot, the backend and the target, as JSON.
json target_json(const Model& model, const Kernels& kernels, bool pose, const IkGoal& goal,
                 const Eigen::VectorXd& given) {
  json out = {{"robot", model.name}, {"backend", kernels.backend()}};
  if (pose) {
    out["pose"] = {{"position", to_json(Eigen::VectorXd(given.head<3>()))},
                   {"rpy", to_json(Eigen::VectorXd(given.tail<3>()))},
                   {"rotation", to_json_rows(*goal.rotation)}};
  } else {
    out["point"] = to_json(given);
    std::vector<std::string> names;
    for (int t : model.task) names.push_back(axis_name(t));
    out["rows"] = names;
  }
  return out;
}

/// The first lines of the text: the robot, the backend and the target.
std::string target_text(const Model& model, const Kernels& kernels, bool pose,
                        const Eigen::VectorXd& given, const std::string& rows) {
  std::string out =
      fmt::format("{} ({} backend): inverse kinematics to ", model.name, kernels.backend());
  if (pose)
    return out + fmt::format(
                     "the pose x, y, z = {} m, roll, pitch, yaw = {} rad\n"
                     "(R = Rz(yaw) Ry(pitch) Rx(roll), fixed base axes)\n",
                     bracketed(given.head<3>()), bracketed(given.tail<3>()));
  return out + fmt::format("the point ({}) = {} m\n", rows, bracketed(given));
}

/// `dhgen ik --json`: the target, the method and every solution (or why there is none).
int print_json(const Model& model, const Kernels& kernels, bool pose, bool closed,
               const IkGoal& goal, const Eigen::VectorXd& given, const ClosedIkResult& c,
               const IkBranches& b) {
  json out = target_json(model, kernels, pose, goal, given);
  // the KDL backend's inverse_kinematics is its LMA search, not a closed form (kdl_ik.cpp)
  out["method"] = !closed ? "numeric" : kernels.backend() == "kdl" ? "kdl" : "closed";
  out["seeds"] = b.seeds;
  out["redundancy"] = std::max(0, kernels.dof() - (pose ? 6 : static_cast<int>(model.task.size())));
  if (closed && b.solutions.empty())
    out["no_solution"] = c.unreachable ? json{{"outside_workspace_m", c.distance}}
                                       : json{{"beyond_joint_limits", true}};
  json solutions = json::array();
  for (const IkSolution& s : b.solutions) solutions.push_back(solution_json(s, pose));
  out["solutions"] = solutions;
  if (b.solutions.empty() && !closed) out["best"] = solution_json(b.best, pose);
  std::cout << json_text(out) << "\n";
  return b.solutions.empty() ? 1 : 0;
}

/// --method: closed (an error where the arm has none), numeric, or by default closed for a pose
/// where the kernels have it.
bool use_closed_form(const Options& o, const Kernels& kernels, const Model& model, bool pose) {
  if (o.method == "numeric") return false;
  if (o.method.empty()) return pose && kernels.has_inverse_kinematics();
  if (!kernels.has_inverse_kinematics())
    throw std::runtime_error("--method closed: " + model.name + " on the " + kernels.backend() +
                             " backend: inverse kinematics " + kernels.ik_structure());
  if (!pose && !closed_form_of_point(kernels))
    throw std::runtime_error("--method closed: needs --pose (a full pose)");
  if (pose && closed_form_of_point(kernels))
    throw std::runtime_error("--method closed: " + model.name + " is task-reduced: give --point");
  return true;
}

int run_ik(const Options& o) {
  const Model model = load(o.robot, o.params);
  const auto kernels = make_kernels(model, o.backend);
  const bool pose = !o.pose.empty();
  IkGoal goal;
  Eigen::VectorXd given;
  std::string rows;
  if (pose) {
    given = parse_vector(o.pose, 6, "--pose (x, y, z in m, roll, pitch, yaw in rad)");
    goal = pose_goal(given.head<3>(), rpy_rotation(given[3], given[4], given[5]));
  } else {
    std::vector<std::string> names;
    for (int t : model.task) names.push_back(axis_name(t));
    rows = join(names);
    try {
      goal = point_goal(model, Eigen::VectorXd());
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("--point: ") + e.what());
    }
    goal.position = parse_vector(o.point, static_cast<int>(model.task.size()),
                                 "--point (task rows " + rows + ")");
    given = goal.position;
  }
  if (o.arm_angle && (!pose || !o.method.empty()))
    throw std::runtime_error("--arm-angle: needs --pose (and no --method)");
  // docs/methods.md §3, redundant arms: classes for one degree of redundancy; with more, the
  // self-motion is not one curve, and the multi-start list below is what there is.
  if (pose && kernels->dof() == 7 && o.method.empty())
    return print_redundant(ik_redundant(model, *kernels, goal, o.arm_angle, o.seeds), o.arm_angle,
                           target_text(model, *kernels, pose, given, rows),
                           target_json(model, *kernels, pose, goal, given), o.json);
  const bool closed = use_closed_form(o, *kernels, model, pose);
  const ClosedIkResult c = closed ? ik_closed(*kernels, goal) : ClosedIkResult{};
  const IkBranches b = closed ? c.branches : ik_branches(model, *kernels, goal, o.seeds);
  if (o.json) return print_json(model, *kernels, pose, closed, goal, given, c, b);
  std::cout << target_text(model, *kernels, pose, given, rows);
  if (closed) {
    std::cout << "inverse kinematics " << kernels->ik_structure()
              << "; every branch within the joint limits\n";
    if (b.solutions.empty()) {
      std::cout << (c.unreachable ? fmt::format("no solution: the wrist centre lies {:.6g} m "
                                                "outside the workspace\n",
                                                c.distance)
                                  : "no solution within the joint limits\n");
      return 1;
    }
  } else {
    std::cout << fmt::format(
        "{} deterministic seeds, damped least squares within the joint limits of the model\n",
        b.seeds);
    const int redundancy = kernels->dof() - (pose ? 6 : static_cast<int>(model.task.size()));
    if (redundancy > 0)
      std::cout << fmt::format(
          "redundant: {} degree{} of freedom more than the target's rows: the solutions below "
          "are points of self-motions, not branches\n",
          redundancy, redundancy == 1 ? "" : "s");
  }
  if (b.solutions.empty()) {
    std::cout << "no solution: no descent converged (the target may be outside the workspace "
                 "or beyond the joint limits); the best point found:\n  "
              << solution_text(b.best, pose) << "\n";
    return 1;
  }
  std::cout << fmt::format("{} distinct solution{} (revolute joints modulo 2 pi):\n",
                           b.solutions.size(), b.solutions.size() == 1 ? "" : "s");
  for (std::size_t i = 0; i < b.solutions.size(); ++i)
    std::cout << fmt::format("  {}  {}\n", i + 1, solution_text(b.solutions[i], pose));
  return 0;
}

}  // namespace

Action add_ik(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd =
      app.add_subcommand("ik",
                         "every inverse-kinematics solution branch found for a pose or a point "
                         "(exit code 1: no solution)");
  cmd->add_option("robot", o->robot, "model file, or a bundled robot's name")->required();
  auto* pose = cmd->add_option(
      "--pose", o->pose,
      "end-point pose x,y,z,roll,pitch,yaw: position in m (base frame) and orientation "
      "R = Rz(yaw) Ry(pitch) Rx(roll) in rad (roll about the base x axis, then pitch about y, "
      "then yaw about z: fixed axes, as URDF's rpy)");
  auto* point =
      cmd->add_option("--point", o->point,
                      "end point on the model's task rows, comma-separated (position rows only)");
  pose->excludes(point);
  point->excludes(pose);
  cmd->add_option("--seeds", o->seeds,
                  "starts of the multi-start search: the numeric branch's default start, then "
                  "fixed-seed random configurations within the joint limits (default 64)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--backend", o->backend, "generated, numeric or kdl")
      ->check(CLI::IsMember({"generated", "numeric", "kdl"}));
  cmd->add_option("--method", o->method,
                  "closed: the generated closed form, every branch (the default for --pose where "
                  "`dhgen generate` derived one); numeric: damped least squares from --seeds "
                  "starts")
      ->check(CLI::IsMember({"closed", "numeric"}));
  cmd->add_option("--arm-angle", o->arm_angle,
                  "a shoulder-elbow-wrist arm of 7 joints: the arm angle psi (rad) of the elbow's "
                  "plane about the shoulder-wrist line, from the plane of that line and axis 1 "
                  "(docs/methods.md §3); one solution per configuration class at that psi");
  add_param_option(*cmd, o->params);
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->callback([cmd] {
    if (cmd->count("--pose") + cmd->count("--point") == 0)
      throw CLI::RequiredError("one of --pose and --point");
  });
  return [o] { return run_ik(*o); };
}

}  // namespace dhgen::cli
