// What a map finds along its ray Φ = 0 (fits, boundaries) and around its circles (singular
// crossings): map_steps.hpp.
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <tuple>
#include <vector>

#include "analysis/map_steps.hpp"

namespace dhgen::map_steps {

namespace {

constexpr double pi = 3.14159265358979323846;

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
/// bisected in Φ (MapPoints::side_at). A sign
/// change whose limit is not near-singular (κ_r >= `near_singular`) is a jump of the IK
/// solution between branches. Runs on `threads` threads; the result does not depend on
/// their number.
std::vector<SingularCrossing> singular_crossings(const MapPoints& points,
                                                 const std::vector<signed char>& sides,
                                                 double near_singular, int threads) {
  const MapGrid& grid = points.grid;
  const auto side_at = [&](double r, double angle, bool report, double* kappa_r,
                           double* sigma_min) {
    return points.side_at(r, angle, report, kappa_r, sigma_min);
  };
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

void add_fits(const Layout& L, const GridPass& pass, int degree, MapResult& result) {
  const MapGrid& grid = result.grid;
  const std::size_t ncol = L.names.size();
  for (std::size_t k = L.first_report; k < ncol; ++k) {
    if (!fitted(L.names[k])) continue;
    std::vector<double> r, y;
    for (int i = 0; i < grid.radii; ++i) {
      const double* row = &pass.ray_rows[i * ncol];
      if (!pass.ray_reached[i] || row[column::singular] != 0) continue;
      double value = row[k];
      if (L.kinds[k] == ColumnKind::plane_angle && !y.empty())
        value = y.back() + std::remainder(value - y.back(), pi);
      r.push_back(row[column::r]);
      y.push_back(value);
    }
    if (static_cast<int>(r.size()) > degree)
      result.fits.push_back(fit_polynomial(L.names[k], r, y, degree));
  }
}

void add_boundaries(const MapPoints& points, MapResult& result) {
  const Model& model = points.model;
  const Kernels& kernels = points.kernels;
  const MapGrid& grid = points.grid;
  const int n = points.n, plane_a = points.plane_a, plane_b = points.plane_b;
  const double reach = reach_bound(model, grid.origin), phi = grid.angle(result.ray);
  const auto reachable_at = [&](double r, double* q) { return points.solve_at(r, phi, q); };
  const auto conditioning_at = [&](const double* q) { return points.conditioning_at(q); };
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
}

void add_interior(const MapPoints& points, const GridPass& pass, int threads, MapResult& result) {
  result.interior =
      singular_crossings(points, pass.sides, points.report_options.near_singular_kappa_r, threads);
}

}  // namespace dhgen::map_steps
