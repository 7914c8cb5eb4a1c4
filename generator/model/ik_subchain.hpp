// The closed forms of the task-reduced arms, read from their DH rows: which one fits a model
// (the planar 2R, the PUMA's first three joints to the wrist centre) and its constants, the
// SubChain of templates/abi/kernel_ik.h (docs/methods.md §3, "Planar and positional
// sub-chains"). The generator emits them as the arm's inverse_kinematics kernel; the runtime's
// ik_planar2r, ik_puma3 and IkSolver solve with the same constants and functions.
#pragma once

#include <string>

// kernel_ik.h needs kernel_abi.h and kernel_sincos.h before it.
// clang-format off
#include "kernel_abi.h"
#include "kernel_sincos.h"
#include "kernel_ik.h"
// clang-format on
#include "model.hpp"

namespace dhgen {

/// Why the planar 2R closed form does not fit `m`, or "" when it does: two revolute
/// standard-DH rows with alpha = 0, theta offsets 0, a1, a2 > 0, task rows [x, y].
std::string planar2r_mismatch(const NumericModel& m);
/// Why the PUMA-3 closed form does not fit `m`, or "" when it does: four standard-DH rows
/// (revolute, revolute, revolute, fixed), alpha = pi/2, 0, -pi/2, a1 = d3 = a4 = 0, a2 > 0,
/// a3 or d4 nonzero, task rows [x, y, z].
std::string puma3_mismatch(const NumericModel& m);

/// The closed form that fits `m` with its constants (structure ik::planar_2r or
/// ik::positional_3r; 0 when neither fits), joint limits infinite, `tolerance` (m) the
/// distance outside the workspace still counted on its boundary.
ik::SubChain subchain(const NumericModel& m, double tolerance = 1e-9);

}  // namespace dhgen
