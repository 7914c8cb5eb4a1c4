// The files of a design sweep (analysis/sweep.hpp): sweep.json, sweep.csv and its figure.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/sweep.hpp"
#include "output/csv.hpp"
#include "output/figures.hpp"

namespace dhgen {

/// sweep.json: robot, command, sha256, metric, sense ("max" or "min"), threshold (area),
/// parameters (the swept names in grid order), grid ({name: values}), values (the metric,
/// row-major over the grid, the last parameter fastest; null where a point failed), failed,
/// errors (the first few failures), best ({"params": {name: value}, "value": v}, with "r",
/// "phi" and "q" for kappa_r_max; null when every point failed). Nothing in it depends on the
/// thread count or the time taken.
nlohmann::json sweep_json(const SweepResult& result, const std::string& command,
                          const std::string& sha256);

/// sweep.csv: one row per grid point: the parameters, ok, value (NA where failed), and for
/// kappa_r_max r, phi and q1..qn of the maximum.
CsvTable sweep_table(const SweepResult& result);

/// One parameter: the metric against it, the best point marked; two: a heat map over the grid
/// (failed points left blank), the best marked. Three parameters: none. Reads sweep.csv.
std::vector<Figure> sweep_figures(const SweepResult& result, const std::string& csv_name);

/// The metric's unit: "1", "(m/rad)^m", "m^2", "J", ...
std::string sweep_unit(SweepMetric metric);

}  // namespace dhgen
