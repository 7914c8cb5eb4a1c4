#include "figures.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "files.hpp"
#include "process.hpp"

namespace dhgen {

namespace fs = std::filesystem;

std::optional<fs::path> find_gnuplot() { return find_on_path("gnuplot"); }

std::string gnuplot_string(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'')
      out += "''";
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      out += ' ';
    else
      out += c;
  }
  return out + "'";
}

std::vector<std::string> render_figures(const std::vector<Figure>& figures, const fs::path& dir,
                                        double timeout_seconds) {
  for (const Figure& f : figures)
    if (f.name.empty() ||
        f.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                 "0123456789_-") != std::string::npos)
      throw std::invalid_argument("figures: bad figure name '" + f.name + "'");
  if (figures.empty()) return {};
  std::string script = "set encoding utf8\n";
  for (const Figure& f : figures) {
    for (const char* terminal : {"svg", "png"}) {
      const bool svg = terminal == std::string("svg");
      script += "reset\n";
      script += svg ? fmt::format(
                          "set terminal svg size {},{} dynamic enhanced font 'Sans,13' background "
                          "rgb 'white'\n",
                          f.width, f.height)
                    : fmt::format("set terminal pngcairo size {},{} enhanced font 'Sans,11'\n",
                                  f.width, f.height);
      script += fmt::format("set output '{}.{}'\n", f.name, terminal);
      script += f.script;
      script += "\nunset output\n";
    }
  }
  // The script is written either way: with the data files beside it, it draws the figures
  // later where gnuplot is missing now.
  const fs::path script_file = dir / "figures.gp";
  const fs::path log = dir / ".gnuplot.log";
  write_file(script_file, script);
  const std::optional<fs::path> gnuplot = find_gnuplot();
  if (!gnuplot)
    return {
        "gnuplot is not installed: figures were not drawn. Their data files and script are in " +
        dir.string() +
        " (run `gnuplot figures.gp` there once gnuplot is installed: apt-get install gnuplot-nox)"};
  ProcessOptions options;
  options.directory = dir;
  options.log = log;
  options.timeout_seconds = timeout_seconds;
  const ProcessResult result = run_process({gnuplot->string(), "figures.gp"}, options);
  std::vector<std::string> warnings;
  std::ifstream in(log);
  std::stringstream said;
  said << in.rdbuf();
  std::error_code ec;
  fs::remove(log, ec);
  if (!result.ok()) {
    std::string text = said.str();
    if (text.size() > 2000) text = "..." + text.substr(text.size() - 2000);
    warnings.push_back("gnuplot failed (" + result.describe(options) + "): " + text);
  }
  return warnings;
}

}  // namespace dhgen
