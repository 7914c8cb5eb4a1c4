// Figures through gnuplot (docs/design.md: gnuplot renders figures from the CSV files dhgen
// writes). Each figure is written as NAME.svg and NAME.png. gnuplot runs without a shell and
// reads its data by relative, dhgen-chosen file names, so no user-supplied path ever appears
// inside a gnuplot script; text that does (titles) goes through gnuplot_string. It runs in a
// private folder on copies of its script and data, so that others who can write the output
// folder can neither change what it runs nor have it write through a symlink (docs/design.md,
// "Untrusted input").
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dhgen {

struct Figure {
  std::string name;    // file stem, [A-Za-z0-9_-]+
  std::string script;  // gnuplot commands that draw it once the terminal and output are set
  std::vector<std::string> data = {};  // the files of the output folder it reads, by name
  int width = 900, height = 700;  // pixels
};

/// gnuplot on $PATH, or nullopt.
std::optional<std::filesystem::path> find_gnuplot();

/// `text` as a gnuplot single-quoted string: quotes doubled, control characters replaced by
/// spaces (so a title can neither end the string nor the command).
std::string gnuplot_string(const std::string& text);

/// Renders every figure into `dir` (NAME.svg, NAME.png) with one gnuplot run of the script
/// `dir`/figures.gp, which is written even when gnuplot is missing (run in `dir`, it draws the
/// figures later). gnuplot runs on a copy of that script and of the figures' data files (read
/// from `dir` without following symlinks) in a private folder created in `dir` and removed
/// afterwards; the figures are renamed into `dir` only when gnuplot succeeded, each replacing
/// what had the name (a symlink too, never followed). Returns the warnings for the user: one
/// line when gnuplot is missing (nothing is drawn then; the line says where the script is), or
/// what gnuplot said when it failed (no figure is written then). Throws std::invalid_argument
/// on a bad figure or data file name, std::runtime_error when a file cannot be read or written.
std::vector<std::string> render_figures(const std::vector<Figure>& figures,
                                        const std::filesystem::path& dir,
                                        double timeout_seconds = 300);

}  // namespace dhgen
