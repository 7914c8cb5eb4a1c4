// The kernels compiled into dhgen: one generated table per model under robots/.
#pragma once

#include <string>
#include <vector>

#include "kernel_abi.h"

namespace dhgen {

/// Names of the robots whose generated kernels are compiled in, sorted.
std::vector<std::string> bundled_robots();
/// The compiled-in table of `robot`, or nullptr.
const dhgen_kernel_table* find_bundled(const std::string& robot);

}  // namespace dhgen
