// The task rows and joints an analysis looks at (manipulability.hpp, make_selection).
#include <algorithm>
#include <stdexcept>
#include <string>

#include "analysis/manipulability.hpp"
#include "text.hpp"

namespace dhgen {

Selection make_selection(const Model& model, const std::vector<int>& axes,
                         const std::vector<int>& joints) {
  std::vector<int> wanted = axes.empty() ? model.task : axes;
  std::sort(wanted.begin(), wanted.end());
  Selection s;
  for (std::size_t i = 0; i < wanted.size(); ++i) {
    if (wanted[i] < 0 || wanted[i] > 5)
      throw std::invalid_argument("task axis " + std::to_string(wanted[i]) +
                                  ": expected 0 to 5 (x, y, z, wx, wy, wz)");
    if (i > 0 && wanted[i] == wanted[i - 1])
      throw std::invalid_argument(std::string("task row ") + axis_name(wanted[i]) +
                                  " is given twice");
    const auto row = std::find(model.task.begin(), model.task.end(), wanted[i]);
    if (row == model.task.end()) {
      std::vector<std::string> rows;
      for (int t : model.task) rows.push_back(axis_name(t));
      throw std::invalid_argument(std::string("task row ") + axis_name(wanted[i]) +
                                  " is not a task row of " + model.name +
                                  " (its task rows: " + join(rows) + ")");
    }
    s.rows.push_back(static_cast<int>(row - model.task.begin()));
    if (is_angular_row(wanted[i])) ++s.angular_rows;
  }
  const int n = model.dof();
  if (joints.empty()) {
    for (int j = 0; j < n; ++j) s.joints.push_back(j);
    return s;
  }
  s.joints = joints;
  std::sort(s.joints.begin(), s.joints.end());
  for (std::size_t i = 0; i < s.joints.size(); ++i) {
    if (s.joints[i] < 0 || s.joints[i] >= n)
      throw std::invalid_argument("joint " + std::to_string(s.joints[i] + 1) + ": " + model.name +
                                  " has joints 1.." + std::to_string(n));
    if (i > 0 && s.joints[i] == s.joints[i - 1])
      throw std::invalid_argument("joint " + std::to_string(s.joints[i] + 1) + " is given twice");
  }
  return s;
}

}  // namespace dhgen
