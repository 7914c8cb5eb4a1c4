// dhgen energy ROBOT --from ... --to ... --time T [--path line|arc|halfsine ...]
// [--profile cycloidal|quintic|trapezoid] [--samples N] [--branch ...] [--power
// abs|signed|positive]
// [--json] [--out DIR]: a task-space motion, its joint motion and torques, power and energy
// (docs/methods.md §7; runtime/analysis/trajectory.hpp, energy.hpp). Also the options that
// `dhgen place` shares (MotionOptions).
#include "analysis/energy.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "analysis/ik.hpp"
#include "backends.hpp"
#include "cli.hpp"
#include "files.hpp"
#include "output/trajectory_files.hpp"
#include "text.hpp"

namespace dhgen::cli {

void add_motion_options(CLI::App& cmd, MotionOptions& o, int default_samples, bool time_required) {
  o.samples = default_samples;
  cmd.add_option("robot", o.robot, "model file, or a bundled robot's name")->required();
  auto* time =
      cmd.add_option("--time", o.time, "duration tf of the motion (s)")->check(positive_number);
  if (time_required) time->required();
  cmd.add_option("--profile", o.profile,
                 "timing s(t): cycloidal (the thesis's), quintic or trapezoid")
      ->check(CLI::IsMember({"cycloidal", "quintic", "trapezoid"}));
  cmd.add_option("--accel-time", o.accel_time,
                 "trapezoid: acceleration (and deceleration) time (s), at most tf/2");
  cmd.add_option(
      "--samples", o.samples,
      fmt::format("intervals N, even: the motion is sampled at N + 1 instants (default {})",
                  default_samples));
  cmd.add_option(
      "--branch", o.branch,
      "IK branch of the first path point: elbow-down/elbow-up (planar2r), left-up/left-down/"
      "right-up/right-down (puma3), numeric (default: the first the model has); later points "
      "continue it");
  cmd.add_option(
      "--start", o.start,
      "start configuration of numeric IK, comma-separated (every joint); it selects the branch "
      "(implies --branch numeric)");
  cmd.add_option(
      "--q", o.q,
      "joint positions, comma-separated (every joint): the joints outside --joints stay there; "
      "with --rows/--joints also the start of numeric IK");
  cmd.add_option("--rows", o.rows,
                 "task rows the path is given in, e.g. x,z (default: the model's task rows)");
  cmd.add_option(
      "--joints", o.joints,
      "joints that move, 1-based, e.g. 2,3 (default: all; the others stay where --q puts them, "
      "and only the moving joints' energy counts)");
  cmd.add_option(
         "--plane", o.plane,
         "three task rows: the plane of an arc, half-sine or placement, xy, xz or yz (default xy)")
      ->check(CLI::IsMember({"xy", "xz", "yz"}));
  cmd.add_option("--backend", o.backend, "generated, numeric or kdl")
      ->check(CLI::IsMember({"generated", "numeric", "kdl"}));
  add_param_option(cmd, o.params);
  cmd.add_option(
         "--power", o.power,
         "power model: abs = sum |tau_j qd_j| (the thesis's, default), signed (full regeneration), "
         "positive (no regeneration)")
      ->check(CLI::IsMember({"abs", "signed", "positive"}));
  cmd.add_option("--quadrature", o.quadrature, "simpson (default) or trapezoid")
      ->check(CLI::IsMember({"simpson", "trapezoid"}));
  cmd.add_option("--nullspace", o.nullspace,
                 "redundant task (fewer rows than moving joints): the null-space motion, "
                 "minimum-norm (default), joint-limits (away from the limits) or "
                 "manipulability (climbing w)")
      ->check(CLI::IsMember({"minimum-norm", "joint-limits", "manipulability"}));
}

MotionSetup resolve_motion(const MotionOptions& o) {
  MotionSetup s;
  s.model = load(o.robot, o.params);
  s.kernels = make_kernels(s.model, o.backend);
  const int n = s.kernels->dof();
  if (trajectory_bytes(static_cast<int>(s.model.task.size()), n, o.samples) > max_trajectory_bytes)
    throw std::runtime_error(fmt::format(
        "--samples {}: the motion's results would need {:.3g} GB, more than the {} GiB allowed",
        o.samples, trajectory_bytes(static_cast<int>(s.model.task.size()), n, o.samples) / 1e9,
        max_trajectory_bytes >> 30));
  TrajectoryOptions& t = s.trajectory;
  t.selection = make_selection(s.model, o.rows.empty() ? std::vector<int>{} : parse_axes(o.rows),
                               o.joints.empty() ? std::vector<int>{} : parse_joints(o.joints));
  for (int row : t.selection.rows) s.row_names.push_back(axis_name(s.model.task[row]));
  const bool full = static_cast<int>(t.selection.joints.size()) == n &&
                    t.selection.rows.size() == s.model.task.size();
  t.branch = full ? resolve_branch(s.model, o.branch, o.start) : o.branch;
  t.nullspace = *parse_nullspace(o.nullspace);
  if (!o.q.empty()) t.q = parse_vector(o.q, n, "--q");
  if (!o.start.empty()) {
    const Eigen::VectorXd start = parse_vector(o.start, n, "--start");
    if (t.q.size() == 0) t.q = start;
    for (int j : t.selection.joints) t.q[j] = start[j];
  }
  s.profile.kind = o.profile == "quintic"     ? ProfileKind::quintic
                   : o.profile == "trapezoid" ? ProfileKind::trapezoid
                                              : ProfileKind::cycloidal;
  s.profile.accel_time = o.accel_time;
  if (s.profile.kind == ProfileKind::trapezoid && o.accel_time <= 0)
    throw std::runtime_error("--profile trapezoid needs --accel-time (s, at most tf/2)");
  s.energy.power = *parse_power_model(o.power);
  s.energy.quadrature = o.quadrature == "trapezoid" ? Quadrature::trapezoid : Quadrature::simpson;
  const std::string plane = o.plane.empty() ? "xy" : o.plane;
  if (s.row_names.size() == 3) {
    s.plane_first = plane[0] - 'x';
    s.plane_second = plane[1] - 'x';
    s.normal.setZero();
    s.normal[3 - s.plane_first - s.plane_second] = s.plane_second - s.plane_first == 1 ? 1 : -1;
  } else if (!o.plane.empty()) {
    throw std::runtime_error(
        "--plane: only for three task rows; with two the plane is the rows' own");
  }
  return s;
}

void write_results(const std::filesystem::path& dir, const FileSet& files,
                   const std::vector<Figure>& figures) {
  FileSet placed;
  std::vector<std::string> written;
  for (const auto& [name, text] : files) {
    placed.emplace_back(dir / name, text);
    written.push_back(name.string());
  }
  write_files(placed);
  const std::vector<std::string> warnings = render_after_writing(figures, dir, written);
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  std::vector<std::string> names;
  for (const Figure& f : figures) names.push_back(f.name);
  const std::string drawn = join(names);
  std::cerr << "wrote " << join(written)
            << (warnings.empty() && !drawn.empty() ? " and figures (" + drawn + ")" : "") << " in "
            << dir.string() << "\n";
}

void add_path_options(CLI::App& cmd, PathOptions& o, bool required) {
  cmd.add_option("--path", o.path, "line (default), arc or halfsine (Diken's half-sine)")
      ->check(CLI::IsMember({"line", "arc", "halfsine"}));
  auto* from = cmd.add_option("--from", o.from, "start point on the task rows, comma-separated");
  if (required) from->required();
  cmd.add_option("--to", o.to, "end point (line, halfsine)");
  cmd.add_option("--centre", o.centre, "arc: centre of rotation, comma-separated");
  cmd.add_option("--angle", o.angle,
                 "arc: swept angle (rad), positive counter-clockwise in the plane");
  cmd.add_option("--amplitude", o.amplitude,
                 "halfsine: peak offset from the chord (m), positive to its left");
}

Motion make_motion(const PathOptions& o, const MotionSetup& s, const MotionOptions& timing) {
  const int rows = static_cast<int>(s.row_names.size());
  const std::string row_text = "task rows " + std::to_string(rows);
  if (o.from.empty()) throw std::runtime_error("--from: the motion needs its start point");
  if (!(timing.time > 0)) throw std::runtime_error("--time: the motion needs its duration (s)");
  Motion motion;
  motion.path.kind = o.path == "arc"        ? PathKind::arc
                     : o.path == "halfsine" ? PathKind::halfsine
                                            : PathKind::line;
  motion.path.from = parse_vector(o.from, rows, "--from (" + row_text + ")");
  if (motion.path.kind == PathKind::arc) {
    if (o.centre.empty()) throw std::runtime_error("--path arc needs --centre and --angle");
    if (!o.to.empty())
      throw std::runtime_error(
          "--to: an arc ends where --angle takes it; give --centre and --angle");
    motion.path.centre = parse_vector(o.centre, rows, "--centre (" + row_text + ")");
    motion.path.angle = o.angle;
  } else {
    if (o.to.empty()) throw std::runtime_error("--path " + o.path + " needs --to");
    motion.path.to = parse_vector(o.to, rows, "--to (" + row_text + ")");
  }
  motion.path.amplitude = o.amplitude;
  motion.path.normal = s.normal;
  motion.profile = s.profile;
  motion.duration = timing.time;
  motion.samples = timing.samples;
  return motion;
}

namespace {

struct Options {
  MotionOptions motion;
  PathOptions path;
  std::string out;
  bool json = false, no_figures = false;
};

std::string numbers(const Eigen::VectorXd& v) { return "[" + join_numbers(v) + "]"; }

bool all_revolute(const Model& model) {
  return std::all_of(model.links.begin(), model.links.end(),
                     [](const Link& l) { return l.joint != JointType::prismatic; });
}

void print_report(const MotionSetup& s, const Trajectory& tr, const EnergyReport& e) {
  std::vector<std::string> joints;
  for (int j : tr.selection.joints) joints.push_back(std::to_string(j + 1));
  std::cout << fmt::format("{} ({} backend); task rows {}; moving joints {}; IK branch {}\n",
                           s.model.name, s.kernels->backend(), join(s.row_names), join(joints),
                           tr.branch);
  std::cout << fmt::format(
      "{} from {} m to {} m, {} profile, tf = {:.6g} s, N = {} (docs/methods.md §7)\n",
      to_string(tr.motion.path.kind), numbers(tr.u.col(0)), numbers(tr.u.col(tr.samples())),
      to_string(tr.motion.profile.kind), tr.motion.duration, tr.samples());
  if (tr.redundancy > 0)
    std::cout << fmt::format(
        "redundant task: {} redundant degree{} of freedom; closed-loop resolved rates qd = J+ (ud "
        "+ K e) + (I - J+ J) z with K = {:.6g}/s and z {}, q by fourth-order Runge-Kutta; "
        "largest |e| = {:.3g} m (docs/methods.md §7)\n",
        tr.redundancy, tr.redundancy == 1 ? "" : "s", tr.feedback_gain, to_string(tr.nullspace),
        tr.tracking_error);
  std::cout << fmt::format("  q from {} to {} {}\n", numbers(tr.q.col(0)),
                           numbers(tr.q.col(tr.samples())),
                           all_revolute(s.model) ? "rad" : "(rad or m)");
  std::cout << fmt::format("energy, power model {} ({} rule)\n", to_string(e.power),
                           to_string(e.quadrature));
  std::cout << fmt::format("  {:<30}{} J\n", "E per joint", numbers(e.E_joint));
  std::cout << fmt::format("  {:<30}{:.6g} J\n", "E", e.E);
  std::cout << fmt::format("  {:<30}{} J  /  {} J\n", "static / inertial part alone",
                           numbers(e.E_static_joint), numbers(e.E_inertial_joint));
  std::cout << fmt::format("  {:<30}{:.6g} W   (per joint {})\n", "peak power", e.peak_power,
                           numbers(e.peak_power_joint));
  const std::string torque = all_revolute(s.model) ? "N m" : "N m or N";
  std::cout << fmt::format("  {:<30}{} {}\n", "peak |tau|", numbers(e.peak_torque), torque);
  std::cout << fmt::format("  {:<30}{} {}  /  {} {}\n", "rms static / inertial tau",
                           numbers(e.rms_static_torque), torque, numbers(e.rms_inertial_torque),
                           torque);
  std::cout << "averages over the motion\n";
  std::cout << fmt::format("  {:<30}{:.6g}   (1/mean = {:.6g}; dimensionless)\n", "kappa_r mean",
                           e.kappa_r_mean, e.kappa_mean);
  std::cout << fmt::format("  {:<30}{:.6g}   (1/mean = {:.6g})\n", "kappa^a_r mean",
                           e.kappa_a_r_mean, e.kappa_a_mean);
  std::cout << fmt::format("  {:<30}{:.6g} rad/s\n", "omega mean |qd|", e.omega_mean);
  std::cout << fmt::format("  {:<30}{:.6g} rad/s^2\n", "alpha mean |qdd|", e.alpha_mean);
  std::cout << fmt::format("friction loss (motors and gears): {:.9g} J  (per joint {} J)\n",
                           e.friction_loss, numbers(e.friction_loss_joint));
  std::cout << fmt::format(
      "energy balance: signed E = {:.9g} J, dT + dV + friction loss = {:.9g} J, residual {:.3g} "
      "J\n",
      e.E_signed, e.delta_T + e.delta_V + e.friction_loss, e.energy_balance_residual);
}

int run_energy(const Options& o) {
  const MotionSetup s = resolve_motion(o.motion);
  const Motion motion = make_motion(o.path, s, o.motion);
  const Trajectory tr = trajectory(s.model, *s.kernels, motion, s.trajectory);
  const EnergyReport e = energy(tr, s.energy);
  const nlohmann::json json = energy_json(e, tr);
  if (o.json)
    std::cout << json_text(json) << "\n";
  else
    print_report(s, tr, e);
  if (o.out.empty()) return 0;
  write_results(o.out,
                {{"trajectory.csv", trajectory_table(tr, s.energy.power).text()},
                 {"energy.json", json_text(json) + "\n"}},
                o.no_figures
                    ? std::vector<Figure>{}
                    : trajectory_figures(tr, "trajectory.csv",
                                         s.model.name + " " + to_string(motion.path.kind)));
  return 0;
}

}  // namespace

Action add_energy(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "energy", "a task-space motion: joint motion, torque split, power and energy");
  add_motion_options(*cmd, o->motion, 2000);
  add_path_options(*cmd, o->path, true);
  cmd->add_flag("--json", o->json, "print one JSON object");
  cmd->add_option("--out", o->out, "folder for trajectory.csv, energy.json and the figures");
  cmd->add_flag("--no-figures", o->no_figures, "with --out: write the CSV and JSON only");
  return [o] { return run_energy(*o); };
}

}  // namespace dhgen::cli
