// Closed-form inverse kinematics: the structure of an arm's DH rows and the geometry the
// subproblem solver of templates/abi/kernel_ik.h needs (docs/methods.md §3).
#pragma once

#include <array>
#include <string>

#include "chain.hpp"
#include "ik_subchain.hpp"
#include "model.hpp"

namespace dhgen {

/// What the generator found: a closed form (a structure and the arm's geometry at q = 0) or
/// why there is none.
struct IkStructure {
  bool closed = false;
  std::string summary;  // "spherical wrist, axes 2 and 3 parallel" or "numeric only (why)"
  int structure = 0;    // kernel_ik.h's Structure
  bool prismatic3 = false;
  std::array<std::array<double, 3>, 6> w{}, p{};
  std::array<double, 3> c{}, o{}, Mp{}, v{};
  std::array<double, 9> MR{};
  std::array<bool, 6> revolute{};
  std::array<double, 6> lower{}, upper{};
  double tolerance = 1e-9;
  bool subchain = false;  // a task-reduced arm's closed form (kernel_ik.h SubChain) in `sub`
  ik::SubChain sub{};
};

/// The structure of `model`'s chain: six joints, either the last three revolute with axes
/// meeting in a point and the first three with axes 2 and 3 parallel (all revolute) or with
/// axes 1 and 2 meeting (joint 3 revolute or prismatic), or all revolute with axes 2, 3 and 4
/// parallel and axes 5 and 6 meeting (the UR family). Geometry depending on a named parameter
/// is not derived (the closed form's constants are numbers).
IkStructure ik_structure(const Model& model, const Chain& chain);

/// The C++ of the generated `inverse_kinematics` kernel for a closed form: the Geometry constant
/// and the function (calling fk_sincos and jacobian_geometric_sincos of the same source).
std::string ik_source(const IkStructure& ik);

}  // namespace dhgen
