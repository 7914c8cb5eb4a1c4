#include "output/sweep_output.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "output/json.hpp"

namespace dhgen {

std::string sweep_unit(SweepMetric metric) {
  switch (metric) {
    case SweepMetric::w_mean: return "(m/rad)^m";
    case SweepMetric::dci_mean: return "(kg m^2)^2";
    case SweepMetric::area: return "m^2";
    case SweepMetric::energy: return "J";
    default: return "1";
  }
}

nlohmann::json sweep_json(const SweepResult& result, const std::string& command,
                          const std::string& sha256) {
  nlohmann::json grid = nlohmann::json::object(), names = nlohmann::json::array();
  for (const SweepAxis& a : result.axes) {
    nlohmann::json values = nlohmann::json::array();
    for (int i = 0; i < a.count; ++i) values.push_back(a.value(i));
    grid[a.name] = values;
    names.push_back(a.name);
  }
  nlohmann::json values = nlohmann::json::array(), errors = nlohmann::json::array();
  for (std::size_t p = 0; p < result.points.size(); ++p) {
    const SweepPoint& point = result.points[p];
    values.push_back(point.ok ? nlohmann::json(point.value) : nlohmann::json(nullptr));
    if (!point.ok && errors.size() < 5) {
      nlohmann::json at = nlohmann::json::object();
      const std::vector<int> i = result.indices(p);
      for (std::size_t a = 0; a < i.size(); ++a)
        at[result.axes[a].name] = result.axes[a].value(i[a]);
      errors.push_back({{"params", at}, {"error", point.error}});
    }
  }
  nlohmann::json best = nullptr;
  if (result.best) {
    const SweepPoint& point = result.points[*result.best];
    nlohmann::json params = nlohmann::json::object();
    const std::vector<int> i = result.indices(*result.best);
    for (std::size_t a = 0; a < i.size(); ++a)
      params[result.axes[a].name] = result.axes[a].value(i[a]);
    best = {{"params", params}, {"value", point.value}};
    if (result.metric == SweepMetric::kappa_r_max) {
      best["r"] = point.r;
      best["phi"] = point.phi;
      best["q"] = to_json(point.q);
    }
  }
  nlohmann::json j = {{"robot", result.robot},
                      {"command", command},
                      {"sha256", sha256},
                      {"metric", to_string(result.metric)},
                      {"unit", sweep_unit(result.metric)},
                      {"sense", maximised(result.metric) ? "max" : "min"},
                      {"parameters", names},
                      {"grid", grid},
                      {"values", values},
                      {"failed", result.failed},
                      {"errors", errors},
                      {"best", best}};
  if (result.metric == SweepMetric::area) j["threshold"] = result.threshold;
  return j;
}

CsvTable sweep_table(const SweepResult& result) {
  std::vector<std::string> columns;
  for (const SweepAxis& a : result.axes) columns.push_back(a.name);
  columns.push_back("ok");
  columns.push_back("value");
  const bool where = result.metric == SweepMetric::kappa_r_max;
  int n = 0;
  for (const SweepPoint& p : result.points)
    if (p.ok) n = std::max(n, static_cast<int>(p.q.size()));
  if (where) {
    columns.push_back("r");
    columns.push_back("phi");
    for (int j = 0; j < n; ++j) columns.push_back("q" + std::to_string(j + 1));
  }
  CsvTable table(columns);
  for (std::size_t p = 0; p < result.points.size(); ++p) {
    const SweepPoint& point = result.points[p];
    table.row();
    const std::vector<int> i = result.indices(p);
    for (std::size_t a = 0; a < i.size(); ++a) table.add(result.axes[a].value(i[a]));
    table.add(point.ok);
    const int cells = where ? 3 + n : 1;
    if (!point.ok) {
      for (int c = 0; c < cells; ++c) table.add(std::string("NA"));
      continue;
    }
    table.add(point.value);
    if (where) {
      table.add(point.r).add(point.phi);
      for (int j = 0; j < n; ++j) table.add(j < point.q.size() ? point.q[j] : 0.0);
    }
  }
  return table;
}

std::vector<Figure> sweep_figures(const SweepResult& result, const std::string& csv_name) {
  if (result.axes.empty() || result.axes.size() > 2) return {};
  const std::string data = gnuplot_string(csv_name), metric = to_string(result.metric);
  const std::string label = metric + " (" + sweep_unit(result.metric) + ")";
  std::string best;
  if (result.best) {
    const std::vector<int> i = result.indices(*result.best);
    const double x = result.axes[0].value(i[0]);
    const double y = i.size() > 1 ? result.axes[1].value(i[1]) : result.points[*result.best].value;
    best = fmt::format(
        "set label 1 {} at {:.17g},{:.17g} point pt 6 ps 2.5 lc rgb 'black' offset 1,1 front\n",
        gnuplot_string(fmt::format("best {:.6g}", result.points[*result.best].value)), x, y);
  }
  // Parameter and metric names hold underscores: plain text, not gnuplot's subscripts.
  std::string script =
      "set termoption noenhanced\nset datafile separator ','\nset datafile missing 'NA'\n" + best;
  script += fmt::format("set title {}\nset xlabel {}\n",
                        gnuplot_string(result.robot + ": " + metric + " over the design grid"),
                        gnuplot_string(result.axes[0].name));
  const int value_column = static_cast<int>(result.axes.size()) + 2;
  if (result.axes.size() == 1) {
    script += fmt::format(
        "set grid\nset key below\nset ylabel {}\nplot {} using 1:{} skip 1 with linespoints lw 2 "
        "pt 7 ps 0.6 title {}\n",
        gnuplot_string(label), data, value_column, gnuplot_string(metric));
    return {{"sweep", script, {csv_name}}};
  }
  // A heat map: the grid's cells as an image (rows of the CSV run over the second parameter).
  script += fmt::format(
      "set ylabel {}\nset cblabel {}\nset palette rgb 33,13,10\nunset key\nset tics out\n"
      "set xrange [{:.17g}:{:.17g}]\nset yrange [{:.17g}:{:.17g}]\n"
      "plot {} using 1:2:{} skip 1 with image\n",
      gnuplot_string(result.axes[1].name), gnuplot_string(label),
      result.axes[0].lo -
          (result.axes[0].hi - result.axes[0].lo) / (2 * (result.axes[0].count - 1)),
      result.axes[0].hi +
          (result.axes[0].hi - result.axes[0].lo) / (2 * (result.axes[0].count - 1)),
      result.axes[1].lo -
          (result.axes[1].hi - result.axes[1].lo) / (2 * (result.axes[1].count - 1)),
      result.axes[1].hi +
          (result.axes[1].hi - result.axes[1].lo) / (2 * (result.axes[1].count - 1)),
      data, value_column);
  return {{"sweep", script, {csv_name}, 900, 750}};
}

}  // namespace dhgen
