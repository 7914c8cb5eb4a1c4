// Generated kernels for any model file (DESIGN.md, The command line): the generator's output,
// compiled with the system compiler into a shared library, loaded with dlopen and cached on
// disk, keyed by the model's sha256 and the generator version.
//
// Cache layout, one directory per entry, built in a temporary directory and renamed into place
// so that no process ever sees half an entry:
//
//   <root>/<robot>-<first 16 hex digits of the model's sha256>-<generator version>/
//       <robot>.hpp, <robot>.cpp, kernel_abi.h    the sources compiled
//       <robot>-<first 16 hex digits of its sha256>.so
//       compile.log                               the compiler's stdout and stderr
//       manifest                                  robot, model sha256, generator, ABI version,
//                                                 library file name and sha256
//
// An entry is used only when its manifest, its library's sha256 and the library's kernel table
// (ABI version, robot, generator version, model sha256, sizes) all agree with the model and
// this build; anything else is discarded and rebuilt once, never trusted.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "kernels.hpp"
#include "model.hpp"

namespace dhgen {

/// The cache root: $DHGEN_CACHE if set, else ~/.cache/dhgen (made absolute).
std::filesystem::path kernel_cache_root();

/// Where `model`'s entry lives under kernel_cache_root() (it may not exist yet).
std::filesystem::path kernel_cache_entry(const Model& model);

/// The generated kernels of `model`, loaded from its cache entry, which is generated and
/// compiled first when it is missing, stale or corrupt. `params` in Model::parameters order;
/// empty means the model file's values.
///
/// The compiler is $CXX if set (one program: a name on PATH or a path, no arguments), else the
/// first of c++, g++, clang++ on PATH; it runs without a shell, on files in the entry's build
/// directory. Throws std::runtime_error when no compiler is found ("no C++ compiler found:
/// install g++ or set CXX"), when it fails (with the tail of its log), or when the library
/// it built does not load or does not match the model.
std::unique_ptr<Kernels> cached_kernels(const Model& model, std::vector<double> params = {});

}  // namespace dhgen
