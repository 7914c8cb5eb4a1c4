// Task placement (docs/methods.md §7): the same task — shape, chord length, duration, profile —
// placed at many positions and headings in a plane of the workspace, its energy at each, the
// cheapest and dearest placements, and how well the kinematic and static maps predict them.
//
// A task is drawn in its own frame with its chord (start to end) from (−L/2, 0) to (L/2, 0):
// a line along it, a half-sine bulging by `amplitude` towards +y, an arc through both ends
// sweeping `arc_angle`. A placement moves that frame rigidly: the chord's midpoint to `anchor`
// and the chord's direction to the angle `heading`, in the plane spanned by the two plane axes
// through `origin`. The thesis's chord family (ends on a circle) is chord_placements().
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "analysis/energy.hpp"
#include "analysis/trajectory.hpp"

namespace dhgen {

struct PlacementTask {
  PathKind kind = PathKind::line;
  double length = 0.2;   // chord length L (m)
  double amplitude = 0;  // halfsine (m)
  double arc_angle = 0;  // arc: swept angle (rad), signed, 0 < |angle| < 2π
  Profile profile;
  double duration = 1;  // tf (s)
  int samples = 200;    // N (even)
};

/// Where the task goes: chord midpoint and chord direction, in plane coordinates (m, rad).
struct Placement {
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();
  double heading = 0;
};

/// The plane placements live in: origin (every selected task row) + a e_first + b e_second,
/// where first < second index the selected rows. Two selected rows: origin 0, rows 0 and 1.
struct PlacementPlane {
  Eigen::VectorXd origin;
  int first = 0, second = 1;
};

/// The path of `task` at `placement` (in the selected task rows, `rows` of them).
Path placed_path(const PlacementTask& task, const Placement& placement, const PlacementPlane& plane,
                 int rows);

/// Polar grid: chord midpoints at radius r, polar angle φ for every (r, φ), with heading
/// φ + o for every relative orientation o (o = π/2: tangential, counter-clockwise).
std::vector<Placement> polar_placements(const std::vector<double>& radii,
                                        const std::vector<double>& angles,
                                        const std::vector<double>& orientations = {
                                            1.5707963267948966});
/// Cartesian grid: midpoints at every (x, y), absolute headings.
std::vector<Placement> grid_placements(const std::vector<double>& xs, const std::vector<double>& ys,
                                       const std::vector<double>& headings = {0.0});
/// The thesis's chords: both chord ends on the circle of radius r, the end at polar angle φ,
/// travelling counter-clockwise (chord_on_circle). Throws std::invalid_argument when L > 2r.
std::vector<Placement> chord_placements(const std::vector<double>& radii,
                                        const std::vector<double>& end_angles, double length);

/// One placement's outcome.
struct PlacementResult {
  Placement placement;
  bool ok = false;
  std::string error;                // why not, when !ok (the TrajectoryError or IK message)
  EnergyReport energy;              // when ok
  double kappa_r_middle = 0;        // κ_r at the middle sample (t = tf/2)
  double static_torque_middle = 0;  // ‖g(q)‖ at the middle sample (moving joints)
};

/// Pearson correlation of E with a predictor over the placements that succeeded; nullopt when
/// fewer than 3 succeeded or either is constant.
struct Correlations {
  std::optional<double> kappa_r_middle, static_torque_middle, kappa_r_mean;
};

struct PlacementSweep {
  std::vector<PlacementResult> results;          // in the order of the placements
  std::optional<std::size_t> cheapest, dearest;  // indices of least and largest E (first wins)
  std::size_t failed = 0;
  Correlations correlations;
};

/// Called now and then with (placements done, total), from one thread at a time.
using Progress = std::function<void(std::size_t, std::size_t)>;

/// Runs `task` at every placement (trajectory() then energy()), in parallel over all cores
/// (OpenMP); the result does not depend on the thread count. A placement that fails is
/// recorded, not thrown.
PlacementSweep place(const Model& model, const Kernels& kernels, const PlacementTask& task,
                     const std::vector<Placement>& placements, const PlacementPlane& plane,
                     const TrajectoryOptions& trajectory_options = {},
                     const EnergyOptions& energy_options = {}, const Progress& progress = {});

}  // namespace dhgen
