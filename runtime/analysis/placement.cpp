#include "analysis/placement.hpp"

#include <cmath>
#include <stdexcept>

namespace dhgen {
namespace {

/// Pearson correlation of x and y, nullopt for fewer than 3 pairs or a constant series.
std::optional<double> pearson(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n < 3) return std::nullopt;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= n, my /= n;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0) || !(syy > 0)) return std::nullopt;
  return sxy / std::sqrt(sxx * syy);
}

Eigen::Vector2d rotated(const Eigen::Vector2d& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

PlacementResult run_one(const Model& model, const Kernels& kernels, const PlacementTask& task,
                        const Placement& placement, const PlacementPlane& plane, int rows,
                        const TrajectoryOptions& trajectory_options,
                        const EnergyOptions& energy_options, char* invalid) {
  PlacementResult r;
  r.placement = placement;
  try {
    Motion motion;
    motion.path = placed_path(task, placement, plane, rows);
    motion.profile = task.profile;
    motion.duration = task.duration;
    motion.samples = task.samples;
    const Trajectory tr = trajectory(model, kernels, motion, trajectory_options);
    r.energy = energy(tr, energy_options);
    const int middle = tr.samples() / 2;
    r.kappa_r_middle = tr.kappa_r[middle];
    r.static_torque_middle = tr.tau_static.col(middle).norm();
    r.ok = true;
  } catch (const std::exception& e) {  // recorded: nothing may leave an OpenMP region
    r.error = e.what();
    *invalid = dynamic_cast<const TrajectoryError*>(&e) == nullptr;
  }
  return r;
}

}  // namespace

Path placed_path(const PlacementTask& task, const Placement& placement, const PlacementPlane& plane,
                 int rows) {
  if (!(task.length > 0))
    throw std::invalid_argument("placement: the chord length must be positive");
  // The task in its own frame: chord from (−L/2, 0) to (L/2, 0).
  const double half = task.length / 2;
  const Eigen::Vector2d a = placement.anchor + rotated({-half, 0}, placement.heading);
  const Eigen::Vector2d b = placement.anchor + rotated({half, 0}, placement.heading);
  const Eigen::VectorXd origin = plane.origin.size() ? plane.origin : Eigen::VectorXd::Zero(rows);
  if (origin.size() != rows || plane.first < 0 || plane.second >= rows ||
      plane.first >= plane.second)
    throw std::invalid_argument(
        "placement: the plane needs an origin with one value per task row and two "
        "distinct axes among them");
  const auto embed = [&](const Eigen::Vector2d& p) {
    Eigen::VectorXd u = origin;
    u[plane.first] += p.x();
    u[plane.second] += p.y();
    return u;
  };
  Path path;
  path.kind = task.kind;
  path.from = embed(a);
  path.to = embed(b);
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  if (rows == 3)
    normal[3 - plane.first - plane.second] = plane.second - plane.first == 1 ? 1 : -1;
  else
    normal = Eigen::Vector3d::UnitZ();
  path.normal =
      normal;  // e_first × e_second: positive angles turn from the first axis to the second
  path.amplitude = task.amplitude;
  if (task.kind == PathKind::arc) {
    const double angle = task.arc_angle;
    if (!(std::abs(angle) > 0 && std::abs(angle) < 2 * 3.14159265358979323846))
      throw std::invalid_argument("placement: the arc angle must be in (-2 pi, 2 pi), non-zero");
    // Centre on the chord's perpendicular bisector, (L/2)/tan(θ/2) to its left.
    path.centre =
        embed(placement.anchor + rotated({0, half / std::tan(angle / 2)}, placement.heading));
    path.angle = angle;
  }
  return path;
}

std::vector<Placement> polar_placements(const std::vector<double>& radii,
                                        const std::vector<double>& angles,
                                        const std::vector<double>& orientations) {
  std::vector<Placement> out;
  for (double r : radii)
    for (double phi : angles)
      for (double o : orientations)
        out.push_back({Eigen::Vector2d(r * std::cos(phi), r * std::sin(phi)), phi + o});
  return out;
}

std::vector<Placement> grid_placements(const std::vector<double>& xs, const std::vector<double>& ys,
                                       const std::vector<double>& headings) {
  std::vector<Placement> out;
  for (double x : xs)
    for (double y : ys)
      for (double h : headings) out.push_back({Eigen::Vector2d(x, y), h});
  return out;
}

std::vector<Placement> chord_placements(const std::vector<double>& radii,
                                        const std::vector<double>& end_angles, double length) {
  std::vector<Placement> out;
  for (double r : radii)
    for (double phi : end_angles) {
      const Path chord = chord_on_circle(r, length, phi);
      const Eigen::Vector2d d = chord.to - chord.from;
      out.push_back({(chord.from + chord.to) / 2, std::atan2(d.y(), d.x())});
    }
  return out;
}

PlacementSweep place(const Model& model, const Kernels& kernels, const PlacementTask& task,
                     const std::vector<Placement>& placements, const PlacementPlane& plane,
                     const TrajectoryOptions& trajectory_options,
                     const EnergyOptions& energy_options, const Progress& progress) {
  const int rows = trajectory_options.selection.rows.empty()
                       ? static_cast<int>(model.task.size())
                       : static_cast<int>(trajectory_options.selection.rows.size());
  if (!placements.empty())
    placed_path(task, placements.front(), plane, rows);  // checks the task and plane
  PlacementSweep sweep;
  const std::size_t total = placements.size();
  sweep.results.resize(total);
  std::size_t done = 0;
  std::vector<char> invalid(total, 0);  // bad input rather than a placement that cannot be run
  // A backend that keeps work data (KDL's solvers) runs on one thread.
  const bool parallel = kernels.thread_safe();
  const long count = static_cast<long>(total);
#pragma omp parallel for schedule(dynamic, 8) if (parallel)
  for (long i = 0; i < count; ++i) {
    sweep.results[i] = run_one(model, kernels, task, placements[i], plane, rows, trajectory_options,
                               energy_options, &invalid[i]);
    if (progress) {
#pragma omp critical(dhgen_place_progress)
      {
        ++done;
        if (done % 256 == 0 || done == total) progress(done, total);
      }
    }
  }
  for (std::size_t i = 0; i < total; ++i)
    if (invalid[i]) throw std::invalid_argument("place: " + sweep.results[i].error);
  std::vector<double> E, kappa_middle, torque_middle, kappa_mean;
  for (std::size_t i = 0; i < total; ++i) {
    const PlacementResult& r = sweep.results[i];
    if (!r.ok) {
      ++sweep.failed;
      continue;
    }
    if (!sweep.cheapest || r.energy.E < sweep.results[*sweep.cheapest].energy.E) sweep.cheapest = i;
    if (!sweep.dearest || r.energy.E > sweep.results[*sweep.dearest].energy.E) sweep.dearest = i;
    E.push_back(r.energy.E);
    kappa_middle.push_back(r.kappa_r_middle);
    torque_middle.push_back(r.static_torque_middle);
    kappa_mean.push_back(r.energy.kappa_r_mean);
  }
  sweep.correlations = {pearson(E, kappa_middle), pearson(E, torque_middle),
                        pearson(E, kappa_mean)};
  return sweep;
}

}  // namespace dhgen
