// dhgen optimise ROBOT --from ... --to ... --time T [--path line|halfsine] --vary NAME=lo:hi
// [--vary ...] [--objective E|peak_torque|-w_mean|weighted:k] [--method bobyqa|cobyla]
// [--starts N] [--tolerance t] [--json] [--out DIR]: the least-cost motion of a family by NLopt
// (docs/methods.md §9; runtime/analysis/optimise.hpp).
#include "analysis/optimise.hpp"

#include <fmt/format.h>

#include <iostream>

#include "backends.hpp"
#include "cli.hpp"
#include "output/csv.hpp"
#include "output/trajectory_files.hpp"

namespace dhgen::cli {
namespace {

struct Options {
  MotionOptions motion;
  PathOptions path;
  std::vector<std::string> vary;
  std::string objective = "E", method = "bobyqa", out;
  int starts = 4, max_evaluations = 400, threads = 0;
  double tolerance = 1e-6;
  bool json = false, no_figures = false;
};

nlohmann::json evaluation_json(const OptimiseResult& r, const Evaluation& e) {
  nlohmann::json vars = nlohmann::json::object();
  for (std::size_t i = 0; i < r.variables.size(); ++i) vars[r.variables[i].name] = e.vars[i];
  return {{"vars", vars},
          {"objective", e.objective},
          {"E", e.E},
          {"peak_torque", e.peak_torque},
          {"w_mean", e.w_mean}};
}

/// history.csv: every evaluation in order, with the best feasible objective so far.
CsvTable history_table(const OptimiseResult& r) {
  std::vector<std::string> columns = {"evaluation", "start"};
  for (const OptimiseVariable& v : r.variables) columns.push_back(v.name);
  for (const char* c : {"ok", "objective", "best", "E", "peak_torque", "w_mean"})
    columns.push_back(c);
  CsvTable table(columns);
  double best = r.start.objective;
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    const Evaluation& e = r.history[i];
    if (e.ok) best = std::min(best, e.objective);
    table.row().add(static_cast<double>(i + 1)).add(static_cast<double>(e.start + 1));
    for (double x : e.vars) table.add(x);
    table.add(e.ok).add(e.objective).add(best).add(e.E).add(e.peak_torque).add(e.w_mean);
  }
  return table;
}

Figure convergence_figure(const OptimiseResult& r, const std::string& robot) {
  const int objective = static_cast<int>(r.variables.size()) + 4;
  return {
      "convergence",
      fmt::format("set termoption noenhanced\nset datafile separator ','\nset grid\n"
                  "set key below\nset title {}\nset xlabel 'evaluation'\nset ylabel {}\n"
                  "plot 'history.csv' using 1:(${} == 1 ? ${} : 1/0) skip 1 with points pt 7 "
                  "ps 0.5 title 'objective at each evaluation (starts one after another)', "
                  "'history.csv' using 1:{} skip 1 with lines lw 2 title 'best so far'\n",
                  gnuplot_string(robot + ": convergence, " + to_string(r.objective)),
                  gnuplot_string(to_string(r.objective)), objective - 1, objective, objective + 1),
      {"history.csv"}};
}

int run_optimise(const Options& o) {
  const MotionSetup s = resolve_motion(o.motion);
  OptimiseOptions options;
  options.motion = make_motion(o.path, s, o.motion);
  options.trajectory = s.trajectory;
  options.energy = s.energy;
  options.plane_first = s.plane_first;
  options.plane_second = s.plane_second;
  for (const std::string& v : o.vary) options.variables.push_back(parse_optimise_variable(v));
  options.objective = parse_objective(o.objective);
  options.method = o.method == "cobyla" ? OptimiseMethod::cobyla : OptimiseMethod::bobyqa;
  options.starts = o.starts;
  options.tolerance = o.tolerance;
  options.max_evaluations = o.max_evaluations;
  options.threads = o.threads;
  const OptimiseResult r = optimise(s.model, *s.kernels, options);

  std::vector<std::string> stops;
  for (std::size_t i = 0; i < r.stops.size(); ++i)
    stops.push_back(fmt::format("start {}: {}", i + 1, r.stops[i]));
  nlohmann::json variables = nlohmann::json::array();
  for (const OptimiseVariable& v : r.variables)
    variables.push_back({{"name", v.name}, {"lo", v.lo}, {"hi", v.hi}});
  const std::unique_ptr<Kernels> kernels = make_kernels(r.best_model, s.kernels->backend());
  TrajectoryOptions t = s.trajectory;
  const Trajectory tr = trajectory(r.best_model, *kernels, r.best_motion, t);
  const EnergyReport e = energy(tr, s.energy);
  nlohmann::json json = {{"robot", s.model.name},
                         {"objective", to_string(r.objective)},
                         {"method", r.method_name},
                         {"tolerance", r.tolerance},
                         {"starts", o.starts},
                         {"variables", variables},
                         {"start", evaluation_json(r, r.start)},
                         {"best", evaluation_json(r, r.best)},
                         {"evaluations", r.history.size()},
                         {"stops", stops},
                         {"motion", energy_json(e, tr)}};
  if (o.json) {
    std::cout << json.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "{}: minimise {} over {} variable{} ({}, {} start{}, tolerance {:g} "
        "of each range); {} evaluations\n",
        s.model.name, to_string(r.objective), r.variables.size(),
        r.variables.size() == 1 ? "" : "s", o.method, o.starts, o.starts == 1 ? "" : "s",
        r.tolerance, r.history.size());
    for (const auto& [name, ev] : {std::pair{"start", &r.start}, std::pair{"best", &r.best}}) {
      std::string vars;
      for (std::size_t i = 0; i < r.variables.size(); ++i)
        vars += fmt::format("{}{} = {:.9g}", i ? ", " : "", r.variables[i].name, ev->vars[i]);
      std::cout << fmt::format(
          "  {:<6} {}: objective {:.9g} (E = {:.9g} J, peak |tau| {:.6g}, "
          "mean w {:.6g})\n",
          name, vars, ev->objective, ev->E, ev->peak_torque, ev->w_mean);
    }
    for (const std::string& line : stops) std::cout << "  " << line << "\n";
  }
  if (o.out.empty()) return 0;
  std::vector<Figure> figures;
  if (!o.no_figures) {
    figures = trajectory_figures(tr, "trajectory.csv", s.model.name + " optimum");
    figures.push_back(convergence_figure(r, s.model.name));
  }
  write_results(o.out,
                {{"trajectory.csv", trajectory_table(tr, s.energy.power).text()},
                 {"energy.json", energy_json(e, tr).dump(2) + "\n"},
                 {"history.csv", history_table(r).text()},
                 {"optimise.json", json.dump(2) + "\n"}},
                figures);
  return 0;
}

}  // namespace

Action add_optimise(CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "optimise",
      "the least-cost motion of a family (half-sine amplitude, duration, placement, "
      "model parameters), by NLopt from several starts");
  add_motion_options(*cmd, o->motion, 400);
  add_path_options(*cmd, o->path, true);
  cmd->add_option("--vary", o->vary,
                  "a variable and its bounds NAME=lo:hi (repeatable): amplitude, time, the "
                  "chord midpoint's coordinates by task row (x, y, z), heading, or a model "
                  "parameter")
      ->required()
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_option("--objective", o->objective,
                  "E (default), peak_torque, -w_mean or weighted:k (k E/E0 + (1-k)(1 - w/w0))");
  cmd->add_option("--method", o->method,
                  "bobyqa (default; bounds) or cobyla (bounds and every sample reachable)")
      ->check(CLI::IsMember({"bobyqa", "cobyla"}));
  cmd->add_option("--starts", o->starts,
                  "local runs: from the given motion, then from random points in the bounds "
                  "(fixed seed; default 4)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--tolerance", o->tolerance,
                  "stop when every variable moves by less than this fraction of its range "
                  "(default 1e-6)")
      ->check(CLI::Range(1e-15, 0.5));
  cmd->add_option("--max-evaluations", o->max_evaluations, "evaluations per start (default 400)")
      ->check(CLI::Range(1, 1000000));
  cmd->add_option("--threads", o->threads, "threads over the starts (default 0: every core)")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--json", o->json, "print optimise.json");
  cmd->add_option("--out", o->out,
                  "folder for the optimum's trajectory.csv, energy.json and figures (as "
                  "`dhgen energy --out`), history.csv, optimise.json and the convergence figure");
  cmd->add_flag("--no-figures", o->no_figures, "with --out: no figures");
  return [o] { return run_optimise(*o); };
}

}  // namespace dhgen::cli
