// Writers of a workspace map (analysis/map.hpp): map.csv, map.json, the figures' data files
// and gnuplot scripts, and the summary the command prints.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/map.hpp"
#include "files.hpp"
#include "output/figures.hpp"

namespace dhgen {

struct MapOutputOptions {
  bool csv = true, figures = true;
  std::string command_line;  // recorded in map.json
  std::string sha256;        // of the model file
};

/// map.csv: the header (MapResult::columns) and one row per grid point, numbers in shortest
/// round-trip form. Needs MapResult::values.
std::string map_csv(const MapResult& map);

/// map.json: command line, robot and sha256, grid, branch, boundaries, columns with units,
/// fits, invariance spreads, the best κ_r circle and the point counts. Independent of the
/// thread count and of timing.
nlohmann::json map_json(const MapResult& map, const MapOutputOptions& options);

/// The files to write into `dir` (map.json, map.csv unless !options.csv, the figures' data
/// files unless !options.figures) and, in `figures`, the figures that render_figures(figures,
/// dir) draws from those data files.
FileSet map_files(const MapResult& map, const MapOutputOptions& options,
                  const std::filesystem::path& dir, std::vector<Figure>& figures);

/// What `dhgen map` prints: boundaries along Φ = 0, the best κ_r circle, fits and spreads.
std::string map_summary(const MapResult& map);

}  // namespace dhgen
