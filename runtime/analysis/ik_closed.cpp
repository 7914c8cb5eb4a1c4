#include "analysis/ik_closed.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dhgen {

std::string ik_branch_label(int flags, const std::string& structure) {
  if (structure.rfind("KDL ", 0) == 0) return "KDL LMA (no branch labels)";
  std::string label = std::string("shoulder ") + (flags & DHGEN_IK_SHOULDER_RIGHT ? "2" : "1") +
                      ", elbow " + (flags & DHGEN_IK_ELBOW_DOWN ? "2" : "1") + ", wrist " +
                      (flags & DHGEN_IK_WRIST_FLIP ? "2" : "1");
  const bool three_parallel = structure.find("axes 2, 3 and 4 parallel") != std::string::npos;
  if (flags & DHGEN_IK_WRIST_SINGULAR)
    label += three_parallel ? ", wrist singular (axis 6 parallel to axes 2-4: a family, one member)"
                            : ", wrist singular (q4 + q6 family, q4 = 0)";
  if (flags & DHGEN_IK_SHOULDER_SINGULAR) label += ", shoulder singular (q1 free, q1 = 0)";
  return label;
}

std::array<double, 12> end_pose(const Kernels& kernels, const double* q) {
  double F[12];  // fk: p, then R column-major
  kernels.fk(q, F);
  std::array<double, 12> pose;
  for (int i = 0; i < 3; ++i) {
    pose[9 + i] = F[i];
    for (int j = 0; j < 3; ++j) pose[3 * i + j] = F[3 + i + 3 * j];
  }
  return pose;
}

bool closed_form_of_point(const Kernels& kernels) {
  return kernels.has_inverse_kinematics() &&
         kernels.ik_structure().find("(task rows") != std::string::npos;  // ik_subchain
}

namespace {

/// The name ik_solve gives the branch a task-reduced arm's solution flags name.
std::string point_branch(int flags, int dof) {
  const bool down = flags & DHGEN_IK_ELBOW_DOWN, right = flags & DHGEN_IK_SHOULDER_RIGHT;
  if (dof == 2) return to_string(down ? Branch2R::elbow_down : Branch2R::elbow_up);
  return to_string(right ? (down ? Puma3Branch::right_down : Puma3Branch::right_up)
                         : (down ? Puma3Branch::left_down : Puma3Branch::left_up));
}

/// The pose inverse_kinematics takes for `goal` (a task-reduced arm reads p only).
void goal_pose(const Kernels& kernels, const IkGoal& goal, double* pose) {
  std::fill(pose, pose + 12, 0.0);
  if (closed_form_of_point(kernels)) {
    bool leading_rows = static_cast<int>(goal.rows.size()) == kernels.task_rows();
    for (std::size_t i = 0; leading_rows && i < goal.rows.size(); ++i)
      leading_rows = goal.rows[i] == static_cast<int>(i);  // x, y (, z): what the kernel reads
    if (goal.rotation || !leading_rows)
      throw std::invalid_argument(
          "the closed-form inverse kinematics of a task-reduced arm solves a point on its task "
          "rows (" + kernels.ik_structure() + ")");
    for (std::size_t i = 0; i < goal.rows.size(); ++i) pose[9 + goal.rows[i]] = goal.position[i];
    return;
  }
  if (!goal.rotation || goal.rows != std::vector<int>{0, 1, 2})
    throw std::invalid_argument(
        "closed-form inverse kinematics needs a full pose (position and orientation)");
  for (int i = 0; i < 3; ++i) {
    pose[9 + i] = goal.position[i];
    for (int j = 0; j < 3; ++j) pose[3 * i + j] = (*goal.rotation)(i, j);
  }
}

}  // namespace

ClosedIkResult ik_closed(const Kernels& kernels, const IkGoal& goal) {
  if (!kernels.has_inverse_kinematics())
    throw std::invalid_argument("closed-form inverse kinematics: " + kernels.ik_structure());
  const int n = kernels.dof();
  double pose[12], solutions[DHGEN_IK_MAX_SOLUTIONS * 6];
  int count = 0, flags[DHGEN_IK_MAX_SOLUTIONS];
  goal_pose(kernels, goal, pose);
  kernels.inverse_kinematics(pose, nullptr, solutions, &count, flags);
  ClosedIkResult out;
  if (count == 0) {
    out.unreachable = flags[0] == DHGEN_IK_UNREACHABLE;
    out.distance = out.unreachable ? solutions[0] : 0;
    return out;
  }
  for (int i = 0; i < count; ++i) {
    IkSolution s;
    s.q = Eigen::Map<const Eigen::VectorXd>(solutions + n * i, n);
    const Eigen::VectorXd position = kernels.position(s.q);
    for (std::size_t r = 0; r < goal.rows.size(); ++r)
      s.residual = std::hypot(s.residual, position[goal.rows[r]] - goal.position[r]);
    if (goal.rotation)
      s.rotation_error =
          rotation_vector(*goal.rotation * kernels.orientation(s.q).transpose()).norm();
    s.converged = s.residual <= 1e-9 && s.rotation_error <= 1e-9;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(goal.rotation ? kernels.Jgeo(s.q) : kernels.J(s.q));
    s.min_singular_value = svd.singularValues().minCoeff();
    s.near_singular = s.min_singular_value < IkOptions{}.singular_threshold;
    s.branch = goal.rotation ? ik_branch_label(flags[i], kernels.ik_structure())
                             : point_branch(flags[i], n);
    out.branches.solutions.push_back(std::move(s));
  }
  std::sort(out.branches.solutions.begin(), out.branches.solutions.end(),
            [](const IkSolution& a, const IkSolution& b) {
              return std::lexicographical_compare(a.q.data(), a.q.data() + a.q.size(), b.q.data(),
                                                  b.q.data() + b.q.size());
            });
  return out;
}

}  // namespace dhgen
