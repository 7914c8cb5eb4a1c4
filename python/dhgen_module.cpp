// The Python module `dhgen`: a model's kernels (any backend), the ellipse report, workspace maps
// and the energy of a motion, with numpy arrays in and out.
//
//   arm = dhgen.load("puma560", backend="generated")   # a model file or a bundled name
//   arm.M(q), arm.g(q), arm.tau(q, qd, qdd), arm.C(q, qd), arm.J(q), arm.fk(q)   # 4x4
//   arm.M(Q)                        # Q: (N, n) states -> (N, n, n), one C++ loop
//   (arm.fk(q)[:3, 3] and [:3, :3] are `dhgen eval --json`'s fk and R)
//   arm.with_params(m_load=2.0)     # the same model with named parameters changed
//   arm.ellipse(q=...) / arm.ellipse(point=..., branch=...)   # dict: `dhgen ellipse --json`
//   arm.map(radii=(r0, rf, n), angles=n)   # dict: map.json, plus "values" (points, columns)
//   arm.energy(from_=..., to=..., time=T)  # dict: `dhgen energy --json`
//   arm.ik(pose=T) / arm.ik(point=p), arm.compare(), arm.place(...), arm.identify(data),
//   arm.urdf(), arm.generate(folder), dhgen.Arm.from_dict({...}), dhgen.loads(text),
//   arm.to_yaml(): python/arm_commands.cpp and python/arm_data.cpp (issue #27)
//   arm.sweep(params={"l1": (lo, hi, n)}, metric="kappa_r_max", radii=(r0, rf, n))  # sweep.json
//   arm.optimise(from_=..., to=..., vary={"amplitude": (lo, hi)}, path="halfsine", time=T)
//
// Errors are Python exceptions carrying the command line's messages: dhgen.ModelError (a
// ValueError) for model files (a missing one too), dhgen.UnreachableTarget (a RuntimeError)
// for IK targets, ValueError for inputs of the wrong size or values out of range, TypeError
// for a parameter value that is not a number, RuntimeError otherwise. python/dhgen.pyi has
// the type stubs.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>

#include "analysis/ik.hpp"
#include "analysis/ik_closed.hpp"
#include "analysis/manipulability.hpp"
#include "analysis/map.hpp"
#include "analysis/optimise.hpp"
#include "analysis/sweep.hpp"
#include "analysis/trajectory.hpp"
#include "backends.hpp"
#include "model.hpp"
#include "output/json.hpp"
#include "output/map_output.hpp"
#include "output/sweep_output.hpp"
#include "text.hpp"
#include "arm.hpp"

namespace py = pybind11;

namespace dhgen {
namespace {

/// The number of states in `a`: a single state (n values) gives nullopt, an (N, n) array N.
/// Throws std::invalid_argument naming `name` for any other shape.
std::optional<py::ssize_t> states(const Array& a, int n, const char* name) {
  if (a.ndim() == 1 && a.shape(0) == n) return std::nullopt;
  if (a.ndim() == 2 && a.shape(1) == n) return a.shape(0);
  std::string shape;
  for (py::ssize_t i = 0; i < a.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(a.shape(i));
  throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(n) +
                              " values or an (N, " + std::to_string(n) + ") array, got shape (" +
                              shape + (a.ndim() == 1 ? ",)" : ")"));
}

using Inputs = std::vector<std::pair<Array, const char*>>;
using StateFunction = std::function<void(const double* const*, double*)>;

/// The states of `inputs` (each n values or (N, n), all alike) and the array of their results,
/// rows x cols per state.
struct StateResults {
  std::optional<py::ssize_t> count;  // nullopt: one state, not an array of them
  py::ssize_t size;                  // values per state
  py::array_t<double> out;
};
StateResults prepare(const Arm& arm, const Inputs& inputs, int rows, int cols) {
  const int n = arm.n();
  const std::optional<py::ssize_t> count = states(inputs.front().first, n, inputs.front().second);
  for (const auto& [a, name] : inputs)
    if (states(a, n, name) != count)
      throw std::invalid_argument(std::string(name) + ": expected as many states as " +
                                  inputs.front().second);
  std::vector<py::ssize_t> shape, strides;
  const py::ssize_t d = sizeof(double), size = std::max(rows, 1) * std::max(cols, 1);
  if (count) shape.push_back(*count), strides.push_back(size * d);
  if (rows) shape.push_back(rows), strides.push_back(d);
  if (cols) shape.push_back(cols), strides.push_back(rows * d);
  return {count, size, py::array_t<double>(shape, strides)};
}

/// `kernel(inputs..., out)` at every state of `e`, out at that state's result.
void each_state(const Arm& arm, const Inputs& inputs, StateResults& e, const StateFunction& kernel) {
  double* o = e.out.mutable_data();
  std::vector<const double*> in(inputs.size());
  for (py::ssize_t k = 0; k < e.count.value_or(1); ++k) {
    for (std::size_t i = 0; i < inputs.size(); ++i) in[i] = inputs[i].first.data() + k * arm.n();
    kernel(in.data(), o + k * e.size);
  }
}

/// `kernel(inputs..., out)` at every state of `inputs`, its results written column-major
/// straight into the numpy array (Fortran-ordered matrices, so nothing is copied or
/// transposed). `cols` 0 means a vector result (rows), `rows` 0 a scalar.
py::array evaluate(const Arm& arm, const Inputs& inputs, int rows, int cols,
                   const StateFunction& kernel) {
  StateResults e = prepare(arm, inputs, rows, cols);
  each_state(arm, inputs, e, kernel);
  return std::move(e.out);
}

/// The same for the kernel of the table named `name` (q, then qd and qdd where it takes them),
/// through one Kernels::call_batch with Python's lock released: W states a lane, several
/// threads above Kernels::batch_split states, the same bits as one state at a time.
/// `check(inputs..., out)` then runs on each state's result.
py::array evaluate(const Arm& arm, const char* name, const Inputs& inputs, int rows, int cols,
                   const StateFunction& check = {}) {
  const std::vector<std::string>& names = kernel_names();
  const auto index =
      static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  StateResults e = prepare(arm, inputs, rows, cols);
  if (e.size != arm.kernels->output_size(index))  // what call_batch writes a state
    throw std::logic_error(std::string(name) + ": a " + std::to_string(rows) + " x " + std::to_string(cols) +
                           " result, but the kernel writes " +
                           std::to_string(arm.kernels->output_size(index)) + " values");
  const auto input = [&](std::size_t i) {
    return i < inputs.size() ? inputs[i].first.data() : nullptr;
  };
  double* o = e.out.mutable_data();
  {
    py::gil_scoped_release unlocked;
    arm.kernels->call_batch(index, e.count.value_or(1), input(0), input(1), input(2), o);
  }
  if (check) each_state(arm, inputs, e, check);
  return std::move(e.out);
}

/// The shape of kernel `info`'s result for `arm`, from the kernel table's rows and cols (each
/// resolved by KernelInfo::size of a one-column copy): rows x cols; a vector (cols 0) where the
/// table has one column, a scalar (0 x 0) where it has 1 x 1 (T, V; g of a one-joint arm
/// stays a vector).
std::pair<int, int> result_shape(const Arm& arm, const KernelInfo& info) {
  const int base = static_cast<int>(arm.kernels->base_columns().size());
  const auto size = [&](int code) {
    KernelInfo column = info;
    column.rows = code, column.cols = 1;
    return column.size(arm.n(), arm.kernels->task_rows(), arm.kernels->frame_count(), base);
  };
  if (info.cols == 1) return {info.rows == 1 ? 0 : size(info.rows), 0};
  return {size(info.rows), size(info.cols)};
}

/// evaluate() of the kernel named `name` in the table, its result shaped as the table says
/// (result_shape): the methods' shapes cannot disagree with the kernels.
py::array kernel_result(const Arm& arm, const char* name, const Inputs& inputs,
                        const StateFunction& check = {}) {
  for (const KernelInfo& info : kernel_table())
    if (std::string(info.name) == name) {
      const auto [rows, cols] = result_shape(arm, info);
      return evaluate(arm, name, inputs, rows, cols, check);
    }
  throw std::logic_error(std::string(name) + ": not a kernel of the table");
}

/// Position (out[0..2]) and rotation (out[3..11], column-major) as a 4x4 homogeneous transform,
/// column-major.
void homogeneous(const double* fk, double* T) {
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) T[4 * c + r] = fk[3 + 3 * c + r];
    T[4 * c + 3] = 0;
  }
  for (int r = 0; r < 3; ++r) T[12 + r] = fk[r];
  T[15] = 1;
}

}  // namespace

// Shared with the other files of the module (arm.hpp).
py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : j) list.append(to_python(item));
      return list;
    }
    default: {
      py::dict dict;
      for (const auto& [key, value] : j.items()) dict[py::str(key)] = to_python(value);
      return dict;
    }
  }
}

/// One state (n values) as an Eigen vector; `name` names the argument in errors.
Eigen::VectorXd vector(const Array& a, int n, const char* name) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(n) +
                                " values, got " + std::to_string(a.size()));
  return Eigen::Map<const Eigen::VectorXd>(a.data(), n);
}

/// Task rows "x,z" or ["x", "z"] -> axes {0, 2}.
std::vector<int> axes(const std::vector<std::string>& rows) {
  std::vector<int> out;
  for (const std::string& r : rows) {
    if (r != "x" && r != "y" && r != "z")
      throw std::invalid_argument("rows: '" + r + "' is not a task row; expected x, y or z");
    out.push_back(r[0] - 'x');
  }
  return out;
}

/// 1-based joint numbers -> 0-based indices.
std::vector<int> zero_based(const std::vector<int>& joints) {
  std::vector<int> out;
  for (int j : joints) {
    if (j < 1)
      throw std::invalid_argument("joints: " + std::to_string(j) +
                                  " is not a joint number (1-based)");
    out.push_back(j - 1);
  }
  return out;
}

/// Task rows and 1-based joints -> a Selection of `model`.
Selection selection_of(const Model& model, const std::vector<std::string>& rows,
                       const std::vector<int>& joints) {
  return make_selection(model, axes(rows), zero_based(joints));
}

namespace {

py::dict ellipse(const Arm& arm, std::optional<Array> q, std::optional<Array> point,
                 const std::string& branch, std::optional<Array> start,
                 const std::vector<std::string>& rows, const std::vector<int>& joints, int samples,
                 bool sample) {
  if (q.has_value() == point.has_value())
    throw std::invalid_argument("ellipse: give exactly one of q and point");
  const Model& model = *arm.model;
  const Selection selection = selection_of(model, rows, joints);
  std::optional<IkSolution> ik;
  Eigen::VectorXd target;
  if (point) {
    target = vector(*point, static_cast<int>(model.task.size()), "point");
    const Eigen::VectorXd q0 = start ? vector(*start, arm.n(), "start") : Eigen::VectorXd();
    const std::string chosen = !branch.empty() ? branch
                               : start         ? std::string("numeric")
                                               : ik_branch_names(model).front();
    ik = ik_solve(model, *arm.kernels, target, chosen, q0);
  }
  ManipulabilityOptions options;
  options.samples = samples;
  options.sample = sample;
  nlohmann::json report = manipulability_json(
      manipulability(*arm.kernels, ik ? ik->q : vector(*q, arm.n(), "q"), selection, options));
  if (ik) report["ik"] = ik_json(*ik, target);
  return to_python(report);
}

/// A parameter's value given in Python: a number (float, int, numpy scalar). A string or a
/// bool is a TypeError naming the parameter, not a number (py::cast would give a RuntimeError
/// or 1.0).
double parameter_value(const std::string& name, const py::handle& value) {
  if (!py::isinstance<py::str>(value) && !py::isinstance<py::bytes>(value) &&
      !py::isinstance<py::bool_>(value)) {
    try {
      return py::cast<double>(value);
    } catch (const py::cast_error&) {
    }
  }
  throw py::type_error("parameter '" + name + "': expected a number, got " +
                       py::cast<std::string>(py::repr(value)));
}

}  // namespace

/// `model` with the named `changes` applied and checked (with_parameters).
std::shared_ptr<const Model> with_changes(const Model& model, const py::dict& changes) {
  std::vector<std::pair<std::string, double>> values;
  for (auto [key, value] : changes) {
    const std::string name = py::cast<std::string>(key);
    values.emplace_back(name, parameter_value(name, value));
  }
  return std::make_shared<const Model>(with_parameters(model, values));
}

namespace {

Arm load(const std::string& robot, const std::string& backend, const py::dict& params) {
  std::vector<std::string> warnings;
  const std::string path = resolve_model_path(robot);
  const Model model = load_model(path, &warnings);
  // As the command line: a user's own file's warnings are news, a bundled model's are known
  // and explained in its file.
  if (path == robot) warn_all(warnings);
  return Arm(with_changes(model, params), backend);
}

/// `dhgen map` over the grid radii = (r0, rf, n), angles = n (over [0, 2 pi)) or (phi0, phif, n):
/// the dict map.json holds, plus "values", the (points, columns) array of map.csv.
py::dict workspace(const Arm& arm, const std::vector<double>& radii, const py::object& angles_arg,
                   const std::string& plane, std::optional<Array> origin, const std::string& branch,
                   std::optional<Array> start, const std::vector<std::string>& rows,
                   const std::vector<int>& joints, int fit_degree, int threads) {
  const Model& model = *arm.model;
  MapOptions options;
  MapGrid& grid = options.grid;
  if (radii.size() != 3) throw std::invalid_argument("radii: expected (r0, rf, n)");
  const auto count = [](double n, const char* name) {
    if (!(n == std::floor(n) && n >= 2 && n <= 1e8))
      throw std::invalid_argument(std::string(name) +
                                  ": the count must be a whole number from 2 to 1e8");
    return static_cast<int>(n);
  };
  grid.r0 = radii[0], grid.rf = radii[1], grid.radii = count(radii[2], "radii");
  const std::vector<double> angles = py::isinstance<py::sequence>(angles_arg)
                                         ? py::cast<std::vector<double>>(angles_arg)
                                         : std::vector<double>{py::cast<double>(angles_arg)};
  if (angles.size() == 1) {
    grid.angles = count(angles[0], "angles");
  } else if (angles.size() == 3) {
    grid.full_circle = false;
    grid.phi0 = angles[0], grid.phif = angles[1], grid.angles = count(angles[2], "angles");
  } else {
    throw std::invalid_argument("angles: expected n or (phi0, phif, n)");
  }
  grid.plane = parse_plane(plane);
  if (origin) grid.origin = vector(*origin, 3, "origin");
  validate_grid(grid);
  options.branch = !branch.empty() ? branch
                   : start         ? std::string("numeric")
                                   : ik_branch_names(model).front();
  if (start) options.start = vector(*start, arm.n(), "start");
  options.axes = axes(rows);
  options.joints = zero_based(joints);
  options.fit_degree = fit_degree;
  options.threads = threads;
  const MapResult result = workspace_map(model, *arm.kernels, options);
  MapOutputOptions out;
  out.sha256 = model.sha256;
  py::dict d = to_python(map_json(result, out));
  const py::ssize_t columns = static_cast<py::ssize_t>(result.columns.size());
  py::array_t<double> values({static_cast<py::ssize_t>(result.grid.points()), columns});
  std::copy(result.values.begin(), result.values.end(), values.mutable_data());
  d["values"] = values;
  return d;
}

/// `dhgen energy`: the motion along a path, its torques, power and energy; the dict
/// `dhgen energy --json` prints.
/// A task motion as `arm.energy`'s keywords give it (`arm._motion(...)`, which `arm.sweep`'s
/// energy metric calls with its `motion` dict, so the keywords and defaults are one list).
struct TaskMotion {
  Motion motion;
  TrajectoryOptions trajectory;
  EnergyOptions energy;
};

TaskMotion task_motion(const Arm& arm, Array from, std::optional<Array> to, const std::string& path,
                       std::optional<Array> centre, double angle, double amplitude, double time,
                       const std::string& profile, double accel_time, int samples,
                       const std::string& branch, std::optional<Array> q,
                       const std::vector<std::string>& rows, const std::vector<int>& joints,
                       const std::string& power, const std::string& quadrature,
                       std::optional<Array> normal, const std::string& nullspace) {
  const MotionSettings settings = motion_settings(arm, branch, q, rows, joints, nullspace, profile,
                                                  accel_time, power, quadrature);
  const int m = static_cast<int>(settings.trajectory.selection.rows.size());
  Motion motion;
  motion.path.kind = path_kind(path);
  motion.path.from = vector(from, m, "from");
  if (motion.path.kind == PathKind::arc) {
    if (!centre) throw std::invalid_argument("path 'arc' needs centre and angle");
    motion.path.centre = vector(*centre, m, "centre");
  } else {
    if (!to) throw std::invalid_argument("path '" + path + "' needs to");
    motion.path.to = vector(*to, m, "to");
  }
  motion.path.angle = angle;
  motion.path.amplitude = amplitude;
  if (normal) motion.path.normal = vector(*normal, 3, "normal");
  motion.profile = settings.profile;
  motion.duration = time;
  motion.samples = samples;
  return {motion, settings.trajectory, settings.energy};
}

py::dict motion_energy(const Arm& arm, Array from, std::optional<Array> to, const std::string& path,
                       std::optional<Array> centre, double angle, double amplitude, double time,
                       const std::string& profile, double accel_time, int samples,
                       const std::string& branch, std::optional<Array> q,
                       const std::vector<std::string>& rows, const std::vector<int>& joints,
                       const std::string& power, const std::string& quadrature,
                       std::optional<Array> normal, const std::string& nullspace, bool series) {
  const TaskMotion m = task_motion(arm, from, to, path, centre, angle, amplitude, time, profile,
                                   accel_time, samples, branch, q, rows, joints, power, quadrature,
                                   normal, nullspace);
  const Trajectory tr = trajectory(*arm.model, *arm.kernels, m.motion, m.trajectory);
  py::dict d = to_python(energy_json(energy(tr, m.energy), tr));
  if (series) d["series"] = trajectory_series(tr, m.energy.power);
  return d;
}

/// `cls.def(name, f, <arm.energy's motion keywords>, extra...)`: the one list of them.
template <class F, class... Extra>
void def_with_motion(py::class_<Arm>& cls, const char* name, F f, const Extra&... extra) {
  cls.def(name, f, py::arg("from_"), py::arg("to") = py::none(), py::arg("path") = "line",
          py::arg("centre") = py::none(), py::arg("angle") = 0.0, py::arg("amplitude") = 0.0,
          py::arg("time"), py::arg("profile") = "cycloidal", py::arg("accel_time") = 0.0,
          py::arg("samples") = 2000, py::arg("branch") = "", py::arg("q") = py::none(),
          py::arg("rows") = std::vector<std::string>{}, py::arg("joints") = std::vector<int>{},
          py::arg("power") = "abs", py::arg("quadrature") = "simpson",
          py::arg("normal") = py::none(), py::arg("nullspace") = "minimum-norm", extra...);
}

// ---- Design sweeps and motion optimisation (issue #25 §3): arm.sweep(...), arm.optimise(...).

/// `x` as text that reads back exactly (for the grid parsers of the command line).
std::string exact(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

py::dict sweep_dict(const Arm& arm, const SweepResult& r);

/// `dhgen sweep --json` of a map metric (or, with motion={...}, the energy) over params = {name: (lo, hi, n)}: the dict sweep.json
/// holds, with "values" an array of the grid's shape (NaN where a grid point failed) and every
/// "grid" entry an array.
py::dict design_sweep(const Arm& arm, const py::dict& params, const std::string& metric,
                      const std::vector<double>& radii, const py::object& angles,
                      const std::string& plane, std::optional<Array> origin,
                      const std::string& branch, std::optional<Array> start,
                      const std::vector<std::string>& rows, const std::vector<int>& joints,
                      double threshold, int threads, const py::dict& motion) {
  const Model& model = *arm.model;
  SweepOptions o;
  for (auto [key, value] : params) {
    const auto range = py::cast<std::vector<double>>(value);
    if (range.size() != 3) throw std::invalid_argument("params: expected {name: (lo, hi, n)}");
    o.axes.push_back(parse_sweep_axis(py::cast<std::string>(key) + "=" + exact(range[0]) + ":" +
                                      exact(range[1]) + ":" + exact(range[2]), "params"));
  }
  const auto chosen = parse_sweep_metric(metric);
  if (!chosen)
    throw std::invalid_argument(
        "metric: '" + metric + "'; expected kappa_r_max, kappa_r_mean, w_mean, dci_mean, area or energy");
  o.metric = *chosen;
  o.threshold = threshold;
  o.threads = threads;
  if (*chosen == SweepMetric::energy) {  // the E of one motion per grid point
    if (motion.empty())
      throw std::invalid_argument("metric 'energy': give motion={...}, arm.energy's keywords");
    const auto m = py::cast(arm).attr("_motion")(**motion).cast<TaskMotion>();
    o.motion = m.motion, o.trajectory = m.trajectory, o.energy = m.energy;
    return sweep_dict(arm, sweep(model, *arm.kernels, o));
  }
  if (radii.size() != 3) throw std::invalid_argument("radii: expected (r0, rf, n)");
  parse_radii(exact(radii[0]) + ":" + exact(radii[1]) + ":" + exact(radii[2]), o.map.grid);
  const auto a = py::isinstance<py::sequence>(angles) ? py::cast<std::vector<double>>(angles)
                                                      : std::vector<double>{py::cast<double>(angles)};
  parse_angles(a.size() == 3 ? exact(a[0]) + ":" + exact(a[1]) + ":" + exact(a[2])
                             : a.size() == 1 ? exact(a[0]) : std::string("?"),
               o.map.grid);
  o.map.grid.plane = parse_plane(plane);
  if (origin) o.map.grid.origin = vector(*origin, 3, "origin");
  o.map.branch = !branch.empty() ? branch : start ? std::string("numeric") : ik_branch_names(model).front();
  if (start) o.map.start = vector(*start, arm.n(), "start");
  o.map.axes = axes(rows);
  o.map.joints = zero_based(joints);
  return sweep_dict(arm, sweep(model, *arm.kernels, o));
}

/// sweep.json as a dict, "values" an array of the grid's shape, each "grid" entry an array.
py::dict sweep_dict(const Arm& arm, const SweepResult& r) {
  py::dict d = to_python(sweep_json(r, "python: arm.sweep", arm.model->sha256));
  std::vector<py::ssize_t> shape;
  py::dict grid;
  for (const SweepAxis& axis : r.axes) {
    shape.push_back(axis.count);
    py::array_t<double> values(axis.count);
    for (int i = 0; i < axis.count; ++i) values.mutable_data()[i] = axis.value(i);
    grid[py::str(axis.name)] = values;
  }
  py::array_t<double> values(shape);
  for (std::size_t p = 0; p < r.points.size(); ++p)
    values.mutable_data()[p] = r.points[p].ok ? r.points[p].value : std::nan("");
  d["values"] = values;
  d["grid"] = grid;
  return d;
}

/// `dhgen optimise --json`: vary = {name: (lo, hi)}; the dict with "history", an (evaluations,
/// variables) array of the points tried, and "objectives", their objective values.
py::dict design_optimise(const Arm& arm, Array from, Array to, const py::dict& vary,
                         const std::string& path, double amplitude, double time, int samples,
                         const std::string& objective, const std::string& method, int starts,
                         double tolerance, const std::string& branch,
                         const std::vector<std::string>& rows, const std::vector<int>& joints,
                         std::optional<Array> q, const std::string& power, int threads) {
  const Model& model = *arm.model;
  OptimiseOptions o;
  o.trajectory.selection = selection_of(model, rows, joints);
  o.trajectory.branch = branch;
  if (q) o.trajectory.q = vector(*q, arm.n(), "q");
  const int m = static_cast<int>(o.trajectory.selection.rows.size());
  if (path != "line" && path != "halfsine")
    throw std::invalid_argument("path: '" + path + "'; expected line or halfsine");
  o.motion.path.kind = path == "halfsine" ? PathKind::halfsine : PathKind::line;
  o.motion.path.from = vector(from, m, "from");
  o.motion.path.to = vector(to, m, "to");
  o.motion.path.amplitude = amplitude;
  o.motion.duration = time;
  o.motion.samples = samples;
  const auto power_model = parse_power_model(power);
  if (!power_model) throw std::invalid_argument("power: '" + power + "'; expected abs, signed or positive");
  o.energy.power = *power_model;
  for (auto [key, value] : vary) {
    const auto range = py::cast<std::vector<double>>(value);
    if (range.size() != 2) throw std::invalid_argument("vary: expected {name: (lo, hi)}");
    o.variables.push_back(parse_optimise_variable(
        py::cast<std::string>(key) + "=" + exact(range[0]) + ":" + exact(range[1]), "vary"));
  }
  o.objective = parse_objective(objective);
  if (method != "bobyqa" && method != "cobyla")
    throw std::invalid_argument("method: '" + method + "'; expected bobyqa or cobyla");
  o.method = method == "cobyla" ? OptimiseMethod::cobyla : OptimiseMethod::bobyqa;
  o.starts = starts;
  o.tolerance = tolerance;
  o.threads = threads;
  const OptimiseResult r = optimise(model, *arm.kernels, o);
  const auto evaluation = [&](const Evaluation& e) {
    py::dict vars;
    for (std::size_t i = 0; i < r.variables.size(); ++i)
      vars[py::str(r.variables[i].name)] = e.vars[i];
    py::dict d;
    d["vars"] = vars, d["objective"] = e.objective, d["E"] = e.E;
    d["peak_torque"] = e.peak_torque, d["w_mean"] = e.w_mean;
    return d;
  };
  py::dict d;
  d["objective"] = to_string(r.objective), d["method"] = r.method_name;
  d["tolerance"] = r.tolerance, d["start"] = evaluation(r.start), d["best"] = evaluation(r.best);
  const py::ssize_t n = static_cast<py::ssize_t>(r.variables.size());
  py::array_t<double> history({static_cast<py::ssize_t>(r.history.size()), n});
  py::array_t<double> objectives(static_cast<py::ssize_t>(r.history.size()));
  for (std::size_t i = 0; i < r.history.size(); ++i) {
    for (py::ssize_t j = 0; j < n; ++j) history.mutable_data()[i * n + j] = r.history[i].vars[j];
    objectives.mutable_data()[i] = r.history[i].objective;
  }
  d["history"] = history, d["objectives"] = objectives;
  return d;
}

/// The methods of this block on the Arm class.
void add_design_methods(py::class_<Arm>& arm) {
  arm.def("sweep", &design_sweep, py::arg("params"), py::arg("metric") = "kappa_r_max",
          py::arg("radii") = std::vector<double>{}, py::arg("angles") = py::int_(72),
          py::arg("plane") = "xy",
          py::arg("origin") = py::none(), py::arg("branch") = "", py::arg("start") = py::none(),
          py::arg("rows") = std::vector<std::string>{}, py::arg("joints") = std::vector<int>{},
          py::arg("threshold") = 0.5, py::arg("threads") = 0, py::arg("motion") = py::dict(),
          "`dhgen sweep` over params={name: (lo, hi, n)}: sweep.json as a dict, 'values' an array "
          "of the grid's shape. Map metrics take radii and angles; metric='energy' takes "
          "motion={...}, arm.energy's keywords (from_, to, time, ...), and gives E (J).");
  arm.def("optimise", &design_optimise, py::arg("from_"), py::arg("to"), py::arg("vary"),
          py::arg("path") = "line", py::arg("amplitude") = 0.0, py::arg("time") = 1.0,
          py::arg("samples") = 400, py::arg("objective") = "E", py::arg("method") = "bobyqa",
          py::arg("starts") = 4, py::arg("tolerance") = 1e-6, py::arg("branch") = "",
          py::arg("rows") = std::vector<std::string>{}, py::arg("joints") = std::vector<int>{},
          py::arg("q") = py::none(), py::arg("power") = "abs", py::arg("threads") = 0,
          "`dhgen optimise` over vary={name: (lo, hi)}: best {'vars', 'objective', ...}, start, "
          "and the history of every evaluation as arrays.");
}
// ---- end of the design block (issue #25 §3).

}  // namespace
}  // namespace dhgen

PYBIND11_MODULE(dhgen, m) {
  using namespace dhgen;
  m.doc() = "Closed-form kinematics and dynamics kernels of serial arms from a DH table.";
  py::register_exception<ModelError>(m, "ModelError", PyExc_ValueError);
  py::register_exception<UnreachableTarget>(m, "UnreachableTarget", PyExc_RuntimeError);

  // The class is registered before the functions that return it, so that their signatures
  // (help(dhgen.load)) name it dhgen.Arm.
  py::class_<Arm> arm(m, "Arm",
                      "A model's kernels on one backend, at the model's parameter values: one "
                      "method per kernel (fk, J, M, C, g, tau, ...), taking one state (n "
                      "values) or an (N, n) array of states. Made by dhgen.load.");
  m.def("bundled", &bundled_model_names, "Names of the bundled model files.");
  m.def("load", &load, py::arg("robot"), py::arg("backend") = "generated",
        py::arg("params") = py::dict(),
        "The arm of a model file or bundled robot on the backend 'generated', 'numeric' or "
        "'kdl'; params: {name: value} for named parameters (default: the file's values). A "
        "plain name (no '/' or '.') is a bundled robot. ModelError for a missing or bad model "
        "file.");

  arm.def_property_readonly(
         "name", [](const Arm& a) { return a.model->name; }, "The model's name.")
      .def_property_readonly(
          "backend", [](const Arm& a) { return a.kernels->backend(); },
          "The backend: 'generated', 'numeric' or 'kdl'.")
      .def_property_readonly("dof", &Arm::n, "The number of joints n.")
      .def_property_readonly(
          "task_rows", [](const Arm& a) { return a.kernels->task_rows(); },
          "The number of task rows m (rows of J).")
      .def_property_readonly(
          "params",
          [](const Arm& a) {
            py::dict d;
            for (const Parameter& p : a.model->parameters) d[py::str(p.name)] = p.value;
            return d;
          },
          "The named parameters and their values in use: {name: value}.")
      .def(
          "with_params",
          [](const Arm& a, const py::kwargs& changes) {
            return Arm(with_changes(*a.model, changes), a.backend);
          },
          "The same model with named parameters changed: arm.with_params(m_load=2.0). "
          "TypeError for a value that is not a number; ValueError for one that is not finite, "
          "is subnormal or exceeds 1e15 in magnitude, or that the model's checks refuse.")
      .def(
          "fk",
          [](const Arm& a, Array q) {
            return evaluate(a, Inputs{{q, "q"}}, 4, 4, [&](const double* const* in, double* out) {
              double fk[12];
              a.kernels->fk(in[0], fk);
              homogeneous(fk, out);
            });
          },
          py::arg("q"),
          "End frame as a 4x4 homogeneous transform [[R, p], [0, 0, 0, 1]] (base frame, m): p "
          "is what `dhgen eval --json` calls fk, R its R.")
      .def(
          "J",
          [](const Arm& a, Array q) {
            return kernel_result(a, "jacobian", Inputs{{q, "q"}});
          },
          py::arg("q"),
          "Task-row Jacobian, m x n: du/dq for x, y, z; the geometric Jacobian's angular rows "
          "for wx, wy, wz.")
      .def(
          "Jgeo",
          [](const Arm& a, Array q) {
            return kernel_result(a, "jacobian_geometric", Inputs{{q, "q"}});
          },
          py::arg("q"), "Geometric Jacobian [v; w] of the end point, 6 x n.")
      .def(
          "Jdot",
          [](const Arm& a, Array q, Array qd) {
            return kernel_result(a, "jacobian_dot", Inputs{{q, "q"}, {qd, "qd"}});
          },
          py::arg("q"), py::arg("qd"), "Time derivative of the task-row Jacobian, m x n.")
      .def(
          "dJ",
          [](const Arm& a, Array q) {
            return kernel_result(a, "jacobian_hessian", Inputs{{q, "q"}});
          },
          py::arg("q"),
          "dJ/dq_k of the task-row Jacobian, k = 0..n-1 side by side: m x n^2, columns "
          "k n .. k n + n - 1 hold dJ/dq_k.")
      .def(
          "dw",
          [](const Arm& a, Array q) {
            return kernel_result(a, "manipulability_gradient", Inputs{{q, "q"}});
          },
          py::arg("q"),
          "Gradient dw/dq of the manipulability w = sqrt(det(J J^T)), n; NaN where J is "
          "singular.")
      .def(
          "M",
          [](const Arm& a, Array q) {
            return kernel_result(a, "mass_matrix", Inputs{{q, "q"}});
          },
          py::arg("q"), "Mass matrix M(q), n x n.")
      .def(
          "C",
          [](const Arm& a, Array q, Array qd) {
            return kernel_result(a, "coriolis", Inputs{{q, "q"}, {qd, "qd"}});
          },
          py::arg("q"), py::arg("qd"), "Coriolis matrix C(q, qd), Christoffel form, n x n.")
      .def(
          "g",
          [](const Arm& a, Array q) {
            return kernel_result(a, "gravity", Inputs{{q, "q"}});
          },
          py::arg("q"), "Gravity torque g(q), n.")
      .def(
          "tau",
          [](const Arm& a, Array q, Array qd, Array qdd) {
            return kernel_result(a, "inverse_dynamics", Inputs{{q, "q"}, {qd, "qd"}, {qdd, "qdd"}});
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"),
          "Inverse dynamics M qdd + C qd + g + tau_f, n.")
      .def(
          "tau_f",
          [](const Arm& a, Array q, Array qd) {
            return kernel_result(a, "friction", Inputs{{q, "q"}, {qd, "qd"}});
          },
          py::arg("q"), py::arg("qd"), "Joint friction of the motors and gears, n.")
      .def(
          "qdd",
          [](const Arm& a, Array q, Array qd, Array tau) {
            return kernel_result(a, "forward_dynamics", Inputs{{q, "q"}, {qd, "qd"}, {tau, "tau"}}, [&](const double* const* in, double* out) {
                              require_regular("qdd", out, a.n(),
                                              {{"q", in[0], a.n()},
                                               {"qd", in[1], a.n()},
                                               {"tau", in[2], a.n()}});
                            });
          },
          py::arg("q"), py::arg("qd"), py::arg("tau"),
          "Forward dynamics M^-1 (tau - C qd - g - tau_f), n; ValueError where M(q) is singular.")
      .def(
          "Minv",
          [](const Arm& a, Array q) {
            return kernel_result(a, "mass_matrix_inverse", Inputs{{q, "q"}},
                            [&](const double* const* in, double* out) {
                              require_regular("Minv", out, a.n() * a.n(), {{"q", in[0], a.n()}});
                            });
          },
          py::arg("q"), "Inverse mass matrix M(q)^-1, n x n; ValueError where M(q) is singular.")
      .def(
          "dtau",
          [](const Arm& a, Array q, Array qd, Array qdd) {
            return kernel_result(a, "inverse_dynamics_derivatives", Inputs{{q, "q"}, {qd, "qd"}, {qdd, "qdd"}});
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"),
          "[dtau/dq, dtau/dqd], n x 2n (dtau/dqdd is M).")
      .def(
          "Y",
          [](const Arm& a, Array q, Array qd, Array qdd) {
            return kernel_result(a, "regressor", Inputs{{q, "q"}, {qd, "qd"}, {qdd, "qdd"}});
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"),
          "Regressor Y, n x 10n: rigid-body tau = Y pi, pi the standard inertial parameters "
          "(docs/methods.md section 8).")
      .def(
          "Yb",
          [](const Arm& a, Array q, Array qd, Array qdd) {
            return kernel_result(a, "regressor_base", Inputs{{q, "q"}, {qd, "qd"}, {qdd, "qdd"}});
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"),
          "The regressor's base columns (base_columns), n x b.")
      .def_property_readonly(
          "base_columns", [](const Arm& a) { return a.kernels->base_columns(); },
          "Columns of Y that form the base regressor Yb (docs/methods.md section 8).")
      .def(
          "T",
          [](const Arm& a, Array q, Array qd) {
            return kernel_result(a, "kinetic_energy", Inputs{{q, "q"}, {qd, "qd"}});
          },
          py::arg("q"), py::arg("qd"), "Kinetic energy (J).")
      .def(
          "V",
          [](const Arm& a, Array q) {
            return kernel_result(a, "potential_energy", Inputs{{q, "q"}});
          },
          py::arg("q"), "Potential energy (J).")
      .def("ellipse", &ellipse, py::arg("q") = py::none(), py::arg("point") = py::none(),
           py::arg("branch") = "", py::arg("start") = py::none(),
           py::arg("rows") = std::vector<std::string>{}, py::arg("joints") = std::vector<int>{},
           py::arg("samples") = 0, py::arg("sample") = true,
           "The ellipse report at q, or at the IK solution for point (branch, start as in "
           "`dhgen ellipse`), as the dict `dhgen ellipse --json` prints.")
      .def(
          "map", &workspace, py::arg("radii"), py::arg("angles"), py::arg("plane") = "xy",
          py::arg("origin") = py::none(), py::arg("branch") = "", py::arg("start") = py::none(),
          py::arg("rows") = std::vector<std::string>{}, py::arg("joints") = std::vector<int>{},
          py::arg("fit_degree") = 6, py::arg("threads") = 0,
          "`dhgen map` over a polar grid: radii=(r0, rf, n), angles=n or (phi0, phif, n); the dict "
          "map.json holds, plus 'values', the (points, columns) array of map.csv.")
      .def("__repr__", [](const Arm& a) {
        return "<dhgen.Arm " + a.model->name + ", " + std::to_string(a.n()) + " joints, " +
               a.kernels->backend() + " backend>";
      });
  py::class_<TaskMotion>(m, "_TaskMotion", "A task motion, as arm._motion(...) reads it.");
  def_with_motion(arm, "energy", &motion_energy, py::arg("series") = false,
                  "`dhgen energy`: a task-space motion (path line/arc/halfsine, profile, time in "
                  "s), its torques, power and energy; the dict `dhgen energy --json` prints. On a "
                  "redundant task the joints follow closed-loop resolved rates with the null-space "
                  "motion `nullspace` (minimum-norm, joint-limits or manipulability; "
                  "docs/methods.md §7). series=True adds 'series', the columns of trajectory.csv "
                  "as arrays (t in s, q, tau in N m, P in W, E_cumulative in J, ...).");
  def_with_motion(arm, "_motion", &task_motion,
                  "The task motion arm.energy's keywords describe, unrun (for arm.sweep).");
  add_design_methods(arm);
  add_arm_data(m, arm);  // python/arm_data.cpp (issue #27)
  add_arm_commands(arm);  // python/arm_commands.cpp
}
