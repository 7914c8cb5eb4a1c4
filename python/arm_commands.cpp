// The commands of the command line as Arm methods (issue #27 §2): compare, ik, place, identify,
// urdf and generate. Each calls the library function its command calls and returns the object
// that the command's --json prints (runtime/output/command_json.hpp, generator/
// generation_json.hpp), as Python data, with the same numbers. Also the motion settings that
// arm.energy and arm.place share (motion_settings: selection, branch, profile, power model).
#include <pybind11/stl.h>

#include <Eigen/LU>

#include <cmath>
#include <filesystem>

#include "analysis/compare.hpp"
#include "analysis/identification.hpp"
#include "analysis/ik.hpp"
#include "analysis/ik_closed.hpp"
#include "analysis/placement.hpp"
#include "arm.hpp"
#include "emit.hpp"
#include "generation_json.hpp"
#include "output/command_json.hpp"
#include "output/csv.hpp"
#include "output/trajectory_files.hpp"
#include "output/urdf.hpp"
#include "text.hpp"

namespace dhgen {
namespace {

py::dict compare(const Arm& arm, int samples, unsigned seed, double tolerance) {
  if (samples < 1)
    throw std::invalid_argument("samples: expected at least 1, got " + std::to_string(samples));
  if (!(tolerance > 0)) throw std::invalid_argument("tolerance: expected a positive number");
  const Comparison c = compare_backends(*arm.model, samples, seed);
  return to_python(comparison_json(c, tolerance, check_comparison(c, tolerance)));
}

/// The samples of an (N, 4n) array: columns q1..qn, qd1..qdn, qdd1..qddn, tau1..taun.
std::vector<MotionSample> samples_of(const Array& data, int n) {
  if (data.ndim() != 2 || data.shape(1) != 4 * n)
    throw std::invalid_argument("data: expected an (N, " + std::to_string(4 * n) +
                                ") array (columns " + join(sample_columns(n)) +
                                ") or the path of such a CSV file");
  std::vector<MotionSample> out;
  for (py::ssize_t k = 0; k < data.shape(0); ++k) {
    const Eigen::Map<const Eigen::VectorXd> row(data.data() + k * 4 * n, 4 * n);
    out.push_back(
        {row.segment(0, n), row.segment(n, n), row.segment(2 * n, n), row.segment(3 * n, n), 0});
  }
  return out;
}

py::dict identify_parameters(const Arm& arm, const py::object& data) {
  const int n = arm.n();
  const std::vector<MotionSample> samples =
      py::isinstance<py::str>(data) || py::hasattr(data, "__fspath__")
          ? read_samples(py::cast<std::string>(py::str(data)), n)
          : samples_of(py::cast<Array>(data), n);
  const Identification id = identify(*arm.kernels, samples, evaluate_model(*arm.model));
  return to_python(
      identification_json(arm.model->name, arm.kernels->backend(), n, samples.size(), id));
}

/// A 4x4 end-frame pose as an IK goal; ValueError for anything but a finite rigid transform.
IkGoal goal_of_pose(const Array& pose) {
  if (pose.ndim() != 2 || pose.shape(0) != 4 || pose.shape(1) != 4)
    throw std::invalid_argument("pose: expected a 4x4 homogeneous transform");
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) {
    p[i] = pose.at(i, 3);
    for (int j = 0; j < 3; ++j) R(i, j) = pose.at(i, j);
  }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      if (!std::isfinite(pose.at(i, j)))
        throw std::invalid_argument("pose[" + std::to_string(i) + ", " + std::to_string(j) +
                                    "] is not finite");
  // A rotation, not any 3x3: the closed form and the numeric search both assume R^T R = I.
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > 1e-9 || R.determinant() < 0)
    throw std::invalid_argument(
        "pose: the upper-left 3x3 is not a rotation (|R^T R - I| = " + significant(off, 3) +
        ", det R = " + significant(R.determinant(), 6) + ")");
  return pose_goal(p, R);
}

/// arm.ik: every solution of a 4x4 pose (closed form where the arm has one, as `dhgen ik
/// --pose`) or of a point on the task rows (the numeric multi-start search, as `--point`).
py::dict inverse_kinematics(const Arm& arm, std::optional<Array> pose, std::optional<Array> point,
                            const std::string& method, int seeds) {
  if (pose.has_value() == point.has_value())
    throw std::invalid_argument("ik: give exactly one of pose and point");
  if (method != "" && method != "closed" && method != "numeric")
    throw std::invalid_argument("method: expected 'closed' or 'numeric', got '" + method + "'");
  if (point && method == "closed")
    throw std::invalid_argument("method 'closed': needs a pose (a full pose)");
  IkGoal goal;
  if (pose) {
    goal = goal_of_pose(*pose);
  } else {
    goal = point_goal(*arm.model, Eigen::VectorXd());
    goal.position = vector(*point, static_cast<int>(arm.model->task.size()), "point");
  }
  const bool closed =
      method == "closed" || (method.empty() && pose && arm.kernels->has_inverse_kinematics());
  py::dict out;
  out["method"] = !closed ? "numeric" : arm.kernels->backend() == "kdl" ? "kdl" : "closed";
  ClosedIkResult c;
  if (closed) c = ik_closed(*arm.kernels, goal);
  const IkBranches b = closed ? c.branches : ik_branches(*arm.model, *arm.kernels, goal, seeds);
  const auto k = static_cast<py::ssize_t>(b.solutions.size());
  py::array_t<double> q({k, static_cast<py::ssize_t>(arm.n())});
  std::vector<std::string> branches;
  for (py::ssize_t i = 0; i < k; ++i) {
    for (int j = 0; j < arm.n(); ++j) q.mutable_at(i, j) = b.solutions[i].q[j];
    branches.push_back(b.solutions[i].branch);
  }
  out["q"] = q;
  out["branches"] = branches;
  if (k == 0 && closed && c.unreachable) out["outside_workspace_m"] = c.distance;
  if (k == 0 && closed && !c.unreachable) out["beyond_joint_limits"] = true;
  return out;
}

/// Where arm.place puts the task (as `dhgen place`'s --radii, --angles, --chords,
/// --orientations, --grid, --headings): on a grid (xs, ys; headings), on the thesis's chords
/// (both ends on the circle of each radius, angles the chords' end angles) or polar (chord
/// midpoints at radii and angles; orientations relative to the radial direction).
struct Where {
  std::optional<std::vector<double>> radii, angles, orientations, headings;
  std::optional<std::vector<std::vector<double>>> grid;
  bool chords = false;
};

std::vector<Placement> placements_of(const Where& w, double length) {
  if (w.grid) {
    if (w.radii || w.angles || w.orientations || w.chords)
      throw std::invalid_argument("grid: give grid (and headings) or radii and angles, not both");
    if (w.grid->size() != 2) throw std::invalid_argument("grid: expected (xs, ys)");
    return grid_placements((*w.grid)[0], (*w.grid)[1], w.headings.value_or(std::vector{0.0}));
  }
  if (w.headings) throw std::invalid_argument("headings: only with grid");
  if (!w.radii || !w.angles) throw std::invalid_argument("place: give radii and angles, or grid");
  if (w.chords) {
    if (w.orientations)
      throw std::invalid_argument("chords: the chord's ends fix its heading; drop orientations");
    return chord_placements(*w.radii, *w.angles, length);
  }
  return polar_placements(*w.radii, *w.angles, w.orientations.value_or(std::vector{M_PI / 2}));
}

/// The task's shape and timing, as `dhgen place`'s --path, --length, --amplitude, --arc-angle,
/// --time, --samples and --profile give it.
struct PlaceTask {
  std::string path;
  double length, time;
  int samples;
  double amplitude, arc_angle;
};

/// The plane the placements live in: the selected rows' own with two of them; with three the
/// plane 'xy', 'xz' or 'yz' of them, through `origin` (`dhgen place --plane, --origin`).
PlacementPlane placement_plane(int rows, const std::string& plane, std::optional<Array> origin) {
  if (rows < 2)
    throw std::invalid_argument("place: the task needs two or three task rows (a plane to place it in)");
  PlacementPlane p;
  if (rows == 3) {
    const std::string name = plane.empty() ? "xy" : plane;
    if (name != "xy" && name != "xz" && name != "yz")
      throw std::invalid_argument("plane: '" + plane + "'; expected xy, xz or yz");
    p.first = name[0] - 'x', p.second = name[1] - 'x';
  } else if (!plane.empty()) {
    throw std::invalid_argument("plane: only for three task rows; with two the plane is the rows' own");
  }
  p.origin = origin ? vector(*origin, rows, "origin") : Eigen::VectorXd::Zero(rows);
  return p;
}

py::dict place_task(const Arm& arm, const PlaceTask& shape, const std::string& profile,
                    double accel_time, const std::string& branch, std::optional<Array> start,
                    std::optional<Array> q, const std::vector<std::string>& rows,
                    const std::vector<int>& joints, const std::string& plane,
                    std::optional<Array> origin, const std::string& power,
                    const std::string& quadrature, const std::string& nullspace, const Where& where) {
  MotionSettings s = motion_settings(arm, branch, q, rows, joints, nullspace, profile, accel_time,
                                     power, quadrature);
  TrajectoryOptions& t = s.trajectory;
  if (start) {  // as --start: the numeric branch from there (the selected joints)
    if (!branch.empty() && branch != "numeric")
      throw std::invalid_argument("start: the start configuration selects the numeric branch; "
                                  "branch '" + branch + "' is a closed form and takes none");
    const Eigen::VectorXd q0 = vector(*start, arm.n(), "start");
    if (t.q.size() == 0) t.q = q0;
    for (int j : t.selection.joints) t.q[j] = q0[j];
    if (t.selection.joints.size() == static_cast<std::size_t>(arm.n()) &&
        t.selection.rows.size() == arm.model->task.size())
      t.branch = "numeric";
  }
  if (s.profile.kind == ProfileKind::trapezoid && accel_time <= 0)
    throw std::invalid_argument("profile 'trapezoid' needs accel_time (s, at most time/2)");
  const int m = static_cast<int>(t.selection.rows.size());
  const PlacementPlane p = placement_plane(m, plane, origin);
  PlacementTask task;
  task.kind = path_kind(shape.path);
  task.length = shape.length, task.duration = shape.time, task.samples = shape.samples;
  task.amplitude = shape.amplitude, task.arc_angle = shape.arc_angle;
  task.profile = s.profile;
  if (task.kind == PathKind::arc && shape.arc_angle == 0)
    throw std::invalid_argument("path 'arc' needs arc_angle");
  const PlacementSweep sweep =
      place(*arm.model, *arm.kernels, task, placements_of(where, shape.length), p, t, s.energy);
  const int redundancy = static_cast<int>(t.selection.joints.size()) - m;
  py::dict d = to_python(placement_sweep_json(sweep, s.energy.power, t.nullspace, shape.time, redundancy));
  py::array_t<double> energies(static_cast<py::ssize_t>(sweep.results.size()));
  for (std::size_t i = 0; i < sweep.results.size(); ++i)
    energies.mutable_data()[i] = sweep.results[i].ok ? sweep.results[i].energy.E : std::nan("");
  d["E"] = energies;
  return d;
}

/// arm.place's keywords, in `dhgen place`'s order.
py::dict place_method(const Arm& a, const std::string& path, double length, double time,
                      int samples, double amplitude, double arc_angle, const std::string& profile,
                      double accel_time, const std::string& branch, std::optional<Array> start,
                      std::optional<Array> q, const std::vector<std::string>& rows,
                      const std::vector<int>& joints, const std::string& plane,
                      std::optional<Array> origin, const std::string& power,
                      const std::string& quadrature, const std::string& nullspace,
                      std::optional<std::vector<double>> radii,
                      std::optional<std::vector<double>> angles,
                      std::optional<std::vector<double>> orientations, bool chords,
                      std::optional<std::vector<std::vector<double>>> grid,
                      std::optional<std::vector<double>> headings) {
  return place_task(a, {path, length, time, samples, amplitude, arc_angle}, profile, accel_time,
                    branch, start, q, rows, joints, plane, origin, power, quadrature, nullspace,
                    {radii, angles, orientations, headings, grid, chords});
}

py::dict generate_kernels(const Arm& arm, const std::string& folder, bool latex) {
  const Generated g = generate(*arm.model, {latex});
  write_generated(g, folder, latex);
  const std::string written =
      (std::filesystem::absolute(folder) / g.robot).lexically_normal().string();
  return to_python(generation_json(g, *arm.model, written));
}

}  // namespace

PathKind path_kind(const std::string& path) {
  if (path != "line" && path != "arc" && path != "halfsine")
    throw std::invalid_argument("path: '" + path + "'; expected line, arc or halfsine");
  return path == "arc" ? PathKind::arc : path == "halfsine" ? PathKind::halfsine : PathKind::line;
}

MotionSettings motion_settings(const Arm& arm, const std::string& branch, std::optional<Array> q,
                               const std::vector<std::string>& rows, const std::vector<int>& joints,
                               const std::string& nullspace, const std::string& profile,
                               double accel_time, const std::string& power,
                               const std::string& quadrature) {
  MotionSettings s;
  TrajectoryOptions& t = s.trajectory;
  t.selection = selection_of(*arm.model, rows, joints);
  t.branch = branch;
  const auto scheme = parse_nullspace(nullspace);
  if (!scheme)
    throw std::invalid_argument("nullspace: '" + nullspace +
                                "'; expected minimum-norm, joint-limits or manipulability");
  t.nullspace = *scheme;
  if (q) t.q = vector(*q, arm.n(), "q");
  if (profile != "cycloidal" && profile != "quintic" && profile != "trapezoid")
    throw std::invalid_argument("profile: '" + profile +
                                "'; expected cycloidal, quintic or trapezoid");
  s.profile.kind = profile == "quintic"     ? ProfileKind::quintic
                   : profile == "trapezoid" ? ProfileKind::trapezoid
                                            : ProfileKind::cycloidal;
  s.profile.accel_time = accel_time;
  const auto model_of_power = parse_power_model(power);
  if (!model_of_power)
    throw std::invalid_argument("power: '" + power + "'; expected abs, signed or positive");
  s.energy.power = *model_of_power;
  if (quadrature != "simpson" && quadrature != "trapezoid")
    throw std::invalid_argument("quadrature: '" + quadrature + "'; expected simpson or trapezoid");
  s.energy.quadrature = quadrature == "trapezoid" ? Quadrature::trapezoid : Quadrature::simpson;
  return s;
}

py::dict trajectory_series(const Trajectory& trajectory, PowerModel power) {
  const CsvData table = parse_csv(trajectory_table(trajectory, power).text());
  py::dict out;
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    py::array_t<double> column(static_cast<py::ssize_t>(table.rows.size()));
    for (std::size_t r = 0; r < table.rows.size(); ++r)
      column.mutable_data()[r] = std::strtod(table.rows[r][c].c_str(), nullptr);
    out[py::str(table.columns[c])] = column;
  }
  return out;
}

void add_arm_commands(py::class_<Arm>& arm) {
  arm.def("compare", &compare, py::arg("samples") = 200, py::arg("seed") = 1u,
          py::arg("tolerance") = default_compare_tolerance,
          "`dhgen compare --json`: the generated kernels against the numeric reference and KDL "
          "at `samples` random states (relative errors, ns per call, identities, check).")
      .def("ik", &inverse_kinematics, py::arg("pose") = py::none(), py::arg("point") = py::none(),
           py::arg("method") = "", py::arg("seeds") = 64,
           "Every inverse-kinematics solution, as `dhgen ik --json` finds them: of a 4x4 "
           "end-frame pose (m; the generated closed form where `dhgen generate` derived one, "
           "method 'closed', else 'numeric') or of a point on the task rows (m; numeric). A "
           "dict: method, q ((k, n) array, rad or m), branches (labels), and when none, why.")
      .def(
          "place",
          &place_method,
          py::arg("path") = "line", py::arg("length") = 0.2, py::arg("time") = 1.0,
          py::arg("samples") = 200, py::arg("amplitude") = 0.0, py::arg("arc_angle") = 0.0,
          py::arg("profile") = "cycloidal", py::arg("accel_time") = 0.0, py::arg("branch") = "",
          py::arg("start") = py::none(), py::arg("q") = py::none(),
          py::arg("rows") = std::vector<std::string>{}, py::arg("joints") = std::vector<int>{},
          py::arg("plane") = "", py::arg("origin") = py::none(), py::arg("power") = "abs",
          py::arg("quadrature") = "simpson", py::arg("nullspace") = "minimum-norm",
          py::arg("radii") = py::none(), py::arg("angles") = py::none(),
          py::arg("orientations") = py::none(), py::arg("chords") = false,
          py::arg("grid") = py::none(), py::arg("headings") = py::none(),
          "`dhgen place`'s placement.json: one task (path line/arc/halfsine, chord length in m, "
          "amplitude in m, arc_angle in rad, time in s, profile) at many placements in the task "
          "plane, given as radii=..., angles=... (rad; orientations=..., or chords=True) or "
          "grid=(xs, ys) (m; headings=...). The task as arm.energy's: rows and joints (1-based) "
          "to select, q for the joints that stay, branch or start (numeric IK), nullspace for a "
          "redundant task; with three task rows plane='xy', 'xz' or 'yz' and origin (m). Plus "
          "'E', each placement's energy (J, NaN where it failed).")
      .def("identify", &identify_parameters, py::arg("data"),
           "`dhgen identify --json`: the base inertial parameters estimated by least squares "
           "from samples, an (N, 4n) array (q, qd, qdd in rad, rad/s, rad/s^2; tau in N m) or "
           "the path of a CSV file with the header q1..qn,qd1..qdn,qdd1..qddn,tau1..taun.")
      .def(
          "urdf", [](const Arm& a) { return urdf(*a.model); },
          "The model as URDF text, as `dhgen urdf` writes it.")
      .def("generate", &generate_kernels, py::arg("folder"), py::arg("latex") = false,
           "`dhgen generate -o folder --json`: derives the kernels, writes folder/<robot>/"
           "<robot>.hpp, .cpp (and .tex with latex=True); the summary dict.");
}

}  // namespace dhgen
