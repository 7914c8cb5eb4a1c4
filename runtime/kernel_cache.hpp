// Generated kernels for any model file (DESIGN.md, The command line): the generator's output,
// compiled with the system compiler into a shared library, loaded with dlopen and cached on
// disk, keyed by the model's sha256, the generator version and the sha256 of the generated
// sources. The version alone cannot tell generators apart (it stays the same while the output
// changes from commit to commit), so every call generates the model's sources (0.02-0.5 s) and
// an entry built from any other output is never used.
//
// Cache layout, one directory per entry, built in a temporary directory and renamed into place
// so that no process ever sees half an entry:
//
//   <root>/<robot>-<model sha16>-<generator version>-<source sha16>/
//       <robot>.hpp, <robot>.cpp                  the sources compiled
//       source_id.cpp                             compiled with them: defines
//                                                 dhgen_<robot>_source_sha256, the source sha256
//       <robot>-<library sha16>.so
//       compile.log                               the compiler's stdout and stderr
//       manifest                                  robot, model sha256, generator, source sha256,
//                                                 ABI version, library file name and sha256
//
// where <x sha16> is the first 16 hex digits of a sha256: of the model file, of the generated
// sources (<robot>.hpp, a NUL byte, <robot>.cpp, as generate() emits them for this model) and
// of the library.
//
// An entry is used only when its manifest, its library's sha256, the library's kernel table
// (ABI version, robot, generator version, model sha256, sizes) and the source sha256 the
// library records all agree with the model, this build and the sources this build generates
// for the model; anything else is discarded and rebuilt once, never trusted.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "kernels.hpp"
#include "model.hpp"

namespace dhgen {

/// The cache root: $DHGEN_CACHE if set, else ~/.cache/dhgen (made absolute).
std::filesystem::path kernel_cache_root();

/// Where `model`'s entry lives under kernel_cache_root() (it may not exist yet). Generates the
/// model's sources to find out.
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
