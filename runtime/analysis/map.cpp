#include "analysis/map.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "analysis/ik.hpp"
#include "analysis/manipulability.hpp"
#include "output/csv.hpp"
#include "system/huge_pages.hpp"

namespace dhgen {

namespace {

constexpr double pi = 3.14159265358979323846;

/// "a:b:n" -> (a, b, n); `option` names the option in errors.
void parse_range(const std::string& text, const std::string& option, double& first, double& last,
                 int& count) {
  const auto c1 = text.find(':'), c2 = c1 == std::string::npos ? c1 : text.find(':', c1 + 1);
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument(option + ": '" + text + "': " + why);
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

const char* to_string(Plane plane) {
  switch (plane) {
    case Plane::xy: return "xy";
    case Plane::xz: return "xz";
    case Plane::yz: return "yz";
  }
  return "";
}

Plane parse_plane(const std::string& text) {
  for (Plane p : {Plane::xy, Plane::xz, Plane::yz})
    if (text == to_string(p)) return p;
  throw std::invalid_argument("--plane: '" + text + "' is not a plane; expected xy, xz or yz");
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
  parse_range(text, "--radii", grid.r0, grid.rf, grid.radii);
}

void parse_angles(const std::string& text, MapGrid& grid) {
  if (text.find(':') != std::string::npos) {
    parse_range(text, "--angles", grid.phi0, grid.phif, grid.angles);
    grid.full_circle = false;
    return;
  }
  double first = 0, last = 2 * pi;
  parse_range("0:1:" + text, "--angles", first, last, grid.angles);
  grid.full_circle = true;
  grid.phi0 = 0;
  grid.phif = 2 * pi;
}

void validate_grid(const MapGrid& g) {
  const auto fail = [](const std::string& why) { throw std::invalid_argument(why); };
  if (!std::isfinite(g.r0) || !std::isfinite(g.rf)) fail("--radii: the radii must be finite");
  if (g.radii < 2) fail("--radii: expected at least 2 radii, got " + std::to_string(g.radii));
  if (g.r0 < 0)
    fail("--radii: radii are distances from --origin, got a negative first radius " +
         format_number(g.r0));
  if (!(g.r0 < g.rf))
    fail("--radii: expected r0 < rf, got " + format_number(g.r0) + " and " + format_number(g.rf));
  if (g.angles < 2) fail("--angles: expected at least 2 angles, got " + std::to_string(g.angles));
  if (!g.full_circle && (!std::isfinite(g.phi0) || !std::isfinite(g.phif) || !(g.phi0 < g.phif)))
    fail("--angles: expected phi0 < phif (rad), got " + format_number(g.phi0) + " and " +
         format_number(g.phif));
  if (!g.origin.allFinite()) fail("--origin: expected finite coordinates");
  if (g.points() > max_map_points)
    fail("--radii, --angles: " + std::to_string(g.radii) + " x " + std::to_string(g.angles) +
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

namespace {

/// How a report column is spread around a circle: plainly, or as Ψ - Φ modulo π.
enum class ColumnKind { other, value, plane_angle };

/// The columns of map.csv and how each is filled from one report.
struct Layout {
  std::vector<std::string> names, units;
  std::vector<ColumnKind> kinds;
  std::size_t first_report = 0;           // index of vel_major
  std::vector<std::size_t> plane_angles;  // indices of the plane_angle columns
  int m = 0, k = 0, n = 0;

  void add(const std::string& name, const std::string& unit, ColumnKind kind = ColumnKind::value) {
    if (kind == ColumnKind::plane_angle) plane_angles.push_back(names.size());
    names.push_back(name);
    units.push_back(unit);
    kinds.push_back(kind);
  }
};

Layout make_layout(const Model& model, const Selection& s) {
  Layout L;
  L.m = static_cast<int>(s.rows.size());
  L.k = static_cast<int>(s.joints.size());
  L.n = model.dof();
  std::vector<std::string> joint_unit;
  for (const Link& link : model.links)
    if (link.joint != JointType::fixed)
      joint_unit.push_back(link.joint == JointType::prismatic ? "m" : "rad");
  for (const char* c : {"r", "phi", "x", "y", "z"})
    L.add(c, c == std::string("phi") ? "rad" : "m", ColumnKind::other);
  for (const char* c : {"reachable", "singular", "near_singular"})
    L.add(c, "1 (0 or 1)", ColumnKind::other);
  for (int j = 0; j < L.n; ++j)
    L.add("q" + std::to_string(j + 1), joint_unit[j], ColumnKind::other);
  L.first_report = L.names.size();
  for (const std::string e : {"vel", "acc"}) {
    const std::string per = e == "vel" ? "m/s per unit |qd|" : "m/s^2 per unit |tau~|";
    L.add(e + "_major", per);
    if (L.m == 3) L.add(e + "_mid", per);
    L.add(e + "_minor", per);
    if (L.m == 2) {
      L.add(e + "_angle", "rad", ColumnKind::plane_angle);
    } else {
      for (int r : s.rows) L.add(e + "_angle_" + axis_name(model.task[r]), "rad");
      L.add(e + "_plane_major", per);  // the ellipsoid's shadow on the map's plane
      L.add(e + "_plane_minor", per);
      L.add(e + "_plane_angle", "rad", ColumnKind::plane_angle);
    }
  }
  L.add("kappa_r", "1");
  L.add("kappa_a_r", "1");
  L.add("w", "(m/rad)^" + std::to_string(L.m));
  L.add("sigma_min", "m/rad");
  L.add("dci", "(kg m^2)^2");
  L.add("det_M", "(kg m^2)^" + std::to_string(L.k));
  for (int r : s.rows) L.add(std::string("acc_center_") + axis_name(model.task[r]), "m/s^2");
  for (int j : s.joints)
    L.add("tau_static_" + std::to_string(j + 1), joint_unit[j] == "m" ? "N" : "N m");
  return L;
}

/// The shadow of an ellipsoid (semi-axes s, axes U in task rows x, y, z) on the plane (a, b):
/// the image of the unit sphere under P U S, P picking rows a and b. Writes major, minor, angle.
void plane_shadow(const EllipsoidValues& e, int a, int b, double* out) {
  Eigen::MatrixXd G(2, 3);
  for (int i = 0; i < 3; ++i) {
    G(0, i) = e.axes(a, i) * e.semi_axes(i);
    G(1, i) = e.axes(b, i) * e.semi_axes(i);
  }
  const Ellipsoid shadow = ellipsoid_of_map(G);
  out[0] = shadow.semi_axes(0);
  out[1] = shadow.semi_axes(1);
  out[2] = shadow.angles(0);
}

/// Fills the report columns of one row (from first_report on).
void fill_report(const Layout& L, const ManipulabilityValues& v, int plane_a, int plane_b,
                 double* row) {
  double* out = row + L.first_report;
  for (const EllipsoidValues* e : {&v.velocity, &v.acceleration}) {
    for (int i = 0; i < L.m; ++i) *out++ = e->semi_axes(i);
    for (int i = 0; i < e->angles.size(); ++i) *out++ = e->angles(i);
    if (L.m == 3) {
      plane_shadow(*e, plane_a, plane_b, out);
      out += 3;
    }
  }
  *out++ = v.kinematic.kappa_r;
  *out++ = v.acceleration.kappa_r;
  *out++ = v.kinematic.w;
  *out++ = v.kinematic.sigma_min;
  *out++ = v.dci;
  *out++ = v.det_M;
  for (int i = 0; i < L.m; ++i) *out++ = v.acceleration_center(i) + 0.0;
  for (int j = 0; j < L.k; ++j) *out++ = v.static_torque(j) + 0.0;
}

/// Running min/max of the report columns around one circle; plane-angle columns apart, as
/// Ψ - Φ (their entries of low and high go unused).
struct CircleStats {
  std::vector<double> low, high;
  std::vector<double> angle_low, angle_high, reference;  // per plane angle; reference: first Ψ - Φ
  long reachable = 0, singular = 0;
  double kappa_sum = 0;
};

CircleStats circle_stats(const Layout& L) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  CircleStats c;
  c.low.assign(L.names.size(), inf);
  c.high.assign(L.names.size(), -inf);
  c.angle_low.assign(L.plane_angles.size(), inf);
  c.angle_high.assign(L.plane_angles.size(), -inf);
  c.reference.assign(L.plane_angles.size(), 0.0);
  return c;
}

/// Ψ - Φ within π/2 of `reference`, the first one seen (`first`: this one).
double relative_angle(double psi, double phi, double& reference, bool first) {
  const double d = psi - phi;
  if (first) reference = d;
  const double x = d - reference;
  return reference + (x - pi * std::nearbyint(x * (1 / pi)));
}

void accumulate(const Layout& L, const double* row, double phi, std::size_t kappa_column,
                CircleStats& c) {
  const bool first = c.reachable == 0;
  ++c.reachable;
  c.singular += row[6] != 0;
  c.kappa_sum += row[kappa_column];
  for (std::size_t i = L.first_report; i < L.names.size(); ++i) {
    c.low[i] = std::min(c.low[i], row[i]);
    c.high[i] = std::max(c.high[i], row[i]);
  }
  for (std::size_t a = 0; a < L.plane_angles.size(); ++a) {
    const double x = relative_angle(row[L.plane_angles[a]], phi, c.reference[a], first);
    c.angle_low[a] = std::min(c.angle_low[a], x);
    c.angle_high[a] = std::max(c.angle_high[a], x);
  }
}

/// The spread of column k around circle c (max - min; Ψ - Φ for plane angles).
double circle_spread(const Layout& L, const CircleStats& c, std::size_t k) {
  const auto a = std::find(L.plane_angles.begin(), L.plane_angles.end(), k);
  if (a == L.plane_angles.end()) return c.high[k] - c.low[k];
  return c.angle_high[a - L.plane_angles.begin()] - c.angle_low[a - L.plane_angles.begin()];
}

/// Binomial expansion of Σ a_j ((r - c)/h)^j into powers of r.
std::vector<double> powers_of_r(const Eigen::VectorXd& a, double c, double h) {
  const int d = static_cast<int>(a.size()) - 1;
  std::vector<double> out(d + 1, 0.0);
  for (int j = 0; j <= d; ++j) {
    double binomial = 1;  // C(j, k)
    for (int k = 0; k <= j; ++k) {
      out[k] += a(j) * binomial * std::pow(-c, j - k) / std::pow(h, j);
      binomial = binomial * (j - k) / (k + 1);
    }
  }
  for (double& x : out) x += 0.0;
  return out;
}

/// Least squares by column-pivoted Householder QR on the scaled Vandermonde matrix.
Fit fit_polynomial(const std::string& column, const std::vector<double>& r,
                   const std::vector<double>& y, int degree) {
  Fit f;
  f.column = column;
  f.degree = degree;
  f.samples = static_cast<int>(r.size());
  f.sample_r = r;
  f.sample_values = y;
  const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
  f.center = (*lo + *hi) / 2;
  f.half_width = *hi > *lo ? (*hi - *lo) / 2 : 1.0;
  const int N = f.samples;
  Eigen::MatrixXd V(N, degree + 1);
  Eigen::VectorXd Y(N);
  for (int i = 0; i < N; ++i) {
    const double t = (r[i] - f.center) / f.half_width;
    double p = 1;
    for (int j = 0; j <= degree; ++j, p *= t) V(i, j) = p;
    Y(i) = y[i];
  }
  const Eigen::VectorXd a = V.colPivHouseholderQr().solve(Y);
  f.scaled_coefficients.assign(a.data(), a.data() + a.size());
  for (double& x : f.scaled_coefficients) x += 0.0;
  f.coefficients = powers_of_r(a, f.center, f.half_width);
  const double mean = Y.mean();
  const double ss_res = (V * a - Y).squaredNorm(), ss_tot = (Y.array() - mean).square().sum();
  f.r2 = ss_tot > 0 ? 1 - ss_res / ss_tot : (ss_res == 0 ? 1.0 : 0.0);
  return f;
}

/// The columns fitted against r: semi-axes, κ_r, κ^a_r and the major-axis angles.
bool fitted(const std::string& name) {
  for (const char* prefix : {"vel_", "acc_"})
    if (name.rfind(prefix, 0) == 0 && name.find("center") == std::string::npos) return true;
  return name == "kappa_r" || name == "kappa_a_r";
}

/// Upper bound of the distance from `origin` to any reachable end point.
double reach_bound(const Model& model, const Eigen::Vector3d& origin) {
  const NumericModel numeric = evaluate_model(model);
  double reach = origin.norm();
  for (std::size_t i = 0; i < numeric.links.size(); ++i) {
    const NumericLink& l = numeric.links[i];
    reach += std::hypot(l.a, l.d);
    if (l.joint == JointType::prismatic) {
      const Link& link = model.links[i];
      reach +=
          link.q_min && link.q_max ? std::max(std::abs(*link.q_min), std::abs(*link.q_max)) : 10.0;
    }
  }
  return 1.05 * reach + 1e-3;  // beyond the farthest point, so that the outer boundary is crossed
}

/// The boundary on `side` at `radius` whose last reachable point has the IK solution q
/// (dof() values), judged as Boundary says. outward[j]: the rate (m/rad or m/m) at which joint
/// j moves the point out of the reachable region, along the ray.
Boundary classify_boundary(const char* side, double radius, const double* q,
                           const JointLimits& limits, const Conditioning& c,
                           const std::vector<double>& outward) {
  Boundary b{side, "reach", radius, c.sigma_min, 0, "", 0.0};
  if (c.kappa_r <= boundary_singular_kappa_r) {
    b.kind = "singular";
    return b;
  }
  double fastest = 0;
  for (Eigen::Index j = 0; j < limits.lower.size(); ++j)
    for (const auto& [bound, name, past] :
         {std::tuple<double, const char*, double>(limits.lower[j], "lower", -1.0),
          std::tuple<double, const char*, double>(limits.upper[j], "upper", 1.0)})
      if (std::isfinite(bound) && std::abs(q[j] - bound) <= boundary_limit_tolerance &&
          past * outward[j] > fastest) {
        fastest = past * outward[j];
        b.kind = "joint_limit", b.joint = static_cast<int>(j) + 1, b.limit = name;
        b.limit_value = bound;
      }
  return b;
}

/// The singular crossings of every circle (MapResult::interior): neighbouring angles whose
/// sides differ (`sides`: per grid point, 0 unreachable, 2 singular, else the sign of det J),
/// bisected in Φ. side_at(r, phi, report, &kappa_r, &sigma_min) solves one point: 0 when
/// unreachable, else 1 without `report`, or with it the point's side, κ_r and σ_min. A sign
/// change whose limit is not near-singular (κ_r >= `near_singular`) is a jump of the IK
/// solution between branches. Runs on `threads` threads; the result does not depend on
/// their number.
template <class SideAt>
std::vector<SingularCrossing> singular_crossings(const MapGrid& grid,
                                                 const std::vector<signed char>& sides,
                                                 const SideAt& side_at, double near_singular,
                                                 int threads) {
  struct Edge {
    int i, j;
    signed char from;  // the side at angle j
    bool reach;        // reachability ends (else det J changes sign)
  };
  std::vector<Edge> edges;
  const int A = grid.angles, last = grid.full_circle ? A : A - 1;
  for (int i = 0; i < grid.radii; ++i) {
    if (grid.radius(i) == 0) continue;  // one point, not a circle
    for (int j = 0; j < last; ++j) {
      const signed char a = sides[static_cast<std::size_t>(i) * A + j],
                        b = sides[static_cast<std::size_t>(i) * A + (j + 1) % A];
      if ((a == 0) != (b == 0) || a * b == -1) edges.push_back({i, j, a, (a == 0) != (b == 0)});
    }
  }
  const auto [plane_a, plane_b] = plane_axes(grid.plane);
  std::vector<SingularCrossing> crossings(edges.size());
  std::mutex failure_mutex;
  std::exception_ptr failure;
  long failure_index = std::numeric_limits<long>::max();
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (long e = 0; e < static_cast<long>(edges.size()); ++e) {
    const Edge& edge = edges[e];
    try {
      const double r = grid.radius(edge.i), start = grid.angle(edge.j);
      const double step = grid.full_circle ? 2 * pi / A : grid.angle(edge.j + 1) - start;
      double kappa_r = 0, sigma_min = 0;
      const auto same = [&](double phi) {
        const signed char side = side_at(r, phi, !edge.reach, &kappa_r, &sigma_min);
        return edge.reach ? (side != 0) == (edge.from != 0) : side == edge.from;
      };
      double in = start, out = start + step;  // in: on the side of angle j
      for (int b = 0; b < 40; ++b) {
        const double mid = (in + out) / 2;
        (same(mid) ? in : out) = mid;
      }
      double phi = edge.reach && edge.from == 0 ? out : in;  // reach: the reachable side
      side_at(r, phi, true, &kappa_r, &sigma_min);
      if (grid.full_circle && phi >= 2 * pi) phi -= 2 * pi;
      SingularCrossing& c = crossings[e];
      c.kind = edge.reach ? "reach" : kappa_r < near_singular ? "det_sign" : "branch_switch";
      c.radius = r;
      c.phi = phi;
      c.point = grid.origin;
      c.point[plane_a] += r * std::cos(phi);
      c.point[plane_b] += r * std::sin(phi);
      c.point.array() += 0.0;
      c.sigma_min = sigma_min;
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (e < failure_index) failure_index = e, failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return crossings;
}

}  // namespace

MapResult workspace_map(const Model& model, const Kernels& kernels, const MapOptions& options) {
  const MapGrid& grid = options.grid;
  validate_grid(grid);
  require_joint_count(model.name, kernels.dof());  // the points' stack buffers hold max_joints
  if (options.fit_degree < 0 || options.fit_degree > 20)
    throw std::invalid_argument("--fit-degree: expected 0 to 20, got " +
                                std::to_string(options.fit_degree));
  if (options.threads < 0) throw std::invalid_argument("--threads: expected 0 (all cores) or more");
  const int plane_a = plane_axes(grid.plane).first, plane_b = plane_axes(grid.plane).second;
  for (int axis : {plane_a, plane_b})
    if (std::find(model.task.begin(), model.task.end(), axis) == model.task.end())
      throw std::invalid_argument(std::string("--plane ") + to_string(grid.plane) + ": " +
                                  axis_name(axis) + " is not a task row of " + model.name +
                                  ", so its points cannot be reached by IK");
  const Selection selection = make_selection(model, options.axes, options.joints);
  if (selection.rows.size() < 2)
    throw std::invalid_argument("--rows: a map needs at least 2 task rows (an ellipse), got 1");
  const std::string branch =
      options.branch.empty() ? ik_branch_names(model).front() : options.branch;
  const IkSolver solver(model, kernels, branch, options.start);
  const Layout L = make_layout(model, selection);
  const std::size_t ncol = L.names.size();
  const std::size_t kappa_column =
      std::find(L.names.begin(), L.names.end(), "kappa_r") - L.names.begin();
  ManipulabilityOptions report_options;
  report_options.sample = false;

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
    const std::size_t size = static_cast<std::size_t>(grid.points()) * ncol;
    result.values.reserve(size);
    advise_huge_pages(result.values.data(), static_cast<std::ptrdiff_t>(size));
    result.values.assign(size, 0.0);
  }
  // "Φ = 0": the angle nearest 0 modulo 2π.
  for (int j = 1; j < grid.angles; ++j)
    if (std::abs(std::remainder(grid.angle(j), 2 * pi)) <
        std::abs(std::remainder(grid.angle(result.ray), 2 * pi)))
      result.ray = j;

  // One point: IK, then the report; the row is zero but for r, Φ, x, y, z when unreachable.
  const int n = kernels.dof();
  const bool square = selection.rows.size() == selection.joints.size();
  // The IK target of the point at radius r and angle (cos, sin) into p and target.
  const auto place = [&](double r, double cos_phi, double sin_phi, Eigen::Vector3d& p,
                         double* target) {
    p = grid.origin;
    p[plane_a] += r * cos_phi;
    p[plane_b] += r * sin_phi;
    for (std::size_t t = 0; t < model.task.size(); ++t) target[t] = p[model.task[t]];
  };
  const auto solve_at = [&](double r, double phi, double* q) {
    Eigen::Vector3d p;
    double target[3];
    place(r, std::cos(phi), std::sin(phi), p, target);
    return solver.solve(target, q);
  };
  // Which side of a singular curve a point is on: 0 unreachable, 2 singular, else the sign
  // of det J (1 when J is not square).
  const auto side_of = [&](const ManipulabilityValues& v) -> signed char {
    if (v.kinematic.singular) return 2;
    return square && v.det_J < 0 ? -1 : 1;
  };
  std::vector<double> angles(grid.angles), cos_phi(grid.angles),
      sin_phi(grid.angles);  // as MapGrid::point has them
  for (int j = 0; j < grid.angles; ++j)
    angles[j] = grid.angle(j), cos_phi[j] = std::cos(angles[j]), sin_phi[j] = std::sin(angles[j]);
  const auto evaluate = [&](double r, int j, double* row) -> signed char {
    Eigen::Vector3d p;
    double target[3], q[max_joints], sin_q[max_joints], cos_q[max_joints];
    place(r, cos_phi[j], sin_phi[j], p, target);
    std::fill(row, row + ncol, 0.0);
    row[0] = r;
    row[1] = angles[j];
    for (int c = 0; c < 3; ++c) row[2 + c] = p[c] + 0.0;
    if (!solver.solve(target, q, sin_q, cos_q)) return 0;
    ManipulabilityValues v;
    manipulability_values(kernels, q, sin_q, cos_q, selection, report_options, v);
    row[5] = 1;
    row[6] = v.kinematic.singular;
    row[7] = v.near_singular;
    for (int c = 0; c < n; ++c) row[8 + c] = q[c] + 0.0;
    fill_report(L, v, plane_a, plane_b, row);
    return side_of(v);
  };

  std::vector<CircleStats> circles(grid.radii);
  std::vector<double> ray_rows(static_cast<std::size_t>(grid.radii) * ncol, 0.0);
  std::vector<char> ray_reached(grid.radii, 0);
  std::vector<signed char> sides(static_cast<std::size_t>(grid.points()), 0);
  std::atomic<long> done{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  long failure_index = std::numeric_limits<long>::max();
  int threads = 1;
#ifdef _OPENMP
  // A backend that keeps mutable work data (KDL's solvers) runs on one thread.
  threads = !kernels.thread_safe() ? 1
            : options.threads > 0  ? options.threads
                                   : omp_get_max_threads();
#endif
  result.threads = threads;
  const auto started = std::chrono::steady_clock::now();
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int i = 0; i < grid.radii; ++i) {
    CircleStats& c = circles[i] = circle_stats(L);
    std::vector<double> scratch(ncol);
    const double r = grid.radius(i);
    for (int j = 0; j < grid.angles; ++j) {
      const long index = static_cast<long>(i) * grid.angles + j;
      double* row = options.keep_points ? &result.values[index * ncol] : scratch.data();
      try {
        sides[index] = evaluate(r, j, row);
        if (sides[index] != 0) accumulate(L, row, angles[j], kappa_column, c);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (index < failure_index) failure_index = index, failure = std::current_exception();
        break;
      }
      if (j == result.ray) {
        std::copy(row, row + ncol, &ray_rows[i * ncol]);
        ray_reached[i] = row[5] != 0;
      }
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

  // Invariance spreads, counts and the best κ_r circle.
  std::vector<double> spread(ncol, 0.0);
  double best_mean = -1;
  for (int i = 0; i < grid.radii; ++i) {
    const CircleStats& c = circles[i];
    result.reachable += c.reachable;
    result.singular += c.singular;
    if (c.reachable == 0) continue;
    for (std::size_t k = L.first_report; k < ncol; ++k)
      spread[k] = std::max(spread[k], circle_spread(L, c, k));
    const double mean = c.kappa_sum / c.reachable;
    if (mean > best_mean) {
      best_mean = mean;
      result.best_kappa_r_radius = grid.radius(i);
      result.best_kappa_r = mean;
    }
  }
  if (result.reachable > 0)
    for (std::size_t k = L.first_report; k < ncol; ++k)
      result.invariance.emplace_back(L.names[k], spread[k]);

  // Fits along the ray, over its reachable, non-singular points; plane angles unwrapped by π.
  for (std::size_t k = L.first_report; k < ncol; ++k) {
    if (!fitted(L.names[k])) continue;
    std::vector<double> r, y;
    for (int i = 0; i < grid.radii; ++i) {
      const double* row = &ray_rows[i * ncol];
      if (!ray_reached[i] || row[6] != 0) continue;
      double value = row[k];
      if (L.kinds[k] == ColumnKind::plane_angle && !y.empty())
        value = y.back() + std::remainder(value - y.back(), pi);
      r.push_back(row[0]);
      y.push_back(value);
    }
    if (static_cast<int>(r.size()) > options.fit_degree)
      result.fits.push_back(fit_polynomial(L.names[k], r, y, options.fit_degree));
  }

  // Boundaries along the ray: ends of the reachable intervals, found by bisection on IK
  // success, each classified at its last reachable point (joint limit, singular or reach);
  // r = 0 counts as an inner boundary when J is singular there.
  const double reach = reach_bound(model, grid.origin), phi = grid.angle(result.ray);
  const auto reachable_at = [&](double r, double* q) { return solve_at(r, phi, q); };
  const auto conditioning_at = [&](const double* q) {
    ManipulabilityValues v;
    manipulability_values(kernels, q, selection, report_options, v);
    return v.kinematic;
  };
  const JointLimits limits = joint_limits(model);
  // Per joint, the rate at which it moves the end point along the ray (the radial direction
  // at Φ = 0 in the plane), times `sign` (+1 outward of an outer boundary, -1 of an inner one).
  const auto outward_at = [&](const double* q, double sign) {
    std::vector<double> J(static_cast<std::size_t>(kernels.task_rows()) * n), rate(n, 0.0);
    kernels.jacobian(q, J.data());
    for (std::size_t t = 0; t < model.task.size(); ++t) {
      const double along = model.task[t] == plane_a   ? std::cos(phi)
                           : model.task[t] == plane_b ? std::sin(phi)
                                                      : 0.0;
      for (int j = 0; j < n; ++j) rate[j] += sign * along * J[j * kernels.task_rows() + t];
    }
    return rate;
  };
  constexpr int line_samples = 256;
  double q[max_joints];
  bool previous = reachable_at(0, q);
  if (previous) {
    const Conditioning c = conditioning_at(q);
    if (c.sigma_min <= 1e-6 * c.sigma_max)
      result.boundaries.push_back(
          classify_boundary("inner", 0.0, q, limits, c, outward_at(q, -1.0)));
  }
  for (int s = 1; s <= line_samples; ++s) {
    const double r = reach * s / line_samples;
    const bool now = reachable_at(r, q);
    if (now == previous) continue;
    double in = reach * (s - 1) / line_samples, out = r;  // in: reachable side
    if (now) std::swap(in, out);
    for (int b = 0; b < 60; ++b) {
      const double mid = (in + out) / 2;
      (reachable_at(mid, q) ? in : out) = mid;
    }
    reachable_at(in, q);
    result.boundaries.push_back(classify_boundary(now ? "inner" : "outer", in, q, limits,
                                                  conditioning_at(q),
                                                  outward_at(q, now ? -1.0 : 1.0)));
    previous = now;
  }

  const auto side_at = [&](double r, double angle, bool report, double* kappa_r,
                           double* sigma_min) -> signed char {
    double q[max_joints];
    if (!solve_at(r, angle, q)) return 0;
    if (!report) return 1;
    ManipulabilityValues v;
    manipulability_values(kernels, q, selection, report_options, v);
    *kappa_r = v.kinematic.kappa_r;
    *sigma_min = v.kinematic.sigma_min;
    return side_of(v);
  };
  result.interior =
      singular_crossings(grid, sides, side_at, report_options.near_singular_kappa_r, threads);

  // The drawn arm: --q, else the IK solution at the ray's middle radius (or its nearest
  // reachable point).
  result.arm_q = options.arm_q;
  if (result.arm_q.size() == 0) {
    for (int d = 0; d < grid.radii && result.arm_q.size() == 0; ++d)
      for (int i : {grid.radii / 2 - d, grid.radii / 2 + d})
        if (i >= 0 && i < grid.radii && ray_reached[i] && result.arm_q.size() == 0)
          result.arm_q = Eigen::Map<const Eigen::VectorXd>(&ray_rows[i * ncol + 8], n);
  }
  if (result.arm_q.size() == n) {
    std::vector<double> frames(12 * kernels.frame_count());
    kernels.frames(result.arm_q.data(), frames.data());
    result.arm.push_back(Eigen::Vector3d::Zero());
    for (int f = 0; f < kernels.frame_count(); ++f)
      result.arm.emplace_back(frames[12 * f], frames[12 * f + 1], frames[12 * f + 2]);
  }
  return result;
}

}  // namespace dhgen
