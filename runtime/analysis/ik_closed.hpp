// Every solution of a pose from the closed-form inverse kinematics the generator emits
// (Kernels::inverse_kinematics, kernel_abi.h; docs/methods.md §3), reported as ik_branches
// reports the numeric multi-start search (analysis/ik.hpp).
#pragma once

#include <array>
#include <string>

#include "analysis/ik.hpp"
#include "kernels.hpp"

namespace dhgen {

/// The branch a solution's flags name: "shoulder 1|2, elbow 1|2, wrist 1|2" (which root of each
/// stage's subproblem, docs/methods.md §3) and ", wrist singular" / ", shoulder singular", the
/// wrist's family as the closed form's `structure` (Kernels::ik_structure) has it; the KDL
/// backend's solutions, which have no branches, "KDL LMA (no branch labels)".
std::string ik_branch_label(int flags, const std::string& structure);

/// Whether the kernels' closed form solves a point on the task rows (a task-reduced arm: the
/// planar 2R, the PUMA-3; docs/methods.md §3) rather than a full pose.
bool closed_form_of_point(const Kernels& kernels);

/// The end frame's pose at q as inverse_kinematics takes it: R row-major, then p (12 values).
std::array<double, 12> end_pose(const Kernels& kernels, const double* q);

/// Every solution of `goal` (a full pose: rows x, y, z and a rotation) by the closed form of
/// `kernels` (has_inverse_kinematics()), sorted by q, each with its pose errors measured by
/// the kernels' fk, the smallest singular value of the geometric Jacobian and its branch
/// label; IkBranches::seeds is 0. No solution: `solutions` is empty and `distance` (when the
/// target is out of reach) how far the wrist centre lies outside the workspace (m).
/// For a task-reduced arm (closed_form_of_point) the goal is a point on the model's task rows,
/// and the branches are named as ik_solve names them ("elbow-down", "left-up", ...).
/// std::invalid_argument when the goal is not what the closed form solves or the kernels have
/// none.
struct ClosedIkResult {
  IkBranches branches;
  bool unreachable = false;     // outside the workspace (else, when empty: beyond the limits)
  double distance = 0;          // m, when unreachable
};
ClosedIkResult ik_closed(const Kernels& kernels, const IkGoal& goal);

}  // namespace dhgen
