// The flags the kernel cache compiles a model's generated sources with (kernel_cache.cpp),
// beside the include folders and file names. They decide what a library compiled on demand
// holds, so the generator's build id hashes this file (CMakeLists.txt, version.hpp): change a
// flag here and every cache entry is rebuilt.
#pragma once

namespace dhgen {

/// -Bsymbolic: the library's references to its own kernels bind inside it, even when the
/// loading program exports functions of the same name (a bundled robot of that name).
inline constexpr const char* kKernelCompileFlags[] = {"-std=c++17", "-O2", "-fPIC", "-shared",
                                                      "-Wl,-Bsymbolic"};

}  // namespace dhgen
