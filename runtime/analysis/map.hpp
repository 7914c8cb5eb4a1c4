// Workspace maps (docs/methods.md §5 "Workspace maps", §6): the per-point ellipse report
// (manipulability.hpp) over a polar grid of a plane, with the IK solution at every point,
// least-squares fits of the ellipse elements against the radius along Φ = 0, the spread of
// every column around each circle (the 2R's invariance: semi-axes depend on r only and
// Ψ(r, Φ) = ψ(r) + Φ), and the singular boundaries met along Φ = 0.
//
// The grid: points origin + r (cos Φ e_a + sin Φ e_b), where (e_a, e_b) are the plane's two
// base axes (xy, xz or yz) and the third coordinate is the origin's. Radii r0..rf (both ends),
// angles either n over [0, 2π) or phi0..phif (both ends). Points are numbered radius-major:
// index = i_radius * angles + i_angle.
//
// Every point is solved by IK on one branch (IkSolver) and reported on the selected task rows
// and joints; an unreachable point is kept with reachable = false and zeros elsewhere (never
// NaN). The loop runs on OpenMP threads, one circle at a time per thread; the result does not
// depend on the number of threads.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "kernels.hpp"
#include "model.hpp"

namespace dhgen {

/// The plane of a map: two base axes, the first drawn horizontally.
enum class Plane { xy, xz, yz };
const char* to_string(Plane plane);  // "xy", "xz", "yz"
/// "xy", "xz" or "yz"; throws std::invalid_argument naming the text otherwise.
Plane parse_plane(const std::string& text);
/// The plane's axes (0 = x, 1 = y, 2 = z), first then second.
std::pair<int, int> plane_axes(Plane plane);

struct MapGrid {
  double r0 = 0, rf = 0;      // radii (m), both included; 0 <= r0 < rf
  int radii = 0;              // >= 2
  double phi0 = 0, phif = 0;  // angles (rad) when !full_circle, both included; phi0 < phif
  int angles = 0;             // >= 2
  bool full_circle = true;    // angles spread over [0, 2π): phi_j = 2π j / angles
  Plane plane = Plane::xy;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // centre (base frame, m)

  double radius(int i) const;  // r_i
  double angle(int j) const;   // Φ_j
  long points() const { return static_cast<long>(radii) * angles; }  // radii x angles
  Eigen::Vector3d point(int i, int j) const;  // base-frame position of grid point (i, j)
};

/// Parses --radii "r0:rf:n" into grid.r0, rf, radii and --angles "n" or "phi0:phif:n" into the
/// angle fields. Throws std::invalid_argument naming the option and what was expected.
void parse_radii(const std::string& text, MapGrid& grid);
void parse_angles(const std::string& text, MapGrid& grid);
/// The most points a map takes (radii x angles): 2·10⁷, a table of about 5 GB at 30 columns.
constexpr long max_map_points = 20'000'000;
/// Throws std::invalid_argument when n < 2, r0 >= rf, a radius is negative, phi0 >= phif,
/// a number is not finite or there are more than max_map_points points.
void validate_grid(const MapGrid& grid);

struct MapOptions {
  MapGrid grid;
  std::string branch;             // ik_solve's branch name; empty: the model's first
  Eigen::VectorXd start;          // numeric IK: the start of every point (every joint)
  std::vector<int> axes, joints;  // make_selection's axes (0..2) and joints (0-based)
  Eigen::VectorXd arm_q;          // the configuration drawn in figures; empty: the IK
                                  // solution at the middle radius on Φ = 0 (or nearest)
  int fit_degree = 6;             // >= 0
  int threads = 0;                // OpenMP threads; 0: all cores
  bool keep_points = true;        // false: only the per-circle statistics (no MapResult::values)
  /// Called now and then on the calling thread with (points done, total); may be empty.
  std::function<void(long, long)> progress;
};

/// Least-squares polynomial p(r) = Σ c_k r^k fitted by QR on the Vandermonde matrix of the
/// scaled radius t = (r - center) / half_width ∈ [-1, 1] (docs/methods.md §5).
struct Fit {
  std::string column;
  int degree = 0;
  std::vector<double> coefficients;         // c_0..c_d in powers of r (m)
  std::vector<double> scaled_coefficients;  // the same polynomial in powers of t
  double center = 0, half_width = 1;
  double r2 = 0;  // 1 - SS_res / SS_tot (1 when both vanish)
  int samples = 0;
  std::vector<double> sample_r, sample_values;  // the points fitted (angles unwrapped by π)
  double operator()(double r) const;            // evaluated through the scaled form
};

/// A boundary of the reachable region found along Φ = 0: the radius where reachability ends
/// (inner: reachable outside it, outer: inside it), and what ends it, judged at the IK solution
/// q of its last reachable point (docs/methods.md §5, "Boundaries along Φ = 0"):
///  - "singular": κ_r = σ_min/σ_max of the reduced J is at most boundary_singular_kappa_r
///    (σ_min → 0: no joint rate moves the point outward, whatever the limits);
///  - "joint_limit": otherwise, when joints lie within boundary_limit_tolerance of a limit; the
///    one named is the joint whose motion past its limit moves the point outward fastest
///    (J's column along the outward radial direction, first order);
///  - "reach": neither (no configuration reaches beyond, yet J is regular and no joint on a
///    limit would move the point outward).
struct Boundary {
  std::string side;      // "inner" or "outer"
  std::string kind;      // "joint_limit", "singular" or "reach"
  double radius = 0;     // m from the origin
  double sigma_min = 0;  // σ_min of the reduced J at the boundary (m/rad), ~0 when singular
  int joint = 0;         // joint_limit: the joint on its limit (1-based); else 0
  std::string limit;     // joint_limit: "lower" or "upper"; else empty
  double limit_value = 0;  // joint_limit: that limit (rad or m)
};
/// A joint this close (rad or m) to a limit at a boundary's configuration is on it.
constexpr double boundary_limit_tolerance = 1e-6;
/// κ_r at or below which a boundary's configuration is singular: a fold of the reachable
/// region bisected to IK tolerance leaves σ_min ~ √(distance), far below this.
constexpr double boundary_singular_kappa_r = 1e-3;

/// Where a circle of the grid crosses a singular curve between two neighbouring angles: the
/// branch's reachable region ends there (kind "reach", a workspace boundary), or the reduced
/// J's determinant changes sign between two reachable points and is near-singular in the limit
/// (kind "det_sign": the IK solution passes through a singularity, which only a numeric branch
/// does). A sign change whose limit is regular is a jump of the IK solution from one branch to
/// another (kind "branch_switch", numeric branch only; not singular, but the map's columns jump
/// there). Found by bisection in Φ on the circle. Singular circles concentric with the grid
/// cross none of its circles: those are the Boundary entries found along Φ = 0.
struct SingularCrossing {
  std::string kind;                                 // "reach", "det_sign" or "branch_switch"
  double radius = 0, phi = 0;                       // m, rad
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // base frame (m)
  double sigma_min = 0;  // σ_min of the reduced J there (m/rad; reach: on the reachable side)
};

struct MapResult {
  MapGrid grid;
  std::string robot, branch, backend;
  std::vector<int> rows, joints;            // task axes (0..2) and 0-based joints of the report
  std::vector<std::string> columns, units;  // one entry per value column (map.csv)
  /// grid.points() rows of columns.size() values, radius-major (empty unless keep_points).
  std::vector<double> values;
  double value(long point, std::size_t column) const {
    return values[point * columns.size() + column];
  }
  /// Index of a column; throws std::out_of_range naming it.
  std::size_t column(const std::string& name) const;

  long reachable = 0, singular = 0;        // counts of points
  std::vector<Boundary> boundaries;        // along Φ = 0, ascending radius
  std::vector<SingularCrossing> interior;  // on every circle, by radius then angle
  int ray = 0;            // angle index used as "Φ = 0" (the one nearest 0 mod 2π)
  std::vector<Fit> fits;  // along the ray, of the semi-axes, κ_r, κ^a_r, angles
  /// Per column, max over circles of (max - min over the reachable points of the circle);
  /// angle columns use Ψ - Φ (mod π in the plane). Only columns of the ellipse report.
  std::vector<std::pair<std::string, double>> invariance;
  std::optional<double> spread(const std::string& column) const;
  /// The circle of the largest mean κ_r over its reachable points (none if none is).
  std::optional<double> best_kappa_r_radius, best_kappa_r;
  std::vector<Eigen::Vector3d> arm;  // base + every frame origin of the drawn configuration
  Eigen::VectorXd arm_q;
  double seconds = 0;  // wall time of the point loop
  int threads = 1;
};

/// The map of `kernels` (built for `model` at its file's parameters). Throws
/// std::invalid_argument on a bad grid, selection or option (the message names it), or when
/// the plane's axes are not task rows of the model; std::domain_error from the report (M not
/// positive definite).
MapResult workspace_map(const Model& model, const Kernels& kernels, const MapOptions& options);

}  // namespace dhgen
