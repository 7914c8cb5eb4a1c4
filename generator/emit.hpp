// Emission: derived kernel programs -> C++ sources (through templates/) and LaTeX.
#pragma once

#include <string>
#include <vector>

#include "base_grouping.hpp"
#include "model.hpp"
#include "policy.hpp"
#include "printer.hpp"

namespace dhgen {

struct KernelSummary {
  std::string name;
  OpCount ops;
};

/// Everything `dhgen generate` writes for one model.
struct Generated {
  std::string robot;
  std::string header;              // <robot>.hpp
  std::string source;              // <robot>.cpp
  std::string latex;               // <robot>.tex (when GenerateOptions::latex)
  std::vector<std::string> notes;  // what the user should know (a LaTeX fallback)
  std::vector<KernelSummary> kernels;
  std::string ik_summary;  // inverse kinematics: "closed form: ..." or "numeric only (why)"
  BaseGrouping base;       // the base parameters: the QR's, written as the rules group them
  double seconds = 0;      // wall time of derivation, simplification and printing
};

struct GenerateOptions {
  bool latex = false;  // also the LaTeX document
  /// Largest closed form (expression nodes of one value) the LaTeX document writes out; a
  /// kernel with larger ones is written as its program of intermediate quantities.
  std::size_t closed_form_limit = 400;
  /// The work each kernel's derivation may do (policy.hpp); beyond it generate throws a
  /// ModelError naming the kernel.
  Budget budget{};
};

/// Derives, simplifies and prints every kernel of `model`. Deterministic: the same model
/// file gives byte-identical output.
Generated generate(const Model& model, const GenerateOptions& options = {});

/// How many times generate() has run in this process: the kernel cache's tests check with it
/// that a cache hit generates nothing.
long generate_calls();

/// Writes <dir>/<robot>/<robot>.{hpp,cpp} (and .tex when `latex`) all or nothing, through
/// fresh temporaries that are never a planted file or symlink (files.hpp).
void write_generated(const Generated& g, const std::string& dir, bool latex);

}  // namespace dhgen
