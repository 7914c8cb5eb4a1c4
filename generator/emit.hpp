// Emission: derived kernel programs -> C++ sources (through templates/) and LaTeX.
#pragma once

#include <string>
#include <vector>

#include "model.hpp"
#include "printer.hpp"

namespace dhgen {

struct KernelSummary {
  std::string name;
  OpCount ops;
};

/// Everything `dhgen generate` writes for one model.
struct Generated {
  std::string robot;
  std::string header;  // <robot>.hpp
  std::string source;  // <robot>.cpp
  std::string latex;   // <robot>.tex
  std::vector<KernelSummary> kernels;
  double seconds = 0;  // wall time of derivation, simplification and printing
};

/// Derives, simplifies and prints every kernel of `model`. Deterministic: the same model
/// file gives byte-identical output.
Generated generate(const Model& model);

/// Writes <dir>/<robot>/<robot>.{hpp,cpp} (and .tex when `latex`). Each file is written
/// to a temporary name and renamed, so a failure never leaves half a kernel behind.
void write_generated(const Generated& g, const std::string& dir, bool latex);

}  // namespace dhgen
