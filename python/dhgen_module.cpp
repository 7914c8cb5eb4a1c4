// The Python module `dhgen`: a model's kernels (any backend) and the ellipse report, with
// numpy arrays in and out.
//
//   arm = dhgen.load("puma560", backend="generated")   # a model file or a bundled name
//   arm.M(q), arm.g(q), arm.tau(q, qd, qdd), arm.C(q, qd), arm.J(q), arm.fk(q)   # 4x4
//   arm.M(Q)                        # Q: (N, n) states -> (N, n, n), one C++ loop
//   arm.with_params(m_load=2.0)     # the same model with named parameters changed
//   arm.ellipse(q=...) / arm.ellipse(point=..., branch=...)   # dict: `dhgen ellipse --json`
//
// Errors are Python exceptions carrying the command line's messages: dhgen.ModelError (a
// ValueError) for model files, dhgen.UnreachableTarget (a RuntimeError) for IK targets,
// ValueError for inputs of the wrong size, RuntimeError otherwise.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <functional>
#include <memory>
#include <optional>

#include "backends.hpp"
#include "ik.hpp"
#include "manipulability.hpp"
#include "model.hpp"
#include "output/json.hpp"

namespace py = pybind11;

namespace dhgen {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A model's kernels on one backend, at one set of parameter values.
struct Arm {
  std::shared_ptr<const Model> model;
  std::string backend;
  std::vector<double> params;  // in Model::parameters order
  std::shared_ptr<const Kernels> kernels;

  Arm(std::shared_ptr<const Model> m, std::string b, std::vector<double> p)
      : model(std::move(m)), backend(std::move(b)), params(std::move(p)),
        kernels(make_kernels(*model, backend, params)) {}
  int n() const { return kernels->dof(); }
};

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

/// One kernel evaluated at every state of `inputs` (each n values or (N, n), all alike): the
/// result is rows x cols per state, written by `kernel(inputs..., out)` column-major straight
/// into the numpy array (Fortran-ordered matrices, so nothing is copied or transposed).
/// `cols` 0 means a vector result (rows), `rows` 0 a scalar.
py::array evaluate(const Arm& arm, const std::vector<std::pair<Array, const char*>>& inputs,
                   int rows, int cols,
                   const std::function<void(const double* const*, double*)>& kernel) {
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
  py::array_t<double> out(shape, strides);
  double* o = out.mutable_data();
  std::vector<const double*> in(inputs.size());
  for (py::ssize_t k = 0; k < count.value_or(1); ++k) {
    for (std::size_t i = 0; i < inputs.size(); ++i) in[i] = inputs[i].first.data() + k * n;
    kernel(in.data(), o + k * size);
  }
  return out;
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

py::dict ellipse(const Arm& arm, std::optional<Array> q, std::optional<Array> point,
                 const std::string& branch, std::optional<Array> start,
                 const std::vector<std::string>& rows, const std::vector<int>& joints,
                 int samples, bool sample) {
  if (q.has_value() == point.has_value())
    throw std::invalid_argument("ellipse: give exactly one of q and point");
  std::vector<int> zero_based;
  for (int j : joints) {
    if (j < 1) throw std::invalid_argument("joints: " + std::to_string(j) + " is not a joint number (1-based)");
    zero_based.push_back(j - 1);
  }
  const Model& model = *arm.model;
  const Selection selection = make_selection(model, axes(rows), zero_based);
  std::optional<IkSolution> ik;
  Eigen::VectorXd target;
  if (point) {
    if (arm.params != model.default_parameters())
      throw std::invalid_argument("ellipse(point=...): inverse kinematics uses the model file's "
                                  "parameter values; give q for an arm with changed parameters");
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

/// `values` (Model::parameters order) with the named `changes` applied; an unknown name is an
/// error that lists the model's parameters.
std::vector<double> with_changes(const Model& model, std::vector<double> values,
                                 const py::dict& changes) {
  for (auto [key, value] : changes) {
    const std::string name = py::cast<std::string>(key);
    std::size_t i = 0;
    while (i < model.parameters.size() && model.parameters[i].name != name) ++i;
    if (i == model.parameters.size()) {
      std::string names;
      for (const Parameter& p : model.parameters) names += (names.empty() ? "" : ", ") + p.name;
      throw std::invalid_argument("unknown parameter '" + name + "'; " + model.name + " has " +
                                  (names.empty() ? std::string("none") : names));
    }
    values[i] = py::cast<double>(value);
  }
  return values;
}

Arm load(const std::string& robot, const std::string& backend, const py::dict& params) {
  auto model = std::make_shared<const Model>(load_model(resolve_model_path(robot)));
  return Arm(model, backend, with_changes(*model, model->default_parameters(), params));
}

}  // namespace
}  // namespace dhgen

PYBIND11_MODULE(dhgen, m) {
  using namespace dhgen;
  m.doc() = "Closed-form kinematics and dynamics kernels of serial arms from a DH table.";
  py::register_exception<ModelError>(m, "ModelError", PyExc_ValueError);
  py::register_exception<UnreachableTarget>(m, "UnreachableTarget", PyExc_RuntimeError);

  m.def("bundled", &bundled_model_names, "Names of the bundled model files.");
  m.def("load", &load, py::arg("robot"), py::arg("backend") = "generated",
        py::arg("params") = py::dict(),
        "The arm of a model file or bundled robot on the backend 'generated', 'numeric' or "
        "'kdl'; params: {name: value} for named parameters (default: the file's values).");

  using Inputs = std::vector<std::pair<Array, const char*>>;
  py::class_<Arm>(m, "Arm")
      .def_property_readonly("name", [](const Arm& a) { return a.model->name; })
      .def_property_readonly("backend", [](const Arm& a) { return a.kernels->backend(); })
      .def_property_readonly("dof", &Arm::n)
      .def_property_readonly("task_rows", [](const Arm& a) { return a.kernels->task_rows(); })
      .def_property_readonly("params",
                             [](const Arm& a) {
                               py::dict d;
                               for (std::size_t i = 0; i < a.params.size(); ++i)
                                 d[py::str(a.model->parameters[i].name)] = a.params[i];
                               return d;
                             })
      .def("with_params",
           [](const Arm& a, const py::kwargs& changes) {
             return Arm(a.model, a.backend, with_changes(*a.model, a.params, changes));
           },
           "The same model with named parameters changed: arm.with_params(m_load=2.0).")
      .def("fk",
           [](const Arm& a, Array q) {
             return evaluate(a, Inputs{{q, "q"}}, 4, 4, [&](const double* const* in, double* out) {
               double fk[12];
               a.kernels->fk(in[0], fk);
               homogeneous(fk, out);
             });
           },
           py::arg("q"), "End frame as a 4x4 homogeneous transform (base frame, m).")
      .def("J",
           [](const Arm& a, Array q) {
             return evaluate(a, Inputs{{q, "q"}}, a.kernels->task_rows(), a.n(),
                             [&](const double* const* in, double* out) { a.kernels->jacobian(in[0], out); });
           },
           py::arg("q"), "Task-row position Jacobian du/dq, m x n.")
      .def("Jgeo",
           [](const Arm& a, Array q) {
             return evaluate(a, Inputs{{q, "q"}}, 6, a.n(), [&](const double* const* in, double* out) {
               a.kernels->jacobian_geometric(in[0], out);
             });
           },
           py::arg("q"), "Geometric Jacobian [v; w] of the end point, 6 x n.")
      .def("Jdot",
           [](const Arm& a, Array q, Array qd) {
             return evaluate(a, Inputs{{q, "q"}, {qd, "qd"}}, a.kernels->task_rows(), a.n(),
                             [&](const double* const* in, double* out) {
                               a.kernels->jacobian_dot(in[0], in[1], out);
                             });
           },
           py::arg("q"), py::arg("qd"), "Time derivative of the task-row Jacobian, m x n.")
      .def("M",
           [](const Arm& a, Array q) {
             return evaluate(a, Inputs{{q, "q"}}, a.n(), a.n(),
                             [&](const double* const* in, double* out) { a.kernels->mass_matrix(in[0], out); });
           },
           py::arg("q"), "Mass matrix M(q), n x n.")
      .def("C",
           [](const Arm& a, Array q, Array qd) {
             return evaluate(a, Inputs{{q, "q"}, {qd, "qd"}}, a.n(), a.n(),
                             [&](const double* const* in, double* out) {
                               a.kernels->coriolis(in[0], in[1], out);
                             });
           },
           py::arg("q"), py::arg("qd"), "Coriolis matrix C(q, qd), Christoffel form, n x n.")
      .def("g",
           [](const Arm& a, Array q) {
             return evaluate(a, Inputs{{q, "q"}}, a.n(), 0,
                             [&](const double* const* in, double* out) { a.kernels->gravity(in[0], out); });
           },
           py::arg("q"), "Gravity torque g(q), n.")
      .def("tau",
           [](const Arm& a, Array q, Array qd, Array qdd) {
             return evaluate(a, Inputs{{q, "q"}, {qd, "qd"}, {qdd, "qdd"}}, a.n(), 0,
                             [&](const double* const* in, double* out) {
                               a.kernels->inverse_dynamics(in[0], in[1], in[2], out);
                             });
           },
           py::arg("q"), py::arg("qd"), py::arg("qdd"), "Inverse dynamics M qdd + C qd + g, n.")
      .def("T",
           [](const Arm& a, Array q, Array qd) {
             return evaluate(a, Inputs{{q, "q"}, {qd, "qd"}}, 0, 0,
                             [&](const double* const* in, double* out) {
                               a.kernels->kinetic_energy(in[0], in[1], out);
                             });
           },
           py::arg("q"), py::arg("qd"), "Kinetic energy (J).")
      .def("V",
           [](const Arm& a, Array q) {
             return evaluate(a, Inputs{{q, "q"}}, 0, 0, [&](const double* const* in, double* out) {
               a.kernels->potential_energy(in[0], out);
             });
           },
           py::arg("q"), "Potential energy (J).")
      .def("ellipse", &ellipse, py::arg("q") = py::none(), py::arg("point") = py::none(),
           py::arg("branch") = "", py::arg("start") = py::none(),
           py::arg("rows") = std::vector<std::string>{}, py::arg("joints") = std::vector<int>{},
           py::arg("samples") = 0, py::arg("sample") = true,
           "The ellipse report at q, or at the IK solution for point (branch, start as in "
           "`dhgen ellipse`), as the dict `dhgen ellipse --json` prints.")
      .def("__repr__", [](const Arm& a) {
        return "<dhgen.Arm " + a.model->name + ", " + std::to_string(a.n()) + " joints, " +
               a.kernels->backend() + " backend>";
      });
}
