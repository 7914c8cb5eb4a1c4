// A model as URDF, so that the same arm can be loaded in ROS, Pinocchio or a simulator.
//
// Every DH row becomes a URDF link and the joint that moves it; a fixed row a fixed joint.
// Row i's transform splits as pre_i · motion_i(q_i) · post_i — standard DH
// pre = 1, post = Rot_z(theta) Trans_z(d) Trans_x(a) Rot_x(alpha) (the offset of the joint
// variable included); modified DH pre = Rot_x(alpha) Trans_x(a) Rot_z(theta) Trans_z(d),
// post = 1 — so that URDF link i's frame is DH frame i-1 · pre_i · motion_i, joint i's origin
// is post_{i-1} · pre_i, its axis z, and the URDF joint value is dhgen's q_i (docs/methods.md
// §1). Each link's COM and inertia, given in its DH frame (= URDF link frame · post_i), are
// moved into the URDF link frame; a last fixed joint (origin post_n) carries the link
// <robot>_end, whose frame is the end frame of the fk kernel. The root link is <robot>_base,
// the DH base frame.
#pragma once

#include <string>
#include <vector>

#include "model.hpp"

namespace dhgen {

/// The URDF text of `model` at `params` (Model::parameters order; empty: the file's values).
/// A revolute joint without limits becomes `continuous`; effort and velocity limits, which a
/// model file does not state, are written as 0. Gravity, which URDF cannot hold, is stated
/// in a comment. Throws std::invalid_argument for a prismatic joint without limits (URDF
/// requires them) or a link named like the root or end link.
std::string urdf(const Model& model, const std::vector<double>& params = {});

}  // namespace dhgen
