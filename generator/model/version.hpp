#pragma once
namespace dhgen {
/// Version of the generator, written into every generated banner and cache key.
const char* generator_version();
/// This build of the generator: the sha256 of its sources, its templates, the kernel ABI headers,
/// the kernel cache's compile flags (runtime/jit/compile_flags.hpp) and the GiNaC version
/// (generator/build_id.cmake).
/// Unlike the version it changes with every change of the generator's output, so the kernel
/// cache keys its entries by it.
const char* generator_build_id();
}  // namespace dhgen
