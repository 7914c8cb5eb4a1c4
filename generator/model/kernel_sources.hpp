// The generator as the runtime's kernel cache uses it: a model's kernel sources, emitted on
// demand. Declared here, in the model library, so that the runtime includes nothing of the
// generator outside generator/model/ (docs/design.md, Layout); defined by the generator
// (emit.cpp), which whoever compiles kernels on demand links (dhgen_runtime does, privately).
#pragma once

#include <string>

#include "model.hpp"

namespace dhgen {

/// The C++ sources generate() (emit.hpp) writes for `model`: <robot>.hpp and <robot>.cpp.
struct KernelSources {
  std::string header;
  std::string source;
};

/// Derives, simplifies and prints every kernel of `model`, as generate(model) does.
KernelSources kernel_sources(const Model& model);

}  // namespace dhgen
