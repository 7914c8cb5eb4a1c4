#include "system/data_dir.hpp"

#include <dlfcn.h>
#include <link.h>

namespace dhgen {

namespace fs = std::filesystem;

namespace {

/// The file of the program or shared library that holds this code, empty if unknown.
fs::path own_file() {
  Dl_info info;
  link_map* map = nullptr;
  if (!::dladdr1(reinterpret_cast<void*>(&own_file), &info, reinterpret_cast<void**>(&map),
                 RTLD_DL_LINKMAP) ||
      !map)
    return {};
  // The main program's link map has an empty name; its file is /proc/self/exe.
  const fs::path file = map->l_name[0] ? fs::path(map->l_name) : fs::path("/proc/self/exe");
  std::error_code ec;
  const fs::path resolved = fs::canonical(file, ec);
  return ec ? fs::path() : resolved;
}

}  // namespace

fs::path data_dir() {
  static const fs::path dir = [] {
    // <prefix>/bin/dhgen, <prefix>/lib/<libdir>, <prefix>/lib/python3/dist-packages/dhgen.so
    fs::path folder = own_file().parent_path();
    for (int up = 0; up < 4 && !folder.empty(); ++up, folder = folder.parent_path()) {
      const fs::path installed = folder / "share" / "dhgen";
      std::error_code ec;
      if (fs::is_directory(installed / "robots", ec)) return installed;
      if (folder == folder.root_path()) break;
    }
    // A program that links the installed runtime library from elsewhere: the configured
    // prefix, or the source tree for the build tree's own programs.
    std::error_code ec;
    if (fs::is_directory(fs::path(DHGEN_SOURCE_DIR) / "robots", ec))
      return fs::path(DHGEN_SOURCE_DIR);
    return fs::path(DHGEN_INSTALL_DATADIR);
  }();
  return dir;
}

}  // namespace dhgen
