#include "analysis/map.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "analysis/ik.hpp"
#include "analysis/manipulability.hpp"
#include "analysis/names.hpp"
#include "analysis/map_steps.hpp"
#include "output/csv.hpp"
#include "system/huge_pages.hpp"

namespace dhgen {

namespace {

constexpr double pi = 3.14159265358979323846;

/// "a:b:n" -> (a, b, n); `option` names the option in errors.
/// `text` is "first:last:count"; `shown` is what the user wrote (a bare count of angles).
void parse_range(const std::string& text, const std::string& option, double& first, double& last,
                 int& count, const std::string& shown = "") {
  const auto c1 = text.find(':'), c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument(option + ": '" + (shown.empty() ? text : shown) + "': " + why);
  };
  if (c2 == std::string::npos || text.find(':', c2 + 1) != std::string::npos)
    throw bad("expected first:last:count");
  const auto number = [&](const std::string& item) {
    const std::optional<double> v = parse_number(item);
    if (!v) throw bad("'" + item + "' is not a number");
    return *v;
  };
  first = number(text.substr(0, c1));
  last = number(text.substr(c1 + 1, c2 - c1 - 1));
  const double n = number(text.substr(c2 + 1));
  if (n != std::floor(n) || n < 2 || n > 1e8)
    throw bad("the count must be a whole number from 2 to 1e8");
  count = static_cast<int>(n);
}

}  // namespace

namespace {
constexpr NameTable<Plane, 3> plane_names = {
    {{Plane::xy, "xy"}, {Plane::xz, "xz"}, {Plane::yz, "yz"}}};
}  // namespace

const char* to_string(Plane plane) { return name_in(plane_names, plane); }

Plane parse_plane(const std::string& text) {
  if (const auto plane = value_named(plane_names, text)) return *plane;
  throw std::invalid_argument("plane: '" + text + "' is not a plane; expected " +
                              names_of(plane_names));
}

std::pair<int, int> plane_axes(Plane plane) {
  switch (plane) {
    case Plane::xy: return {0, 1};
    case Plane::xz: return {0, 2};
    case Plane::yz: return {1, 2};
  }
  return {0, 1};
}

double MapGrid::radius(int i) const { return r0 + (rf - r0) * i / (radii - 1); }

double MapGrid::angle(int j) const {
  return full_circle ? 2 * pi * j / angles : phi0 + (phif - phi0) * j / (angles - 1);
}

Eigen::Vector3d MapGrid::point(int i, int j) const {
  const auto [a, b] = plane_axes(plane);
  const double r = radius(i), phi = angle(j);
  Eigen::Vector3d p = origin;
  p[a] += r * std::cos(phi);
  p[b] += r * std::sin(phi);
  return p;
}

void parse_radii(const std::string& text, MapGrid& grid) {
  parse_range(text, "radii", grid.r0, grid.rf, grid.radii);
}

void parse_angles(const std::string& text, MapGrid& grid) {
  if (text.find(':') != std::string::npos) {
    parse_range(text, "angles", grid.phi0, grid.phif, grid.angles);
    grid.full_circle = false;
    return;
  }
  double first = 0, last = 2 * pi;
  parse_range("0:1:" + text, "angles", first, last, grid.angles, text);
  grid.full_circle = true;
  grid.phi0 = 0;
  grid.phif = 2 * pi;
}

void validate_grid(const MapGrid& g) {
  const auto fail = [](const std::string& why) { throw std::invalid_argument(why); };
  if (!std::isfinite(g.r0) || !std::isfinite(g.rf)) fail("radii: the radii must be finite");
  if (g.radii < 2) fail("radii: expected at least 2 radii, got " + std::to_string(g.radii));
  if (g.r0 < 0)
    fail("radii: radii are distances from the origin, got a negative first radius " +
         format_number(g.r0));
  if (!(g.r0 < g.rf))
    fail("radii: expected r0 < rf, got " + format_number(g.r0) + " and " + format_number(g.rf));
  if (g.angles < 2) fail("angles: expected at least 2 angles, got " + std::to_string(g.angles));
  if (!g.full_circle && (!std::isfinite(g.phi0) || !std::isfinite(g.phif) || !(g.phi0 < g.phif)))
    fail("angles: expected phi0 < phif (rad), got " + format_number(g.phi0) + " and " +
         format_number(g.phif));
  if (!g.origin.allFinite()) fail("origin: expected finite coordinates");
  if (g.points() > max_map_points)
    fail("grid: " + std::to_string(g.radii) + " x " + std::to_string(g.angles) +
         " = " + std::to_string(g.points()) + " points, more than the " +
         std::to_string(max_map_points) + " a map takes (its table would need " +
         format_number(static_cast<double>(g.points()) * 30 * 8 / 1e9) + " GB or more)");
}

double Fit::operator()(double r) const {
  const double t = (r - center) / half_width;
  double p = 0;
  for (auto c = scaled_coefficients.rbegin(); c != scaled_coefficients.rend(); ++c) p = p * t + *c;
  return p;
}

std::size_t MapResult::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw std::out_of_range("map: no column '" + name + "'");
  return static_cast<std::size_t>(it - columns.begin());
}

std::optional<double> MapResult::spread(const std::string& name) const {
  for (const auto& [column, value] : invariance)
    if (column == name) return value;
  return std::nullopt;
}

namespace map_steps {

MapPoints::MapPoints(const Model& model, const Kernels& kernels, const MapGrid& grid,
                     const Selection& selection, const IkSolver& solver, const Layout& layout)
    : model(model),
      kernels(kernels),
      grid(grid),
      selection(selection),
      solver(solver),
      layout(layout),
      plane_a(plane_axes(grid.plane).first),
      plane_b(plane_axes(grid.plane).second),
      n(kernels.dof()),
      square(selection.rows.size() == selection.joints.size()),
      angles(grid.angles),
      cos_phi(grid.angles),
      sin_phi(grid.angles) {
  report_options.sample = false;
  for (int j = 0; j < grid.angles; ++j)
    angles[j] = grid.angle(j), cos_phi[j] = std::cos(angles[j]), sin_phi[j] = std::sin(angles[j]);
  if (lanes_fit()) lanes = solver.planar_2r();
}

void MapPoints::place(double r, double cos_angle, double sin_angle, Eigen::Vector3d& p,
                      double* target) const {
  p = grid.origin;
  p[plane_a] += r * cos_angle;
  p[plane_b] += r * sin_angle;
  for (std::size_t t = 0; t < model.task.size(); ++t) target[t] = p[model.task[t]];
}

bool MapPoints::solve_at(double r, double phi, double* q) const {
  Eigen::Vector3d p;
  double target[3];
  place(r, std::cos(phi), std::sin(phi), p, target);
  return solver.solve(target, q);
}

signed char MapPoints::side_of(const ManipulabilityValues& v) const {
  if (v.kinematic.singular) return 2;
  return square && v.det_J < 0 ? -1 : 1;
}

signed char MapPoints::evaluate(double r, int j, double* row) const {
  Eigen::Vector3d p;
  double target[3], q[max_joints], sin_q[max_joints], cos_q[max_joints];
  place(r, cos_phi[j], sin_phi[j], p, target);
  std::fill(row, row + layout.names.size(), 0.0);
  row[column::r] = r;
  row[column::phi] = angles[j];
  for (int c = 0; c < 3; ++c) row[column::position + c] = p[c] + 0.0;
  if (!solver.solve(target, q, sin_q, cos_q)) return 0;
  ManipulabilityValues v;
  manipulability_values(kernels, q, sin_q, cos_q, selection, report_options, v);
  row[column::reachable] = 1;
  row[column::singular] = v.kinematic.singular;
  row[column::near_singular] = v.near_singular;
  for (int c = 0; c < n; ++c) row[column::q + c] = q[c] + 0.0;
  fill_report(layout, v, plane_a, plane_b, row);
  return side_of(v);
}

signed char MapPoints::side_at(double r, double angle, bool report, double* kappa_r,
                               double* sigma_min) const {
  double q[max_joints];
  if (!solve_at(r, angle, q)) return 0;
  if (!report) return 1;
  ManipulabilityValues v;
  manipulability_values(kernels, q, selection, report_options, v);
  *kappa_r = v.kinematic.kappa_r;
  *sigma_min = v.kinematic.sigma_min;
  return side_of(v);
}

Conditioning MapPoints::conditioning_at(const double* q) const {
  ManipulabilityValues v;
  manipulability_values(kernels, q, selection, report_options, v);
  return v.kinematic;
}

}  // namespace map_steps

namespace {

using namespace map_steps;

/// The checks of workspace_map's arguments but the grid's (validate_grid); returns the
/// report's selection.
Selection checked_selection(const Model& model, const Kernels& kernels, const MapOptions& options) {
  const MapGrid& grid = options.grid;
  require_joint_count(model.name, kernels.dof());  // the points' stack buffers hold max_joints
  if (options.fit_degree < 0 || options.fit_degree > 20)
    throw std::invalid_argument("fit_degree: expected 0 to 20, got " +
                                std::to_string(options.fit_degree));
  if (options.threads < 0) throw std::invalid_argument("threads: expected 0 (all cores) or more");
  for (int axis : {plane_axes(grid.plane).first, plane_axes(grid.plane).second})
    if (std::find(model.task.begin(), model.task.end(), axis) == model.task.end())
      throw std::invalid_argument(std::string("plane ") + to_string(grid.plane) + ": " +
                                  axis_name(axis) + " is not a task row of " + model.name +
                                  ", so its points cannot be reached by IK");
  Selection selection = make_selection(model, options.axes, options.joints);
  if (selection.rows.size() < 2)
    throw std::invalid_argument("rows: a map needs at least 2 task rows (an ellipse), got 1");
  return selection;
}

/// The result before its points are evaluated: names, columns, the table's room, the ray.
MapResult empty_result(const Model& model, const Kernels& kernels, const MapOptions& options,
                       const Selection& selection, const std::string& branch, const Layout& L) {
  const MapGrid& grid = options.grid;
  MapResult result;
  result.grid = grid;
  result.robot = model.name;
  result.branch = branch;
  result.backend = kernels.backend();
  result.columns = L.names;
  result.units = L.units;
  for (int r : selection.rows) result.rows.push_back(model.task[r]);
  result.joints = selection.joints;
  if (options.keep_points) {
    const std::size_t size = static_cast<std::size_t>(grid.points()) * L.names.size();
    result.values.reserve(size);
    advise_huge_pages(result.values.data(), static_cast<std::ptrdiff_t>(size));
    result.values.assign(size, 0.0);
  }
  // "Φ = 0": the angle nearest 0 modulo 2π.
  for (int j = 1; j < grid.angles; ++j)
    if (std::abs(std::remainder(grid.angle(j), 2 * pi)) <
        std::abs(std::remainder(grid.angle(result.ray), 2 * pi)))
      result.ray = j;
  return result;
}

int map_threads(const Kernels& kernels, const MapOptions& options) {
  int threads = 1;
#ifdef _OPENMP
  // A backend that keeps mutable work data (KDL's solvers) runs on one thread.
  threads = !kernels.thread_safe() ? 1
            : options.threads > 0  ? options.threads
                                   : omp_get_max_threads();
#else
  (void)kernels, (void)options;
#endif
  return threads;
}

/// Circle i of the grid into pass (its statistics, sides and ray row), lane_chunk points at a
/// time (MapPoints::evaluate_lanes where the points fit it, else or where it leaves a point,
/// MapPoints::evaluate); the rows into `table` (the whole table), or when null into scratch
/// rows. Returns -1, or the index of the point that failed with `failure` its exception (the
/// rest of the circle is then left).
long evaluate_circle(const MapPoints& points, int i, int ray, double* table, GridPass& pass,
                     std::exception_ptr& failure) {
  const MapGrid& grid = points.grid;
  const Layout& L = points.layout;
  const std::size_t ncol = L.names.size();
  CircleStats& c = pass.circles[i] = circle_stats(L);
  std::vector<double> scratch(table ? 0 : lane_chunk * ncol);
  const double r = grid.radius(i);
  for (int j0 = 0; j0 < grid.angles; j0 += lane_chunk) {
    const int count = std::min(lane_chunk, grid.angles - j0);
    const long first = static_cast<long>(i) * grid.angles + j0;
    double* rows = table ? table + first * ncol : scratch.data();
    bool redo[lane_chunk];
    std::fill(redo, redo + count, true);
    try {  // a throw must not leave the thread (OpenMP): the circle's failure, as below
      if (points.lanes) points.evaluate_lanes(r, j0, count, rows, &pass.sides[first], redo);
    } catch (...) {
      failure = std::current_exception();
      return first;
    }
    for (int k = 0; k < count; ++k) {
      try {
        if (redo[k]) pass.sides[first + k] = points.evaluate(r, j0 + k, rows + k * ncol);
      } catch (...) {
        failure = std::current_exception();
        return first + k;
      }
    }
    accumulate(L, rows, count, &pass.sides[first], &points.angles[j0], c);
    if (ray >= j0 && ray < j0 + count) {
      const double* row = rows + (ray - j0) * ncol;
      std::copy(row, row + ncol, &pass.ray_rows[i * ncol]);
      pass.ray_reached[i] = row[column::reachable] != 0;
    }
  }
  return -1;
}

/// Every point of the grid (evaluate_circle), circles on `threads` threads; the rows into
/// result.values when options.keep_points.
GridPass evaluate_grid(const MapPoints& points, const MapOptions& options, int threads,
                       MapResult& result) {
  const MapGrid& grid = points.grid;
  const std::size_t ncol = points.layout.names.size();
  GridPass pass;
  pass.circles.resize(grid.radii);
  pass.ray_rows.assign(static_cast<std::size_t>(grid.radii) * ncol, 0.0);
  pass.ray_reached.assign(grid.radii, 0);
  pass.sides.assign(static_cast<std::size_t>(grid.points()), 0);
  std::atomic<long> done{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  long failure_index = std::numeric_limits<long>::max();
  double* table = options.keep_points ? result.values.data() : nullptr;
  const auto started = std::chrono::steady_clock::now();
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int i = 0; i < grid.radii; ++i) {
    std::exception_ptr circle_failure;
    const long failed = evaluate_circle(points, i, result.ray, table, pass, circle_failure);
    if (failed >= 0) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (failed < failure_index) failure_index = failed, failure = circle_failure;
    }
    done += grid.angles;
#ifdef _OPENMP
    if (omp_get_thread_num() == 0 && options.progress) options.progress(done, grid.points());
#else
    if (options.progress) options.progress(done, grid.points());
#endif
  }
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  if (failure) std::rethrow_exception(failure);
  return pass;
}

/// The drawn arm: --q, else the IK solution at the ray's middle radius (or its nearest
/// reachable point).
void add_arm(const Kernels& kernels, const GridPass& pass, const MapOptions& options,
             std::size_t ncol, MapResult& result) {
  const MapGrid& grid = result.grid;
  const int n = kernels.dof();
  result.arm_q = options.arm_q;
  if (result.arm_q.size() == 0) {
    for (int d = 0; d < grid.radii && result.arm_q.size() == 0; ++d)
      for (int i : {grid.radii / 2 - d, grid.radii / 2 + d})
        if (i >= 0 && i < grid.radii && pass.ray_reached[i] && result.arm_q.size() == 0)
          result.arm_q = Eigen::Map<const Eigen::VectorXd>(&pass.ray_rows[i * ncol + column::q], n);
  }
  if (result.arm_q.size() == n) {
    std::vector<double> frames(12 * kernels.frame_count());
    kernels.frames(result.arm_q.data(), frames.data());
    result.arm.push_back(Eigen::Vector3d::Zero());
    for (int f = 0; f < kernels.frame_count(); ++f)
      result.arm.emplace_back(frames[12 * f], frames[12 * f + 1], frames[12 * f + 2]);
  }
}

}  // namespace

MapResult workspace_map(const Model& model, const Kernels& kernels, const MapOptions& options) {
  validate_grid(options.grid);
  const Selection selection = checked_selection(model, kernels, options);
  const std::string branch =
      options.branch.empty() ? ik_branch_names(model).front() : options.branch;
  const IkSolver solver(model, kernels, branch, options.start);
  const Layout L = make_layout(model, selection);
  MapResult result = empty_result(model, kernels, options, selection, branch, L);
  const MapPoints points(model, kernels, options.grid, selection, solver, L);
  const int threads = map_threads(kernels, options);
  result.threads = threads;
  const GridPass pass = evaluate_grid(points, options, threads, result);
  add_invariance(L, pass, result);
  add_fits(L, pass, options.fit_degree, result);
  add_boundaries(points, result);
  add_interior(points, pass, threads, result);
  add_arm(kernels, pass, options, L.names.size(), result);
  return result;
}

}  // namespace dhgen
