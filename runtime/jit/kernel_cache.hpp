// Generated kernels for any model file: the generator's output, compiled with the system
// compiler into a shared library, loaded with dlopen and cached on disk, keyed by the model's
// sha256, the generator version and the generator's build id (version.hpp: the sha256 of the
// generator's sources and templates, computed when dhgen is built). A cache hit therefore generates
// nothing; an entry built by any other build of the generator is never used.
//
// Cache layout, one directory per entry, built in a temporary directory and renamed into place
// so that no process ever sees half an entry:
//
//   <root>/<robot>-<model sha16>-<generator version>-<build id16>/
//       <robot>.hpp, <robot>.cpp                  the sources compiled
//       build_id.cpp                              compiled with them: defines
//                                                 dhgen_<robot>_build_id, the generator build id
//       <robot>-<library sha16>.so
//       compile.log                               the compiler's stdout and stderr
//       manifest                                  robot, model sha256, generator version, build
//                                                 id, ABI version, library file name and sha256
//
// where <x sha16> is the first 16 hex digits of a sha256 (of the model file, of the library)
// or of the build id.
//
// Whoever can write the cache can make dhgen load their code, so, as OpenSSH's StrictModes
// does, the root, the entry and the files read from it must be owned by the current user and
// not writable by group or others, or dhgen refuses them with a message saying how to fix it;
// the root is created with mode 0700. An entry that is not a directory (a symlink, dangling or
// not) is removed, never followed, and rebuilt. An entry is used only when its manifest, its
// library's sha256, the library's kernel table (ABI version, robot, generator version, model
// sha256, sizes) and the build id the library records all agree with the model and this
// build; anything else is discarded and rebuilt once, never trusted. Build and trash folders
// left by a killed process are removed once they are older than twice the compile time limit
// (an hour at least).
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
/// compiled first when it is missing, stale or corrupt; before compiling it writes one line on
/// stderr ("compiling kernels for ur5 (first use)..."), a cache hit writes nothing. `params` in
/// Model::parameters order; empty means the model file's values.
///
/// The compiler is $CXX if set (one program: a name on PATH or a path, no arguments), else the
/// first of c++, g++, clang++ on PATH; it runs without a shell, on files in the entry's build
/// directory, and is killed with everything it started after $DHGEN_COMPILE_TIMEOUT seconds
/// (default 300). Throws std::runtime_error when no compiler is found ("no C++ compiler found:
/// install g++ or set CXX"), when it fails or times out (with the end of its log, at most
/// 20 lines and 4 KiB), when the cache is not private to this user ("refusing the kernel
/// cache: ..."), or when the library it built does not load or does not match the model.
std::unique_ptr<Kernels> cached_kernels(const Model& model, std::vector<double> params = {});

}  // namespace dhgen
