// What the files of the Python module share (python/dhgen_module.cpp: the kernels, ellipses,
// maps, energy, sweeps; python/arm_data.cpp and arm_commands.cpp: arms from Python data and text,
// the commands as methods, issue #27).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/energy.hpp"
#include "analysis/manipulability.hpp"
#include "analysis/trajectory.hpp"
#include "backends.hpp"
#include "model.hpp"

namespace dhgen {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A model's kernels on one backend, at the model's parameter values (Parameter::value).
struct Arm {
  std::shared_ptr<const Model> model;
  std::string backend;
  std::shared_ptr<const Kernels> kernels;

  Arm(std::shared_ptr<const Model> m, std::string b)
      : model(std::move(m)), backend(std::move(b)), kernels(make_kernels(*model, backend)) {}
  int n() const { return kernels->dof(); }
};

/// A JSON value as Python data (dicts, lists, floats, ...).
py::object to_python(const nlohmann::json& j);
/// One state (n values) as an Eigen vector; `name` names the argument in errors.
Eigen::VectorXd vector(const Array& a, int n, const char* name);
/// Task rows ["x", "z"] -> axes {0, 2}.
std::vector<int> axes(const std::vector<std::string>& rows);
/// 1-based joint numbers -> 0-based indices.
std::vector<int> zero_based(const std::vector<int>& joints);
/// Task rows and 1-based joints -> a Selection of `model`.
Selection selection_of(const Model& model, const std::vector<std::string>& rows,
                       const std::vector<int>& joints);
/// Path 'line', 'arc' or 'halfsine'; ValueError for another.
PathKind path_kind(const std::string& path);
/// What arm.energy and arm.place share: the selection (task rows, 1-based joints), IK branch,
/// joint positions q, null-space motion, timing profile, power model and quadrature, each
/// checked (ValueError naming the keyword).
struct MotionSettings {
  TrajectoryOptions trajectory;
  EnergyOptions energy;
  Profile profile;
};
MotionSettings motion_settings(const Arm& arm, const std::string& branch, std::optional<Array> q,
                               const std::vector<std::string>& rows, const std::vector<int>& joints,
                               const std::string& nullspace, const std::string& profile,
                               double accel_time, const std::string& power,
                               const std::string& quadrature);
/// `model` with the named `changes` applied and checked (with_parameters).
std::shared_ptr<const Model> with_changes(const Model& model, const py::dict& changes);

/// The columns of `dhgen energy`'s trajectory.csv (output/trajectory_files.hpp) as
/// {column: array}: what arm.energy(..., series=True) adds and dhgen.plot.trajectory draws.
py::dict trajectory_series(const Trajectory& trajectory, PowerModel power);

/// The model loader's warnings (unused parameters, no gravity, ...) as Python UserWarnings
/// (python/arm_data.cpp): dhgen.load, loads and Arm.from_dict give them alike.
void warn_all(const std::vector<std::string>& warnings);
/// Arms from Python data and YAML text, arm.to_yaml, the DH table in notebooks
/// (python/arm_data.cpp).
void add_arm_data(py::module_& m, py::class_<Arm>& arm);
/// The commands of the command line as methods: compare, ik, place, identify, urdf, generate
/// (python/arm_commands.cpp).
void add_arm_commands(py::class_<Arm>& arm);

}  // namespace dhgen
