#include "output/map_output.hpp"
#include "text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/manipulability.hpp"
#include "output/csv.hpp"
#include "output/json.hpp"
#include "system/huge_pages.hpp"

namespace dhgen {

namespace {

using nlohmann::json;
constexpr double pi = 3.14159265358979323846;

/// Up to `count` evenly spaced indices of 0..n-1, both ends included.
std::vector<int> subsample(int n, int count) {
  std::vector<int> out;
  if (n <= count) {
    for (int i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  for (int k = 0; k < count; ++k)
    out.push_back(static_cast<int>(std::lround(static_cast<double>(k) * (n - 1) / (count - 1))));
  return out;
}

std::string plane_name(const MapResult& map, int which) {
  const auto axes = plane_axes(map.grid.plane);
  return axis_name(which == 0 ? axes.first : axes.second);
}

/// "x,y" of a base-frame point in the plane's coordinates.
std::string plane_xy(const MapResult& map, const Eigen::Vector3d& p) {
  const auto [a, b] = plane_axes(map.grid.plane);
  return format_number(p[a]) + "," + format_number(p[b]);
}

std::string numbers(const Eigen::VectorXd& v) { return join_numbers(v, ", ", 4); }

std::string title(const MapResult& map, const std::string& what) {
  const Eigen::Vector3d& o = map.grid.origin;
  return fmt::format("{}: {} - plane {} through ({:.4g}, {:.4g}, {:.4g}), branch {}", map.robot,
                     what, to_string(map.grid.plane), o.x() + 0.0, o.y() + 0.0, o.z() + 0.0,
                     map.branch);
}

bool singular_crossing(const SingularCrossing& c) { return c.kind != "branch_switch"; }

/// Whether the singular curves are circles about the grid's centre: none crosses a circle of
/// the grid. Then the boundaries found on Φ = 0 are drawn as circles, otherwise as points.
bool concentric(const MapResult& map) {
  return std::none_of(map.interior.begin(), map.interior.end(), singular_crossing);
}

/// Boundary circles and the arm, as extra plot clauses (`with` a 3-D z of 0 for splot).
std::string overlays(const MapResult& map, bool splot) {
  const std::string z = splot ? ":(0)" : "";
  std::string s;
  bool circles = false;
  for (const Boundary& b : map.boundaries) circles |= b.radius > 0;
  if (circles)
    s += ", 'fig_boundaries.csv' using 1:2" + z +
         (concentric(map)
              ? " with lines lw 2 dt 2 lc rgb '#d62728' title 'boundaries (on phi = 0)'"
              : " with points pt 6 ps 2 lw 2 lc rgb '#d62728' title 'boundaries found on "
                "phi = 0'");
  if (!concentric(map))
    s += ", 'fig_singular.csv' using 1:2" + z +
         " with points pt 7 ps 0.4 lc rgb '#9467bd' title 'singular curves crossing the circles'";
  if (!map.arm.empty())
    s += ", 'fig_arm.csv' using 1:2" + z +
         " with linespoints lw 3 pt 7 ps 0.8 lc rgb 'black' title " +
         gnuplot_string("arm at q = (" + numbers(map.arm_q) + ")");
  return s;
}

std::string axes_setup(const MapResult& map) {
  return fmt::format(
      "set termoption noenhanced\nset datafile separator ','\nset datafile missing '?'\nset xlabel "
      "'{} (m)'\nset ylabel '{} (m)'\n"
      "set key below\nset grid\n",
      plane_name(map, 0), plane_name(map, 1));
}

/// Column of the shape to draw: the ellipse itself on 2 rows, its shadow on the plane on 3.
std::string shape_column(const MapResult& map, const std::string& e, const std::string& what) {
  if (map.rows.size() == 3) return e + "_plane_" + what;
  return e + "_" + what;
}

/// What ends the reachable region at a boundary, in words (Boundary::kind).
std::string boundary_cause(const Boundary& b) {
  if (b.kind == "joint_limit")
    return fmt::format("joint_limit: joint {} on its {} limit {:.6g}", b.joint, b.limit,
                       b.limit_value);
  if (b.kind == "singular") return "singular: sigma_min of J vanishes";
  return "reach: no configuration beyond, J regular and no joint on a limit";
}

}  // namespace

std::string map_csv(const MapResult& map) {
  // CsvTable's format, written by row blocks on every core (a 1000 x 1000 map has 3e7 cells):
  // the blocks of one round are formatted in parallel, then appended in order.
  std::string text = CsvTable(map.columns).text();
  const std::size_t ncol = map.columns.size();
  const long points = map.grid.points(), block = 8192;
  const long blocks = (points + block - 1) / block;
  // A bound on the length (a cell takes at most format_number_room characters): reserved
  // address space, touched only as far as it is written, so the text is never copied.
  text.reserve(text.size() + static_cast<std::size_t>(points) * ncol * (format_number_room + 1));
  advise_huge_pages(text.data(), static_cast<std::ptrdiff_t>(text.capacity()));
  const std::size_t room = static_cast<std::size_t>(block) * ncol * (format_number_room + 1);
  std::vector<std::vector<char>> round(8);  // one block's text each, reused
  std::vector<std::size_t> length(round.size());
  for (long first = 0; first < blocks; first += static_cast<long>(round.size())) {
    const long count = std::min<long>(static_cast<long>(round.size()), blocks - first);
#pragma omp parallel for schedule(dynamic, 1)
    for (long b = 0; b < count; ++b) {
      const long begin = (first + b) * block, end = std::min(points, begin + block);
      round[b].resize(room);
      char* const start = round[b].data();
      char* at = start;
      for (long p = begin; p < end; ++p)
        for (std::size_t c = 0; c < ncol; ++c) {
          at = format_number(map.value(p, c), at);
          *at++ = c + 1 < ncol ? ',' : '\n';
        }
      length[b] = static_cast<std::size_t>(at - start);
    }
    for (long b = 0; b < count; ++b) text.append(round[b].data(), length[b]);
  }
  return text;
}

json map_json(const MapResult& map, const MapOutputOptions& options) {
  const MapGrid& g = map.grid;
  json columns = json::object();
  for (std::size_t c = 0; c < map.columns.size(); ++c) columns[map.columns[c]] = map.units[c];
  json boundaries = json::array();
  for (const Boundary& b : map.boundaries) {
    json entry = {
        {"side", b.side}, {"kind", b.kind}, {"radius", b.radius}, {"sigma_min", b.sigma_min}};
    if (b.kind == "joint_limit")
      entry["joint"] = b.joint, entry["limit"] = b.limit, entry["limit_value"] = b.limit_value;
    boundaries.push_back(entry);
  }
  json interior = json::array();
  for (const SingularCrossing& c : map.interior)
    interior.push_back({{"kind", c.kind},
                        {"radius", c.radius},
                        {"phi", c.phi},
                        {"point", {c.point.x(), c.point.y(), c.point.z()}},
                        {"sigma_min", c.sigma_min}});
  json fits = json::object();
  for (const Fit& f : map.fits)
    fits[f.column] = {{"degree", f.degree},
                      {"coefficients", f.coefficients},
                      {"r2", f.r2},
                      {"samples", f.samples},
                      {"scaled",
                       {{"center", f.center},
                        {"half_width", f.half_width},
                        {"coefficients", f.scaled_coefficients}}}};
  json invariance = json::object();
  for (const auto& [column, spread] : map.invariance) invariance[column] = spread;
  std::vector<std::string> rows;
  for (int r : map.rows) rows.push_back(axis_name(r));
  std::vector<int> joints;
  for (int j : map.joints) joints.push_back(j + 1);
  json best = nullptr;
  if (map.best_kappa_r_radius)
    best = {{"radius", *map.best_kappa_r_radius}, {"mean_kappa_r", *map.best_kappa_r}};
  return {
      {"command", options.command_line},
      {"robot", map.robot},
      {"sha256", options.sha256},
      {"backend", map.backend},
      {"branch", map.branch},
      {"rows", rows},
      {"joints", joints},
      {"grid",
       {{"plane", to_string(g.plane)},
        {"origin", {g.origin.x() + 0.0, g.origin.y() + 0.0, g.origin.z() + 0.0}},
        {"radii", {{"first", g.r0}, {"last", g.rf}, {"count", g.radii}}},
        {"angles", g.full_circle ? json{{"count", g.angles}, {"full_circle", true}}
                                 : json{{"first", g.phi0},
                                        {"last", g.phif},
                                        {"count", g.angles},
                                        {"full_circle", false}}},
        {"points", g.points()}}},
      {"points", {{"total", g.points()}, {"reachable", map.reachable}, {"singular", map.singular}}},
      {"boundaries",
       {{"phi", g.angle(map.ray) + 0.0}, {"found", boundaries}, {"interior", interior}}},
      {"units", columns},
      {"columns", map.columns},
      {"fits", fits},
      {"fits_along_phi", g.angle(map.ray) + 0.0},
      {"invariance", invariance},
      {"best_kappa_r_circle", best}};
}

namespace {

/// The heat maps' common settings.
std::string heat_setup(const MapResult& map) {
  return axes_setup(map) + "set pm3d map\nset size ratio -1\nset palette rgb 33,13,10\nunset key\n";
}

/// The plot of fig_heat.csv's column `column` (0: kappa_r) with the overlays and their legend.
std::string heat_plot(const MapResult& map, std::size_t column, const std::string& label) {
  const std::string legend =
      (map.boundaries.empty() ? std::string()
       : concentric(map)      ? "dashed red: boundaries on phi = 0; "
                              : "red rings: boundaries found on phi = 0; ") +
      (concentric(map) ? "" : "purple: singular curves crossing the circles; ") +
      (map.arm.empty() ? std::string() : "black: the arm at q = (" + numbers(map.arm_q) + ")");
  return "set title " + gnuplot_string(label) + "\nset label 99 " + gnuplot_string(legend) +
         " at screen 0.01,0.02 left font ',9'\nsplot 'fig_heat.csv' using 1:2:" +
         std::to_string(column + 3) + " skip 1 with pm3d notitle" + overlays(map, true) + "\n";
}

/// Ellipses at a subsample of the points, scaled so that the largest fits between neighbours:
/// fig_vel_ellipses.csv, fig_acc_ellipses.csv and their figures.
void ellipse_figures(const MapResult& map, const std::filesystem::path& dir, FileSet& files,
                     std::vector<Figure>& figures) {
  const MapGrid& g = map.grid;
  const std::size_t reachable = map.column("reachable");
  const std::vector<int> radii = subsample(g.radii, 9),
                         angles = subsample(g.angles, g.full_circle ? 24 : 13);
  const double dr = (g.rf - g.r0) / std::max<std::size_t>(1, radii.size() - 1);
  const double dphi = (g.full_circle ? 2 * pi : g.phif - g.phi0) /
                      std::max<std::size_t>(1, angles.size() - (g.full_circle ? 0 : 1));
  const double spacing = std::min(dr, std::max((g.r0 + g.rf) / 2, dr) * dphi);
  for (const std::string e : {"vel", "acc"}) {
    const std::size_t major = map.column(shape_column(map, e, "major")),
                      minor = map.column(shape_column(map, e, "minor")),
                      angle = map.column(shape_column(map, e, "angle"));
    double largest = 0;
    for (int i : radii)
      for (int j : angles) {
        const long p = static_cast<long>(i) * g.angles + j;
        if (map.value(p, reachable) != 0) largest = std::max(largest, map.value(p, major));
      }
    const double scale = largest > 0 ? 0.45 * spacing / largest : 1.0;
    std::string data = "x,y,major_diameter,minor_diameter,angle_deg\n";
    for (int i : radii)
      for (int j : angles) {
        const long p = static_cast<long>(i) * g.angles + j;
        if (map.value(p, reachable) == 0) continue;
        data += plane_xy(map, g.point(i, j)) + "," +
                format_number(2 * scale * map.value(p, major)) + "," +
                format_number(2 * scale * map.value(p, minor)) + "," +
                format_number(map.value(p, angle) * 180 / pi) + "\n";
      }
    const bool velocity = e == "vel";
    const std::string file = "fig_" + e + "_ellipses.csv";
    files.emplace_back(dir / file, data);
    const std::string what = velocity ? "velocity ellipses (per unit |qd|)"
                                      : "acceleration ellipses (per unit |tau~|, centred)";
    const std::string unit = velocity ? "m/s per unit |qd|" : "m/s^2 per unit |tau~|";
    figures.push_back(
        {velocity ? "velocity_ellipses" : "acceleration_ellipses",
         axes_setup(map) + "set size ratio -1\nset title " + gnuplot_string(title(map, what)) +
             "\n" + "plot '" + file + "' using 1:2:3:4:5 skip 1 with ellipses lc rgb '" +
             (velocity ? "#1f77b4" : "#2ca02c") + "' title " +
             gnuplot_string(
                 fmt::format("{}{} (1 {} drawn as {:.3g} m)",
                             map.rows.size() == 3 ? "shadows of the ellipsoids on the plane, " : "",
                             velocity ? "velocity" : "acceleration", unit, scale)) +
             overlays(map, false) + "\n",
         {file}});
  }
}

/// The heat maps on a subsampled polar mesh (fig_heat.csv): one scan per radius, the first
/// angle repeated to close a full circle; unreachable points missing.
void heat_figures(const MapResult& map, const std::filesystem::path& dir, FileSet& files,
                  std::vector<Figure>& figures) {
  const MapGrid& g = map.grid;
  const std::size_t reachable = map.column("reachable");
  const std::vector<int> heat_radii = subsample(g.radii, 120),
                         heat_angles = subsample(g.angles, 180);
  std::vector<std::string> heat_columns = {"kappa_r", "kappa_a_r", "dci", "w"};
  for (int j : map.joints) heat_columns.push_back("tau_static_" + std::to_string(j + 1));
  std::string heat = "x,y";
  for (const std::string& c : heat_columns) heat += "," + c;
  heat += "\n";
  for (int i : heat_radii) {
    std::vector<int> js = heat_angles;
    if (g.full_circle) js.push_back(0);
    for (std::size_t k = 0; k < js.size(); ++k) {
      const long p = static_cast<long>(i) * g.angles + js[k];
      heat += plane_xy(map, g.point(i, js[k]));
      for (const std::string& c : heat_columns)
        heat += "," + (map.value(p, reachable) != 0 ? format_number(map.value(p, map.column(c)))
                                                    : std::string("?"));
      heat += "\n";
    }
    heat += "\n";
  }
  files.emplace_back(dir / "fig_heat.csv", heat);
  const char* heat_labels[] = {"kappa_r = sigma_min/sigma_max of J",
                               "kappa^a_r of the acceleration ellipse", "DCI mu (kg^2 m^4)",
                               "Yoshikawa's w = sqrt(det J J^T)"};
  const char* heat_names[] = {"heat_kappa_r", "heat_kappa_a_r", "heat_dci", "heat_w"};
  for (int h = 0; h < 4; ++h)
    figures.push_back({heat_names[h],
                       heat_setup(map) + heat_plot(map, h, title(map, heat_labels[h])),
                       {"fig_heat.csv"}});
}

/// The static torque: one panel per joint, from fig_heat.csv.
void torque_figure(const MapResult& map, std::vector<Figure>& figures) {
  const int k = static_cast<int>(map.joints.size());
  std::string script =
      heat_setup(map) + fmt::format("set multiplot layout 1,{} title {}\n", k,
                                    gnuplot_string(title(map, "static torque g(q)")));
  for (int b = 0; b < k; ++b)
    script += heat_plot(
        map, 4 + b,
        fmt::format("joint {} ({})", map.joints[b] + 1,
                    map.units[map.column("tau_static_" + std::to_string(map.joints[b] + 1))]));
  figures.push_back({"static_torque",
                     script + "unset multiplot\n",
                     {"fig_heat.csv"},
                     600 * std::max(1, k) + 100,
                     650});
}

/// The overlays (boundaries, singular crossings, the arm), drawn on every figure so far.
void overlay_files(const MapResult& map, const std::filesystem::path& dir, FileSet& files,
                   std::vector<Figure>& figures) {
  const MapGrid& g = map.grid;
  std::string circles;
  for (const Boundary& b : map.boundaries) {
    if (b.radius <= 0) continue;
    for (int t = 0; t <= (concentric(map) ? 180 : 0); ++t) {
      const double a = concentric(map) ? 2 * pi * t / 180 : g.angle(map.ray);
      const auto [ia, ib] = plane_axes(g.plane);
      Eigen::Vector3d p = g.origin;
      p[ia] += b.radius * std::cos(a);
      p[ib] += b.radius * std::sin(a);
      circles += plane_xy(map, p) + "\n";
    }
    circles += "\n\n";  // a data block of its own (splot would join scans into a surface)
  }
  files.emplace_back(dir / "fig_boundaries.csv", circles);
  if (!concentric(map)) {
    std::string crossings;
    for (const SingularCrossing& c : map.interior)
      if (singular_crossing(c)) crossings += plane_xy(map, c.point) + "\n";
    files.emplace_back(dir / "fig_singular.csv", crossings);
  }
  std::string arm;
  for (const Eigen::Vector3d& p : map.arm) arm += plane_xy(map, p) + "\n";
  files.emplace_back(dir / "fig_arm.csv", arm);
  // The overlays (boundaries, singular crossings, the arm) are drawn on every figure so far.
  for (Figure& f : figures)
    for (const char* overlay : {"fig_boundaries.csv", "fig_arm.csv"}) f.data.push_back(overlay);
  if (!concentric(map))
    for (Figure& f : figures) f.data.push_back("fig_singular.csv");
}

/// Fitted curves over the sampled points, in four panels.
void fit_figures(const MapResult& map, const std::filesystem::path& dir, FileSet& files,
                 std::vector<Figure>& figures) {
  const MapGrid& g = map.grid;
  std::string samples = "r", curves = "r";
  for (const Fit& f : map.fits) samples += "," + f.column, curves += "," + f.column;
  samples += "\n";
  curves += "\n";
  const Fit& first = map.fits.front();
  for (std::size_t s = 0; s < first.sample_r.size(); ++s) {
    samples += format_number(first.sample_r[s]);
    for (const Fit& f : map.fits)
      samples += "," + format_number(s < f.sample_values.size() ? f.sample_values[s] : 0.0);
    samples += "\n";
  }
  const double lo = first.center - first.half_width, hi = first.center + first.half_width;
  for (int s = 0; s <= 200; ++s) {
    const double r = lo + (hi - lo) * s / 200;
    curves += format_number(r);
    for (const Fit& f : map.fits) curves += "," + format_number(f(r));
    curves += "\n";
  }
  files.emplace_back(dir / "fig_fit_samples.csv", samples);
  files.emplace_back(dir / "fig_fit_curves.csv", curves);
  const auto panel = [&](const std::string& label, const std::string& unit, auto wanted) {
    std::string plot;
    for (std::size_t c = 0; c < map.fits.size(); ++c) {
      const Fit& f = map.fits[c];
      if (!wanted(f.column)) continue;
      plot += std::string(plot.empty() ? "plot " : ", ") +
              "'fig_fit_samples.csv' using 1:" + std::to_string(c + 2) +
              " skip 1 with points pt 7 ps 0.5 title " + gnuplot_string(f.column) +
              ", 'fig_fit_curves.csv' using 1:" + std::to_string(c + 2) +
              " skip 1 with lines lw 2 title " +
              gnuplot_string(fmt::format("degree {} fit, R^2 = {:.6f}", f.degree, f.r2));
    }
    if (plot.empty()) return std::string();
    return "set title " + gnuplot_string(label) + "\nset xlabel 'r (m)'\nset ylabel " +
           gnuplot_string(unit) + "\n" + plot + "\n";
  };
  const auto has = [](const std::string& name, const char* part) {
    return name.find(part) != std::string::npos;
  };
  std::string script =
      "set termoption noenhanced\nset datafile separator ','\nset key top left font ',9'\nset "
      "grid\n"
      // Room above the curves for the key in the top left corner.
      "set offsets 0, 0, graph 0.3, 0\n";
  script += fmt::format("set multiplot layout 2,2 title {}\n",
                        gnuplot_string(title(map, fmt::format("fits against r along phi = {:.4g}",
                                                              g.angle(map.ray)))));
  script += panel("velocity semi-axes", "m/s per unit |qd|", [&](const std::string& n) {
    return n.rfind("vel_", 0) == 0 && !has(n, "angle");
  });
  script += panel("acceleration semi-axes", "m/s^2 per unit |tau~|", [&](const std::string& n) {
    return n.rfind("acc_", 0) == 0 && !has(n, "angle");
  });
  script +=
      panel("conditioning", "1", [&](const std::string& n) { return n.rfind("kappa", 0) == 0; });
  script += panel("major-axis angles (unwrapped)", "rad",
                  [&](const std::string& n) { return has(n, "angle"); });
  figures.push_back({"fits",
                     script + "unset multiplot\n",
                     {"fig_fit_samples.csv", "fig_fit_curves.csv"},
                     1200,
                     900});
}

}  // namespace

FileSet map_files(const MapResult& map, const MapOutputOptions& options,
                  const std::filesystem::path& dir, std::vector<Figure>& figures) {
  FileSet files;
  files.emplace_back(dir / "map.json", json_text(map_json(map, options)) + "\n");
  if (options.csv) files.emplace_back(dir / "map.csv", map_csv(map));
  figures.clear();
  if (!options.figures || map.values.empty()) return files;
  ellipse_figures(map, dir, files, figures);
  heat_figures(map, dir, files, figures);
  torque_figure(map, figures);
  overlay_files(map, dir, files, figures);
  if (!map.fits.empty()) fit_figures(map, dir, files, figures);
  return files;
}

std::string map_summary(const MapResult& map) {
  const MapGrid& g = map.grid;
  std::string s = fmt::format(
      "{} ({} backend), branch {}: {} x {} polar grid in plane {}, {} of {} points reachable, {} "
      "singular\n",
      map.robot, map.backend, map.branch, g.radii, g.angles, to_string(g.plane), map.reachable,
      g.points(), map.singular);
  s += fmt::format(
      "boundaries of the reachable region along phi = {:.4g} (pick r0, rf just inside):\n",
      g.angle(map.ray));
  if (map.boundaries.empty()) s += "  none found\n";
  for (const Boundary& b : map.boundaries)
    s += fmt::format("  {:<6} r = {:.9g} m   {}   (sigma_min = {:.3g} m/rad)\n", b.side, b.radius,
                     boundary_cause(b), b.sigma_min);
  std::size_t reach = 0, det = 0;
  for (const SingularCrossing& c : map.interior)
    reach += c.kind == "reach", det += c.kind == "det_sign";
  s += fmt::format(
      "singular curves crossing the grid's circles: {} points where the reachable region ends, {} "
      "where "
      "det J changes sign through a singularity; {} jumps of the IK between branches (map.json "
      "boundaries.interior)\n",
      reach, det, map.interior.size() - reach - det);
  if (map.best_kappa_r_radius)
    s += fmt::format("best kappa_r circle: r = {:.6g} m (mean kappa_r {:.6g})\n",
                     *map.best_kappa_r_radius, *map.best_kappa_r);
  for (const Fit& f : map.fits)
    s += fmt::format("  fit {:<16} degree {}  R^2 = {:.8f}  ({} points)\n", f.column, f.degree,
                     f.r2, f.samples);
  s += "invariance (max over circles of max - min over phi; angles as Psi - Phi):\n";
  for (const auto& [column, spread] : map.invariance)
    s += fmt::format("  {:<18} {:.3g}\n", column, spread);
  return s;
}

}  // namespace dhgen
