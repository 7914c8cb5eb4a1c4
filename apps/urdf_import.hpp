// URDF to model file (dhgen import; docs/guide.md, URDF import; docs/methods.md §1): the joint
// axes of a serial URDF chain at q = 0 become DH rows by their common normals, with a fixed row
// before them where the URDF root frame is not a DH frame 0 and one after them where the last
// link's frame is not the last DH frame; each link's inertia moves into the DH frame of its body.
#pragma once

#include <Eigen/Core>
#include <string>

#include "model.hpp"

namespace dhgen::cli {

struct ImportOptions {
  Convention convention = Convention::standard;
  Eigen::Vector3d gravity{0, 0, -9.81};  // URDF states none
};

/// The model file for the URDF `text` (read from `source`, which messages name). What a serial
/// DH chain cannot hold (a branch, a floating or planar joint, a mimic joint, no joint) is a
/// ModelError naming the URDF's line.
std::string import_urdf(const std::string& text, const std::string& source,
                        const ImportOptions& options);

}  // namespace dhgen::cli
