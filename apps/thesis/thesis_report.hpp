// The report of `dhgen thesis`: the thesis's case studies (thesis.hpp) as a document
// (report.md, report.html), CSV files of every table, and gnuplot figures drawn from them.
#pragma once

#include <string>
#include <vector>

#include "files.hpp"
#include "output/figures.hpp"
#include "output/report.hpp"
#include "thesis/thesis.hpp"

namespace dhgen {

/// The CSV files of `result` (relative names such as "table_4_3.csv"), which the figures read.
FileSet thesis_data_files(const ThesisResult& result);

/// The figures, drawn from thesis_data_files in the same folder.
std::vector<Figure> thesis_figures(const ThesisResult& result);

/// The report. `figures` says whether the figures were drawn (their PNGs are then linked);
/// `data_files` and `figure_files` are listed in it.
report::Document thesis_document(const ThesisResult& result, bool figures,
                                 const std::vector<std::string>& data_files,
                                 const std::vector<std::string>& figure_files);

}  // namespace dhgen
