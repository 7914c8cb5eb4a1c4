// Derivation: a Chain's kinematics and dynamics as straight-line programs, one per kernel.
#pragma once

#include <string>
#include <vector>

#include "base_parameters.hpp"
#include "chain.hpp"
#include "program.hpp"

namespace dhgen {

/// One kernel's program. Outputs are laid out as runtime/kernels.hpp documents (matrices
/// column-major, `rows` x `cols`).
struct KernelProgram {
  std::string name;     // as in kernel_names()
  std::string summary;  // one line: what it computes
  std::string symbol;   // name of the output in comments (M, g, tau, ...)
  std::string tex;      // and in LaTeX (M, g, \tau, ...)
  bool uses_qd = false, uses_qdd = false;
  int rows = 0, cols = 0;
  Program program;
};

/// Every kernel of kernel_names(), in that order, derived with the generated code's policy
/// (CSE + trigonometric simplification, policy.hpp), each within `budget`: beyond it,
/// ExpressionTooLarge naming the kernel.
std::vector<KernelProgram> derive_kernels(const Chain& chain, const Budget& budget = {});
/// One kernel of derive_kernels by name; std::invalid_argument for a name not in the table.
KernelProgram derive_kernel(const Chain& chain, const std::string& name, const Budget& budget = {});

/// The base parameters of the chain's regressor (base_parameters.hpp) with its parameters at
/// the model file's values; regressor_base holds the columns they lead.
BaseParameters chain_base_parameters(const Chain& chain);

/// The same derivation without CSE: programs without temporaries whose outputs are closed
/// forms in the inputs. A kernel one of whose values outgrows `max_size` expression nodes
/// is left out and named in `too_large`.
struct ClosedForms {
  std::vector<KernelProgram> kernels;
  std::vector<std::string> too_large;
};
ClosedForms derive_closed_forms(const Chain& chain, std::size_t max_size);

}  // namespace dhgen
