// CSV tables and gnuplot figures of trajectories, energies and task placements.
#pragma once

#include <string>
#include <vector>

#include "analysis/energy.hpp"
#include "analysis/placement.hpp"
#include "output/csv.hpp"
#include "output/figures.hpp"

namespace dhgen {

/// One row per sample: t; task position, velocity, acceleration per selected row (u_x, ud_x,
/// udd_x, ...); q, qd, qdd per moving joint (q1, qd1, qdd1: 1-based joint numbers); τ static,
/// inertial, total (tau_static1, tau_inertial1, tau1); power per joint under `power` (p1);
/// total power P and its running integral E_cumulative; kappa_r, kappa_a_r.
CsvTable trajectory_table(const Trajectory& trajectory, PowerModel power);

/// Figures of trajectory_table written as `csv_name` (in the same folder): joint velocities,
/// joint accelerations, the torque split per joint, power, cumulative energy. Names are
/// `prefix` + "velocities", "accelerations", "torques", "power", "energy".
std::vector<Figure> trajectory_figures(const Trajectory& trajectory, const std::string& csv_name,
                                       const std::string& title, const std::string& prefix = "");

/// One row per placement: index, anchor a, b (plane coordinates), heading, ok, E, E per joint,
/// kappa_r_mean, omega_mean, kappa_r_middle, static_torque_middle, error ("" when ok). Failed
/// placements have NA in the numeric columns after `ok`.
CsvTable placement_table(const PlacementSweep& sweep);

/// The energy map (E over the anchors, colour-coded; failed placements grey crosses) and E
/// against κ_r and against the static torque at the middle sample, from placement_table
/// written as `csv_name`; axis_a and axis_b name the plane's axes ("x", "y").
std::vector<Figure> placement_figures(const PlacementSweep& sweep, const std::string& csv_name,
                                      const std::string& title, const std::string& axis_a,
                                      const std::string& axis_b);

}  // namespace dhgen
