#include "ik_subchain.hpp"

#include <cmath>
#include <limits>

#include "text.hpp"

namespace dhgen {

namespace {

constexpr double pi = 3.14159265358979323846;

bool near(double value, double expected) { return std::abs(value - expected) <= 1e-12; }
std::string num(double x) { return significant(x); }

std::string task_names(const std::vector<int>& task) {
  std::string s;
  for (int row : task) s += (s.empty() ? "" : ", ") + std::string(axis_name(row));
  return s;
}

}  // namespace

std::string planar2r_mismatch(const NumericModel& m) {
  if (m.convention != Convention::standard) return "expected standard DH";
  if (m.links.size() != 2) return "expected 2 DH rows, got " + std::to_string(m.links.size());
  for (std::size_t i = 0; i < 2; ++i) {
    const NumericLink& l = m.links[i];
    const std::string row = "row " + std::to_string(i + 1) + ": expected ";
    if (l.joint != JointType::revolute) return row + "a revolute joint";
    if (!near(l.alpha, 0)) return row + "alpha = 0, got " + num(l.alpha);
    if (!near(l.theta, 0)) return row + "theta offset 0, got " + num(l.theta);
    if (!(l.a > 0)) return row + "a > 0, got " + num(l.a);
  }
  if (m.task != std::vector<int>{0, 1})
    return "expected task rows [x, y], got [" + task_names(m.task) + "]";
  return "";
}

std::string puma3_mismatch(const NumericModel& m) {
  if (m.convention != Convention::standard) return "expected standard DH";
  if (m.links.size() != 4) return "expected 4 DH rows, got " + std::to_string(m.links.size());
  const JointType joints[4] = {JointType::revolute, JointType::revolute, JointType::revolute,
                               JointType::fixed};
  const double alphas[3] = {pi / 2, 0, -pi / 2};
  for (std::size_t i = 0; i < 4; ++i) {
    const NumericLink& l = m.links[i];
    const std::string row = "row " + std::to_string(i + 1) + ": expected ";
    if (l.joint != joints[i]) return row + "a " + to_string(joints[i]) + " joint";
    if (i < 3 && !near(l.alpha, alphas[i]))
      return row + "alpha = " + num(alphas[i]) + ", got " + num(l.alpha);
  }
  if (!near(m.links[0].a, 0)) return "row 1: expected a = 0, got " + num(m.links[0].a);
  if (!near(m.links[2].d, 0)) return "row 3: expected d = 0, got " + num(m.links[2].d);
  if (!near(m.links[3].a, 0)) return "row 4: expected a = 0, got " + num(m.links[3].a);
  if (!(m.links[1].a > 0)) return "row 2: expected a > 0, got " + num(m.links[1].a);
  if (std::hypot(m.links[2].a, m.links[3].d) == 0) return "rows 3-4: expected a3 or d4 nonzero";
  if (m.task != std::vector<int>{0, 1, 2})
    return "expected task rows [x, y, z], got [" + task_names(m.task) + "]";
  return "";
}

ik::SubChain subchain(const NumericModel& m, double tolerance) {
  const double inf = std::numeric_limits<double>::infinity();
  ik::SubChain s{};
  for (int k = 0; k < 3; ++k) s.lower[k] = -inf, s.upper[k] = inf;
  s.tolerance = tolerance;
  if (planar2r_mismatch(m).empty()) {
    s.structure = ik::planar_2r;
    s.a1 = m.links[0].a, s.a2 = m.links[1].a;
  } else if (puma3_mismatch(m).empty()) {
    // thesis table 2.3: h = d1, g = d2, k = a2, l = a3, f = d4 (runtime/analysis/ik.hpp)
    const double l = m.links[2].a, f = m.links[3].d;
    s.structure = ik::positional_3r;
    s.h = m.links[0].d, s.g = m.links[1].d, s.k = m.links[1].a;
    s.L = std::hypot(l, f), s.beta = std::atan2(f, l);
    for (int k = 0; k < 3; ++k) s.offset[k] = m.links[k].theta;
  }
  return s;
}

}  // namespace dhgen
