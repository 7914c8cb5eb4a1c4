// The steps of workspace_map (map.cpp): the columns of a row (map_columns.cpp), one point's
// IK and report (on the planar 2R, 16 at a time in vector lanes: map_lanes.cpp), the pass over
// the grid, and what is found along the ray Φ = 0 and around the circles (map_ray.cpp).
// Internal to the runtime.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "analysis/ik.hpp"
#include "analysis/manipulability.hpp"
#include "analysis/map.hpp"

namespace dhgen::map_steps {

/// The columns of map.csv before the report's: r, Φ, x y z, the three flags, q1..qn.
namespace column {
constexpr std::size_t r = 0, phi = 1, position = 2, reachable = 5, singular = 6, near_singular = 7,
                      q = 8;
}

/// How a report column is spread around a circle: plainly, or as Ψ - Φ modulo π.
enum class ColumnKind { other, value, plane_angle };

/// The columns of map.csv and how each is filled from one report.
struct Layout {
  std::vector<std::string> names, units;
  std::vector<ColumnKind> kinds;
  std::size_t first_report = 0;           // index of vel_major
  std::vector<std::size_t> plane_angles;  // indices of the plane_angle columns
  std::size_t kappa_r = 0;                // index of kappa_r
  int m = 0, k = 0, n = 0;

  void add(const std::string& name, const std::string& unit, ColumnKind kind = ColumnKind::value);
};
Layout make_layout(const Model& model, const Selection& s);

/// Fills the report columns of one row (from first_report on).
void fill_report(const Layout& L, const ManipulabilityValues& v, int plane_a, int plane_b,
                 double* row);

/// Running min/max of the report columns around one circle; plane-angle columns apart, as
/// Ψ - Φ (their entries of low and high go unused).
struct CircleStats {
  std::vector<double> low, high;
  std::vector<double> angle_low, angle_high, reference;  // per plane angle; reference: first Ψ - Φ
  long reachable = 0, singular = 0;
  double kappa_sum = 0;
};
CircleStats circle_stats(const Layout& L);
/// Adds `count` consecutive points of a circle, rows `rows` (of the layout's width) at angles
/// phi[k], to its statistics: those whose side (MapPoints::evaluate) is not 0, the reachable.
void accumulate(const Layout& L, const double* rows, int count, const signed char* sides,
                const double* phi, CircleStats& c);

/// How many points of a circle MapPoints::evaluate_lanes takes at once.
constexpr int lane_chunk = 16;
static_assert(lane_chunk % 4 == 0, "the lanes step by 2 or 4 through a chunk");

/// One point of the map: its IK target, its solution and report. Read-only, shared by the
/// threads of the grid's pass.
struct MapPoints {
  const Model& model;
  const Kernels& kernels;
  const MapGrid& grid;
  const Selection& selection;
  const IkSolver& solver;
  const Layout& layout;
  ManipulabilityOptions report_options;
  int plane_a = 0, plane_b = 1, n = 0;
  bool square = false;                           // as many task rows as joints in the report
  std::vector<double> angles, cos_phi, sin_phi;  // of the grid's angles, as MapGrid::point has them
  /// Set when the points can be evaluated in lanes (evaluate_lanes): the planar 2R's closed
  /// form, its 2 x 2 report, unweighted DCI.
  std::optional<IkSolver::Planar2R> lanes;

  MapPoints(const Model& model, const Kernels& kernels, const MapGrid& grid,
            const Selection& selection, const IkSolver& solver, const Layout& layout);
  /// The point at radius r and angle (cos, sin) into p, its IK target into target.
  void place(double r, double cos_angle, double sin_angle, Eigen::Vector3d& p,
             double* target) const;
  bool solve_at(double r, double phi, double* q) const;
  /// Which side of a singular curve a point is on: 2 singular, else the sign of det J (1 when
  /// J is not square).
  signed char side_of(const ManipulabilityValues& v) const;
  /// The row of grid point (r, angle j); 0 when unreachable (the row zero but for r, Φ, x, y,
  /// z), else its side.
  signed char evaluate(double r, int j, double* row) const;
  /// evaluate() of angles j0 .. j0 + count - 1 (count <= lane_chunk) into rows (count rows)
  /// and sides, the same bits, in vector lanes (map_lanes.cpp); where redo[k] is set, row k
  /// and its side are left to evaluate() (near a circle or singular, M not positive).
  /// Requires `lanes`.
  void evaluate_lanes(double r, int j0, int count, double* rows, signed char* sides,
                      bool* redo) const;
  bool lanes_fit() const;
  /// The lanes evaluate_lanes computes at once: 2 (SSE2), or 4 where the processor has AVX2
  /// (widest_lanes(), the default); the rows are the same either way.
  int lane_width = widest_lanes();
  static int widest_lanes();
  /// 0 when (r, angle) is unreachable, else 1 without `report`, or with it the point's side,
  /// κ_r and σ_min.
  signed char side_at(double r, double angle, bool report, double* kappa_r,
                      double* sigma_min) const;
  Conditioning conditioning_at(const double* q) const;
};

/// What the pass over the grid keeps: each circle's statistics, the rows of the ray, each
/// point's side (MapPoints::evaluate).
struct GridPass {
  std::vector<CircleStats> circles;
  std::vector<double> ray_rows;
  std::vector<char> ray_reached;
  std::vector<signed char> sides;
};

/// The invariance spreads, the counts and the best κ_r circle.
void add_invariance(const Layout& L, const GridPass& pass, MapResult& result);
/// Fits along the ray, over its reachable, non-singular points; plane angles unwrapped by π.
void add_fits(const Layout& L, const GridPass& pass, int degree, MapResult& result);
/// The boundaries along the ray (MapResult::boundaries).
void add_boundaries(const MapPoints& points, MapResult& result);
/// The singular crossings of every circle (MapResult::interior), on `threads` threads.
void add_interior(const MapPoints& points, const GridPass& pass, int threads, MapResult& result);

}  // namespace dhgen::map_steps
