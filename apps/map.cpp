// dhgen map ROBOT --radii r0:rf:n --angles n|phi0:phif:n [--plane xy|xz|yz] [--origin x,y,z]
// [--branch ...|--start ...] [--rows ...] [--joints ...] [--q ...] [--backend ...] [--threads N]
// [--fit-degree d] [--no-figures] [--no-csv] --out DIR: workspace maps over a polar grid
// (docs/methods.md §5 "Workspace maps", §6; runtime/analysis/map.hpp).
#include "analysis/map.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "backends.hpp"
#include "cli.hpp"
#include "files.hpp"
#include "output/figures.hpp"
#include "output/map_output.hpp"

namespace dhgen::cli {
namespace {

struct Options {
  std::string robot, radii, angles, plane = "xy", origin, branch, start, rows, joints, q, out;
  std::string backend = "generated";
  std::vector<std::string> params;  // --param name=value
  int threads = 0, fit_degree = 6;
  bool no_figures = false, no_csv = false;
};

/// The command as given (options in a fixed order; the thread count, which does not change the
/// output, is left out so that map.json does not depend on it).
std::string command_line(const Options& o) {
  std::string s = "dhgen map " + o.robot + " --radii " + o.radii + " --angles " + o.angles +
                  " --plane " + o.plane;
  const std::pair<const char*, const std::string*> optional[] = {
      {"--origin", &o.origin}, {"--branch", &o.branch}, {"--start", &o.start},
      {"--rows", &o.rows},     {"--joints", &o.joints}, {"--q", &o.q}};
  for (const auto& [name, value] : optional)
    if (!value->empty()) s += std::string(" ") + name + " " + *value;
  for (const std::string& p : o.params) s += " --param " + p;
  s += " --backend " + o.backend + " --fit-degree " + std::to_string(o.fit_degree);
  if (o.no_figures) s += " --no-figures";
  if (o.no_csv) s += " --no-csv";
  return s + " --out " + o.out;
}

int run_map(const Options& o) {
  const auto started = std::chrono::steady_clock::now();
  const Model model = load(o.robot, o.params);
  const auto kernels = make_kernels(model, o.backend);
  MapOptions options;
  parse_radii(o.radii, options.grid);
  parse_angles(o.angles, options.grid);
  options.grid.plane = parse_plane(o.plane);
  if (!o.origin.empty()) options.grid.origin = parse_vector(o.origin, 3, "--origin");
  validate_grid(options.grid);
  options.branch = resolve_branch(model, o.branch, o.start);
  if (!o.start.empty()) options.start = parse_vector(o.start, kernels->dof(), "--start");
  if (!o.rows.empty()) options.axes = parse_axes(o.rows);
  if (!o.joints.empty()) options.joints = parse_joints(o.joints);
  if (!o.q.empty()) options.arm_q = parse_vector(o.q, kernels->dof(), "--q");
  options.fit_degree = o.fit_degree;
  options.threads = o.threads;
  options.keep_points = !o.no_csv || !o.no_figures;
  const bool terminal = isatty(fileno(stderr));
  if (terminal && options.grid.points() >= 10000)
    options.progress = [last = std::chrono::steady_clock::time_point()](long done,
                                                                        long total) mutable {
      const auto now = std::chrono::steady_clock::now();
      if (now - last < std::chrono::milliseconds(200) && done < total) return;
      last = now;
      std::cerr << fmt::format("\rmap: {}/{} points ({:.0f} %)", done, total, 100.0 * done / total)
                << std::flush;
    };
  const MapResult result = workspace_map(model, *kernels, options);
  if (options.progress) std::cerr << "\r\033[K";

  MapOutputOptions out;
  out.csv = !o.no_csv;
  out.figures = !o.no_figures;
  out.command_line = command_line(o);
  out.sha256 = model.sha256;
  std::vector<Figure> figures;
  const FileSet files = map_files(result, out, o.out, figures);
  write_files(files);
  std::vector<std::string> written;
  for (const auto& file : files) written.push_back(file.first.filename().string());
  std::vector<std::string> warnings = render_after_writing(figures, o.out, written);

  std::cout << map_summary(result);
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cerr << fmt::format(
      "map: {} points ({} reachable, {} singular) in {:.3g} s ({:.3g} s for the points on {} "
      "thread{}); "
      "written to {}\n",
      result.grid.points(), result.reachable, result.singular, seconds, result.seconds,
      result.threads, result.threads == 1 ? "" : "s", o.out);
  return 0;
}

}  // namespace

Action add_map(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd =
      app.add_subcommand("map",
                         "velocity/acceleration ellipse, conditioning, DCI and static-torque maps "
                         "over a polar grid, with fits and invariance spreads");
  cmd->add_option("robot", o->robot, "model file, or a bundled robot's name")->required();
  cmd->add_option("--radii", o->radii, "radii r0:rf:n about --origin (m), both ends included")
      ->required();
  cmd->add_option("--angles", o->angles,
                  "n angles over [0, 2 pi), or phi0:phif:n (rad), both ends included")
      ->required();
  cmd->add_option("--plane", o->plane, "plane of the grid: xy, xz or yz (default xy)");
  cmd->add_option("--origin", o->origin,
                  "centre of the grid x,y,z (m; default the base origin); "
                  "the third coordinate of every point is the origin's");
  cmd->add_option("--branch", o->branch,
                  "IK branch: elbow-down/elbow-up (planar2r), left-up/left-down/"
                  "right-up/right-down (puma3), numeric (default: the first the model has)");
  cmd->add_option(
      "--start", o->start,
      "start configuration of numeric IK at every point, comma-separated (every joint); "
      "it selects the branch (implies --branch numeric)");
  cmd->add_option("--backend", o->backend, "generated, numeric or kdl")
      ->check(CLI::IsMember({"generated", "numeric", "kdl"}));
  cmd->add_option("--rows", o->rows,
                  "task rows to keep, e.g. x,z (default: the model's task rows)");
  cmd->add_option(
      "--joints", o->joints,
      "joints that move, 1-based, e.g. 2,3 (default: all; the others stay where IK puts them)");
  cmd->add_option("--q", o->q,
                  "joint positions of the arm drawn in the figures, comma-separated (every joint; "
                  "default: the IK solution at the middle radius on phi = 0)");
  add_param_option(*cmd, o->params);
  cmd->add_option("--threads", o->threads,
                  "threads (default 0: every core); the output does not depend on it")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--fit-degree", o->fit_degree,
                  "degree of the polynomial fits against r (default 6)")
      ->check(CLI::Range(0, 20));
  cmd->add_flag("--no-figures", o->no_figures, "do not draw figures");
  cmd->add_flag("--no-csv", o->no_csv, "do not write map.csv (map.json is always written)");
  cmd->add_option("--out", o->out, "output folder")->required();
  return [o] { return run_map(*o); };
}

}  // namespace dhgen::cli
