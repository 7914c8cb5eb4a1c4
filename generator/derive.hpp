// Derivation: a Chain's kinematics and dynamics as straight-line programs, one per kernel.
#pragma once

#include <string>
#include <vector>

#include "chain.hpp"
#include "program.hpp"

namespace dhgen {

/// One kernel's program. Outputs are laid out as runtime/kernels.hpp documents (matrices
/// column-major, `rows` x `cols`).
struct KernelProgram {
  std::string name;                 // as in kernel_names()
  std::string summary;              // one line: what it computes
  bool uses_qd = false, uses_qdd = false;
  int rows = 0, cols = 0;
  Program program;
};

/// Every kernel of kernel_names(), in that order.
std::vector<KernelProgram> derive_kernels(const Chain& chain);

}  // namespace dhgen
