// dhgen sweep ROBOT --param NAME=lo:hi:n [--param ...] --metric kappa_r_max|kappa_r_mean|w_mean|
// dci_mean|area|energy [--threshold t] (map metrics: --radii --angles [--plane --origin];
// energy: the task as `dhgen energy` takes it) [--threads N] [--json] --out DIR: a metric over a
// grid of model parameters (docs/methods.md §9; runtime/analysis/sweep.hpp).
#include "analysis/sweep.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "backends.hpp"
#include "cli.hpp"
#include "output/sweep_output.hpp"

namespace dhgen::cli {
namespace {

struct Options {
  MotionOptions motion;  // robot, --param, --branch, --start, --rows, --joints, --plane, ...
  PathOptions path;      // energy
  std::string metric, radii, angles, origin, out;
  double threshold = 0.5;
  int threads = 0;
  bool json = false, no_figures = false;
};

/// The command as given, options in a fixed order (the thread count, which does not change
/// the output, left out).
std::string command_line(const Options& o) {
  const MotionOptions& m = o.motion;
  std::string s = "dhgen sweep " + m.robot;
  for (const std::string& p : m.params) s += " --param " + p;
  s += " --metric " + o.metric;
  if (o.metric == "area") s += " --threshold " + fmt::format("{}", o.threshold);
  const std::pair<const char*, std::string> text[] = {
      {"--radii", o.radii},   {"--angles", o.angles}, {"--plane", m.plane},
      {"--origin", o.origin}, {"--branch", m.branch}, {"--start", m.start},
      {"--rows", m.rows},     {"--joints", m.joints}, {"--q", m.q}};
  for (const auto& [name, value] : text)
    if (!value.empty()) s += std::string(" ") + name + " " + value;
  if (o.metric == "energy") {
    const PathOptions& p = o.path;
    s += " --path " + p.path + " --from " + p.from;
    if (!p.to.empty()) s += " --to " + p.to;
    if (!p.centre.empty()) s += fmt::format(" --centre {} --angle {}", p.centre, p.angle);
    if (p.amplitude != 0) s += fmt::format(" --amplitude {}", p.amplitude);
    s += fmt::format(" --time {} --profile {} --samples {} --power {} --quadrature {}", m.time,
                     m.profile, m.samples, m.power, m.quadrature);
    if (m.accel_time != 0) s += fmt::format(" --accel-time {}", m.accel_time);
  }
  return s + " --backend " + m.backend + " --out " + o.out;
}

/// --param NAME=lo:hi:n are the swept axes; NAME=value fixes a parameter as in every command.
std::vector<SweepAxis> split_params(const std::vector<std::string>& params,
                                    std::vector<std::string>& fixed) {
  std::vector<SweepAxis> axes;
  for (const std::string& p : params) {
    if (p.find(':') == std::string::npos)
      fixed.push_back(p);
    else
      axes.push_back(parse_sweep_axis(p));
  }
  return axes;
}

void print_summary(const SweepResult& r) {
  std::cout << fmt::format("{}: {} over {} grid points ({} failed), best = {} of the values\n",
                           r.robot, to_string(r.metric), r.points.size(), r.failed,
                           maximised(r.metric) ? "the largest" : "the smallest");
  if (!r.best) {
    std::cout << "no grid point could be evaluated\n";
    return;
  }
  const SweepPoint& b = r.points[*r.best];
  std::string at;
  const std::vector<int> i = r.indices(*r.best);
  for (std::size_t a = 0; a < i.size(); ++a)
    at += fmt::format("{}{} = {:.9g}", a ? ", " : "", r.axes[a].name, r.axes[a].value(i[a]));
  const std::string unit = sweep_unit(r.metric);  // "1": a dimensionless index
  std::cout << fmt::format("best {} = {:.9g}{} at {}\n", to_string(r.metric), b.value,
                           unit == "1" ? "" : " " + unit, at);
  if (r.metric == SweepMetric::kappa_r_max) {
    std::string q;
    for (int j = 0; j < b.q.size(); ++j) q += fmt::format("{}{:.9g}", j ? ", " : "", b.q[j]);
    std::cout << fmt::format("  at r = {:.9g} m, phi = {:.9g} rad of the map's plane, q = [{}]\n",
                             b.r, b.phi, q);
  }
}

int run_sweep(const Options& o) {
  const auto metric = parse_sweep_metric(o.metric);
  if (!metric) throw std::runtime_error("--metric: unknown metric '" + o.metric + "'");
  SweepOptions options;
  options.metric = *metric;
  options.threshold = o.threshold;
  options.threads = o.threads;
  MotionOptions fixed = o.motion;
  fixed.params.clear();
  options.axes = split_params(o.motion.params, fixed.params);
  Model model;
  std::unique_ptr<Kernels> kernels;
  if (*metric == SweepMetric::energy) {
    MotionSetup s = resolve_motion(fixed);
    options.motion = make_motion(o.path, s, fixed);
    options.trajectory = s.trajectory;
    options.energy = s.energy;
    model = std::move(s.model);
    kernels = std::move(s.kernels);
  } else {
    if (o.radii.empty() || o.angles.empty())
      throw std::runtime_error("--metric " + o.metric + ": give the map's --radii and --angles");
    model = load(fixed.robot, fixed.params);
    kernels = make_kernels(model, fixed.backend);
    MapGrid& grid = options.map.grid;
    parse_radii(o.radii, grid);
    parse_angles(o.angles, grid);
    grid.plane = parse_plane(fixed.plane.empty() ? "xy" : fixed.plane);
    if (!o.origin.empty()) grid.origin = parse_vector(o.origin, 3, "--origin");
    options.map.branch = resolve_branch(model, fixed.branch, fixed.start);
    if (!fixed.start.empty())
      options.map.start = parse_vector(fixed.start, kernels->dof(), "--start");
    if (!fixed.rows.empty()) options.map.axes = parse_axes(fixed.rows);
    if (!fixed.joints.empty()) options.map.joints = parse_joints(fixed.joints);
  }
  if (isatty(fileno(stderr)))
    options.progress = [last = std::chrono::steady_clock::time_point()](long done,
                                                                        long total) mutable {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::milliseconds(200) && done < total) return;
      last = now;
      const int bar = static_cast<int>(30 * done / total);
      std::cerr << fmt::format("\rsweep [{:<30}] {}/{} grid points", std::string(bar, '#'), done,
                               total)
                << std::flush;
    };
  const SweepResult result = sweep(model, *kernels, options);
  if (options.progress) std::cerr << "\r\033[K";

  const nlohmann::json json = sweep_json(result, command_line(o), model.sha256);
  if (o.json)
    std::cout << json_text(json) << "\n";
  else
    print_summary(result);
  write_results(o.out,
                {{"sweep.csv", sweep_table(result).text()}, {"sweep.json", json_text(json) + "\n"}},
                o.no_figures ? std::vector<Figure>{} : sweep_figures(result, "sweep.csv"));
  const SweepTiming& t = result.timing;
  std::cerr << fmt::format(
      "sweep: {} grid points ({} failed) in {:.3g} s on {} thread{}; time summed over threads: "
      "models {:.3g} s, map "
      "points {:.3g} s, maps' boundaries and fits {:.3g} s, metric {:.3g} s, motions {:.3g} s\n",
      result.points.size(), result.failed, result.seconds, result.threads,
      result.threads == 1 ? "" : "s", t.models, t.map_points, t.map_rest, t.reduce, t.motions);
  return 0;
}

}  // namespace

Action add_sweep(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "sweep", "a workspace or energy metric over a grid of model parameters (design study)");
  add_motion_options(*cmd, o->motion, 200, false);
  cmd->get_option("--param")->description(
      "a swept parameter NAME=lo:hi:n (n values, both ends; 1 to 3 of them), or NAME=value to "
      "fix one (repeatable)");
  cmd->add_option("--metric", o->metric,
                  "kappa_r_max, kappa_r_mean, w_mean, dci_mean, area (with --threshold) or "
                  "energy (of the motion given by --path, --from, ... --time)")
      ->required()
      ->check(
          CLI::IsMember({"kappa_r_max", "kappa_r_mean", "w_mean", "dci_mean", "area", "energy"}));
  cmd->add_option("--threshold", o->threshold,
                  "area: the kappa_r a point needs to count (default 0.5)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--radii", o->radii, "map metrics: radii r0:rf:n, as `dhgen map` takes them");
  cmd->add_option("--angles", o->angles, "map metrics: n or phi0:phif:n, as `dhgen map`");
  cmd->add_option("--origin", o->origin, "map metrics: centre of the grid x,y,z (m)");
  add_path_options(*cmd, o->path, false);
  cmd->add_option("--threads", o->threads,
                  "threads (default 0: every core); the output does not depend on it")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--json", o->json, "print sweep.json");
  cmd->add_flag("--no-figures", o->no_figures, "write sweep.csv and sweep.json only");
  cmd->add_option("--out", o->out, "output folder")->required();
  return [o] { return run_sweep(*o); };
}

}  // namespace dhgen::cli
