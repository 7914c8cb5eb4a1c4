// Arms defined in Python (issue #27 §1): dhgen.Arm.from_dict (the model file's structure as
// Python data), dhgen.loads (a model file's text), arm.to_yaml (the model file back), and the
// DH table an Arm shows in a notebook (_repr_html_), and arm.view(q), the 3D page of
// `dhgen view` (apps/view/view_page.hpp) that a notebook shows inline.
//
// Both ways in go through the model loader and its checks (generator/model/model_loader.cpp)
// and, on the generated backend, through the kernel cache as files do (runtime/jit/
// kernel_cache.hpp: generated and compiled on first use, keyed by the sha256 of the text). A
// dict is handed to the loader as the JSON text of its data (JSON is YAML), so its problems
// are the file's, located by key path (links[2].a, lists counting from 1) rather than a line.
#include <dlfcn.h>

#include <cmath>
#include <filesystem>

#include <pybind11/stl.h>

#include "files.hpp"
#include "output/report.hpp"
#include "view/view_page.hpp"
#include "arm.hpp"
#include "text.hpp"

namespace dhgen {
namespace {

/// Where Python data enters: messages name it, and its models carry it as their source.
const char* const dict_source = "Arm.from_dict";
const char* const text_source = "<text>";
/// Lists and dicts nested deeper than a model file's are refused (a list holding itself too).
constexpr int max_depth = 8;

/// "links[2].a": the key path of messages, lists counting from 1 as the loader's do.
std::string item_path(const std::string& path, std::size_t index) {
  return (path.empty() ? "" : path) + "[" + std::to_string(index + 1) + "]";
}

[[noreturn]] void refuse(const std::string& path, const std::string& what,
                         const py::handle& value) {
  throw py::type_error(std::string(dict_source) + ": " + (path.empty() ? "the data" : path) + ": " +
                       what + ", got " + py::cast<std::string>(py::repr(value)));
}

/// `value` appended to `out` as JSON: dicts with string keys, lists and tuples (and numpy
/// arrays, as their lists), strings, numbers (a float as Python's repr, the shortest text that
/// reads back to it), booleans and None.
void append_data(const py::handle& value, const std::string& path, int depth, std::string& out) {
  if (depth > max_depth)
    refuse(path, "expected at most " + std::to_string(max_depth) + " levels of lists and dicts",
           value);
  if (value.is_none()) {
    out += "null";
  } else if (py::isinstance<py::bool_>(value)) {
    out += py::cast<bool>(value) ? "true" : "false";
  } else if (py::isinstance<py::str>(value)) {
    out += nlohmann::json(py::cast<std::string>(value)).dump();
  } else if (py::isinstance<py::dict>(value)) {
    out += "{";
    bool first = true;
    for (auto [key, item] : py::reinterpret_borrow<py::dict>(value)) {
      if (!py::isinstance<py::str>(key)) refuse(path, "expected string keys", key);
      const std::string name = py::cast<std::string>(key);
      out += (first ? "" : ", ") + nlohmann::json(name).dump() + ": ";
      append_data(item, path.empty() ? name : path + "." + name, depth + 1, out);
      first = false;
    }
    out += "}";
  } else if (py::isinstance<py::array>(value)) {
    append_data(value.attr("tolist")(), path, depth, out);
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    const py::list items(py::reinterpret_borrow<py::object>(value));
    out += "[";
    for (std::size_t i = 0; i < items.size(); ++i) {
      out += i ? ", " : "";
      append_data(items[i], item_path(path, i), depth + 1, out);
    }
    out += "]";
  } else if (py::isinstance<py::int_>(value) || py::hasattr(value, "__index__")) {
    out += py::cast<std::string>(py::str(py::int_(py::reinterpret_borrow<py::object>(value))));
  } else if (py::hasattr(value, "__float__")) {
    out += py::cast<std::string>(py::repr(py::float_(py::reinterpret_borrow<py::object>(value))));
  } else {
    refuse(path, "expected a dict, a list, a string, a number, a boolean or None", value);
  }
}

/// The model of `data` (the model file's structure): load_model_data, whose problems and
/// warnings are located by key path only, and whose Model keeps no lines (those of the JSON
/// text would mean nothing to its writer).
Model model_of_data(const py::dict& data) {
  std::string text;
  append_data(data, "", 0, text);
  std::vector<std::string> warnings;
  Model model = load_model_data(text, dict_source, &warnings);
  warn_all(warnings);
  return model;
}

Arm from_dict(const py::dict& data, const std::string& backend, const py::dict& params) {
  return Arm(with_changes(model_of_data(data), params), backend);
}

Arm from_text(const std::string& text, const std::string& backend, const py::dict& params) {
  std::vector<std::string> warnings;
  Model model = load_model_text(text, text_source, &warnings);
  warn_all(warnings);
  return Arm(with_changes(model, params), backend);
}

/// arm.view(q): the page of `dhgen view` at q; a notebook shows it in an iframe (srcdoc).
struct View {
  std::string html;
};

View arm_view(const Arm& arm, std::optional<Array> q, const std::vector<std::string>& rows,
              const std::vector<int>& joints) {
  ViewOptions options;
  options.q = q ? vector(*q, arm.n(), "q") : Eigen::VectorXd::Zero(arm.n());
  if (!rows.empty()) {
    options.ellipsoid_rows.clear();
    for (const int r : axes(rows))
      if (r <= 2) options.ellipsoid_rows.push_back(r);
  }
  options.ellipsoid_joints = zero_based(joints);
  return {view_page(*arm.model, options)};
}

/// The DH table as an HTML table: a notebook's view of an Arm.
std::string dh_table_html(const Arm& arm) {
  const Model& m = *arm.model;
  std::string html = "<table><caption>" + report::html_escape(m.name) + ": " + to_string(m.convention) +
                     " DH, " + std::to_string(arm.n()) + " joints, " + arm.kernels->backend() +
                     " backend</caption>\n<tr><th>#</th><th>name</th><th>joint</th><th>a (m)</th>"
                     "<th>&alpha; (rad)</th><th>d (m)</th><th>&theta; (rad)</th><th>mass (kg)"
                     "</th><th>limits (rad or m)</th></tr>\n";
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    const Link& l = m.links[i];
    html += "<tr><td>" + std::to_string(i + 1) + "</td>";
    for (const std::string& cell :
         {l.name, std::string(to_string(l.joint)), l.a.str(), l.alpha.str(), l.d.str(),
          l.theta.str(), l.mass.str(),
          l.q_min && l.q_max ? significant(*l.q_min) + " .. " + significant(*l.q_max)
                             : std::string("")})
      html += "<td>" + report::html_escape(cell) + "</td>";
    html += "</tr>\n";
  }
  return html + "</table>";
}

/// The frame after each DH row at one state q: (L, 4, 4) homogeneous transforms (m).
py::array_t<double> frames(const Arm& arm, const Array& q) {
  const Eigen::VectorXd x = vector(q, arm.n(), "q");
  const int count = arm.kernels->frame_count();
  std::vector<double> f(12 * static_cast<std::size_t>(count));
  arm.kernels->frames(x.data(), f.data());
  py::array_t<double> out({count, 4, 4});
  for (int i = 0; i < count; ++i) {
    const double* F = f.data() + 12 * i;  // position (3), rotation (3x3, column-major)
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) out.mutable_at(i, r, c) = F[3 + 3 * c + r];
      out.mutable_at(i, r, 3) = F[r];
      out.mutable_at(i, 3, r) = 0;
    }
    out.mutable_at(i, 3, 3) = 1;
  }
  return out;
}

/// The folder of the pure-Python submodules (dhgen.plot): dhgen/ beside the extension's file.
py::list submodule_path() {
  py::list path;
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&submodule_path), &info) && info.dli_fname)
    path.append((std::filesystem::path(info.dli_fname).parent_path() / "dhgen").string());
  return path;
}

}  // namespace

void warn_all(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 2) != 0) throw py::error_already_set();
}

void add_arm_data(py::module_& m, py::class_<Arm>& arm) {
  // A module with __path__ is a package: `import dhgen.plot` finds dhgen/plot.py there.
  m.attr("__path__") = submodule_path();
  py::class_<View>(m, "View", "The 3D page of an arm (arm.view); Jupyter shows it inline.")
      .def_readonly("html", &View::html, "The self-contained HTML page.")
      .def(
          "save",
          [](const View& v, const std::string& path) { write_file(path, v.html); },
          py::arg("path"), "Writes the page to `path` (as `dhgen view -o` does).")
      .def(
          "_repr_html_",
          [](const View& v) {
            return "<iframe srcdoc=\"" + report::html_escape(v.html) +
                   "\" style=\"width: 100%; height: 640px; border: 0\"></iframe>";
          },
          "The page in an iframe (its srcdoc), as a notebook shows it.");
  arm.def_static("from_dict", &from_dict, py::arg("data"), py::arg("backend") = "generated",
                 py::arg("params") = py::dict(),
                 "The arm of a model given as Python data: the model file's structure "
                 "({'name': ..., 'links': [{'joint': 'revolute', 'a': 0.25, ...}]}), lengths in "
                 "m, angles in rad (or as the file's 'units' key says), masses in kg, inertias "
                 "in kg m^2; numbers or expression strings ('pi/2', 'l1/2'). Checked as a model "
                 "file is: ModelError naming each problem by its key path (links[2].a, lists "
                 "counting from 1); TypeError for data no model file could hold. On the "
                 "generated backend the kernels are generated and compiled on first use and "
                 "cached, as for a file.");
  m.def("loads", &from_text, py::arg("text"), py::arg("backend") = "generated",
        py::arg("params") = py::dict(),
        "The arm of a model file's text (YAML), checked as the file would be: ModelError "
        "naming '<text>', line and field. Kernels as dhgen.load's.");
  arm.def(
         "to_yaml", [](const Arm& a) { return model_yaml(*a.model); },
         "The model file of this arm (YAML text; m, rad, kg, kg m^2), parameters at the values "
         "in use: dhgen.loads(arm.to_yaml()) is the same arm.")
      .def("frames", &frames, py::arg("q"),
           "Every DH frame at one state q (n values, rad or m): an (L, 4, 4) array, the "
           "homogeneous transform (base frame, m) after each of the L DH rows.")
      .def("_repr_html_", &dh_table_html, "The DH table as an HTML table (Jupyter shows it).")
      .def("view", &arm_view, py::arg("q") = py::none(),
           py::arg("rows") = std::vector<std::string>{}, py::arg("joints") = std::vector<int>{},
           "The 3D page of `dhgen view` at q (n values, rad or m; default zeros): the links, "
           "DH frames, joint axes, centres of mass and the velocity ellipsoid of the position "
           "rows `rows` (default x, y, z) and `joints` (1-based; default all), a slider per "
           "joint. A dhgen.View: a notebook shows it inline, .html is the page, "
           ".save(path) writes it.");
}

}  // namespace dhgen
