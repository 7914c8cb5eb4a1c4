// The columns of a map's rows and their statistics around each circle (map_steps.hpp).
#include <Eigen/Core>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "analysis/map_steps.hpp"

namespace dhgen::map_steps {

namespace {
constexpr double pi = 3.14159265358979323846;
}  // namespace

void Layout::add(const std::string& name, const std::string& unit, ColumnKind kind) {
  if (kind == ColumnKind::plane_angle) plane_angles.push_back(names.size());
  names.push_back(name);
  units.push_back(unit);
  kinds.push_back(kind);
}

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
  assert(L.names.size() == column::q + static_cast<std::size_t>(L.n));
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
  L.kappa_r = L.names.size();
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

namespace {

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

}  // namespace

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

namespace {

/// std::nearbyint(v) in the default rounding mode (to nearest, ties to even), without its
/// library call (x86-64's baseline has no rounding instruction): below 2^52 in magnitude,
/// adding and subtracting 2^52 rounds |v| to an integer, exactly as nearbyint does; from 2^52
/// on (and NaN) v is returned.
double nearest_integer(double v) {
  constexpr double two_52 = 4503599627370496.0;
  const double a = std::abs(v);
  if (!(a < two_52)) return v;
  return std::copysign((a + two_52) - two_52, v);
}

/// Ψ - Φ within π/2 of `reference`, the first one seen (`first`: this one).
double relative_angle(double psi, double phi, double& reference, bool first) {
  const double d = psi - phi;
  if (first) reference = d;
  const double x = d - reference;
  return reference + (x - pi * nearest_integer(x * (1 / pi)));
}

}  // namespace

void accumulate(const Layout& L, const double* rows, int count, const signed char* sides,
                const double* phi, CircleStats& c) {
  const std::size_t ncol = L.names.size();
  const long reachable_before = c.reachable;
  long reachable = c.reachable, singular = c.singular;
  double kappa_sum = c.kappa_sum;
  for (int k = 0; k < count; ++k) {
    if (sides[k] == 0) continue;
    const double* row = rows + k * ncol;
    ++reachable;
    singular += row[column::singular] != 0;
    kappa_sum += row[L.kappa_r];
  }
  c.reachable = reachable, c.singular = singular, c.kappa_sum = kappa_sum;
  // Point by point, every column at once (the compiler's vector min and max, whose operand
  // order is std::min's and std::max's): each column over the points in their order.
  double* __restrict low = c.low.data();
  double* __restrict high = c.high.data();
  for (int k = 0; k < count; ++k) {
    if (sides[k] == 0) continue;
    const double* __restrict row = rows + k * ncol;
    for (std::size_t i = L.first_report; i < ncol; ++i)
      low[i] = std::min(low[i], row[i]), high[i] = std::max(high[i], row[i]);
  }
  for (std::size_t a = 0; a < L.plane_angles.size(); ++a) {
    long seen = reachable_before;
    double low = c.angle_low[a], high = c.angle_high[a], reference = c.reference[a];
    for (int k = 0; k < count; ++k) {
      if (sides[k] == 0) continue;
      const double x =
          relative_angle(rows[k * ncol + L.plane_angles[a]], phi[k], reference, seen++ == 0);
      low = std::min(low, x), high = std::max(high, x);
    }
    c.angle_low[a] = low, c.angle_high[a] = high, c.reference[a] = reference;
  }
}

namespace {

/// The spread of column k around circle c (max - min; Ψ - Φ for plane angles).
double circle_spread(const Layout& L, const CircleStats& c, std::size_t k) {
  const auto a = std::find(L.plane_angles.begin(), L.plane_angles.end(), k);
  if (a == L.plane_angles.end()) return c.high[k] - c.low[k];
  return c.angle_high[a - L.plane_angles.begin()] - c.angle_low[a - L.plane_angles.begin()];
}

}  // namespace

void add_invariance(const Layout& L, const GridPass& pass, MapResult& result) {
  const MapGrid& grid = result.grid;
  const std::size_t ncol = L.names.size();
  std::vector<double> spread(ncol, 0.0);
  double best_mean = -1;
  for (int i = 0; i < grid.radii; ++i) {
    const CircleStats& c = pass.circles[i];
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
}

}  // namespace dhgen::map_steps
