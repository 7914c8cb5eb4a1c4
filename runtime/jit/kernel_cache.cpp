#include "jit/kernel_cache.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "files.hpp"
#include "jit/compile_flags.hpp"
#include "kernel_abi.h"
#include "kernel_sources.hpp"
#include "kernels/generated_backend.hpp"
#include "sha256.hpp"
#include "system/process.hpp"
#include "version.hpp"

namespace dhgen {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kKeyDigits = 16;  // hex digits of a sha256 in entry and library names
constexpr const char* kManifest = "manifest";
constexpr const char* kLog = "compile.log";
constexpr const char* kBuildId = "build_id.cpp";
constexpr int kLogTailLines = 20;
constexpr std::size_t kLogTailBytes = 4096;     // of the compiler's log, at most, in a message
constexpr double kDefaultCompileTimeout = 300;  // s
constexpr double kMinStaleAge = 3600;           // s: a build folder younger than this is kept

std::optional<std::string> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return text.str();
}

/// `path` quoted for a shell command in a message.
std::string shell_quoted(const fs::path& path) {
  std::string out = "'";
  for (char c : path.string()) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// Throws unless `st`, the status of `path` in the cache, is owned by this user and writable
/// by nobody else (as OpenSSH's StrictModes requires of ~/.ssh): whoever can write there can
/// make dhgen load their library, whose constructors run on loading.
void require_private(const fs::path& path, const struct stat& st) {
  const uid_t me = ::geteuid();
  const std::string risk = "; whoever can write the kernel cache can make dhgen run their code";
  if ((st.st_mode & (S_IWGRP | S_IWOTH)) && (st.st_mode & S_ISVTX))
    throw std::runtime_error(fmt::format(
        "refusing the kernel cache: {} is a shared folder (mode {:04o}, like /tmp){}. Do not "
        "change its mode: set DHGEN_CACHE to a private folder of your own, e.g. mkdir -m 700 "
        "~/.cache/dhgen",
        path.string(), st.st_mode & 07777, risk));
  if (st.st_uid != me)
    throw std::runtime_error("refusing the kernel cache: " + path.string() + " is owned by uid " +
                             std::to_string(st.st_uid) + ", not by you (uid " + std::to_string(me) +
                             ")" + risk + ". Remove it (rm -r " + shell_quoted(path) +
                             "), take it over (sudo chown -R " + std::to_string(me) + " " +
                             shell_quoted(path) +
                             ") or set DHGEN_CACHE to a directory of your own");
  if (st.st_mode & (S_IWGRP | S_IWOTH))
    throw std::runtime_error(fmt::format(
        "refusing the kernel cache: {} is writable by group or others (mode {:04o}){}. Run: "
        "chmod go-w {}, or set DHGEN_CACHE to a directory of your own",
        path.string(), st.st_mode & 07777, risk, shell_quoted(path)));
}

/// The contents of `path`, a file inside a cache entry, read without following a symlink;
/// nullopt when it is missing, not a regular file or unreadable. Throws (require_private) when
/// someone else could have written it.
std::optional<std::string> read_private(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct stat st;
  std::optional<std::string> text;
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
    try {
      require_private(path, st);
    } catch (...) {
      ::close(fd);
      throw;
    }
    text.emplace();
    char buffer[65536];
    for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) != 0;) {
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        text.reset();
        break;
      }
      text->append(buffer, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  return text;
}

/// What an entry claims to hold; every field must match before its library is opened.
struct Manifest {
  std::string robot, model_sha256, generator, build_id, abi_version, library, library_sha256;
};

std::string to_text(const Manifest& m) {
  return "robot " + m.robot + "\nmodel_sha256 " + m.model_sha256 + "\ngenerator " + m.generator +
         "\nbuild_id " + m.build_id + "\nabi_version " + m.abi_version + "\nlibrary " + m.library +
         "\nlibrary_sha256 " + m.library_sha256 + "\n";
}

/// The manifest of `text`, or nullopt when any line is unknown or any field is missing.
std::optional<Manifest> parse_manifest(const std::string& text) {
  Manifest m;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const std::size_t space = line.find(' ');
    if (space == std::string::npos) return std::nullopt;
    const std::string key = line.substr(0, space), value = line.substr(space + 1);
    std::string* field = key == "robot"            ? &m.robot
                         : key == "model_sha256"   ? &m.model_sha256
                         : key == "generator"      ? &m.generator
                         : key == "build_id"       ? &m.build_id
                         : key == "abi_version"    ? &m.abi_version
                         : key == "library"        ? &m.library
                         : key == "library_sha256" ? &m.library_sha256
                                                   : nullptr;
    if (!field || !field->empty() || value.empty()) return std::nullopt;
    *field = value;
  }
  for (const std::string* f : {&m.robot, &m.model_sha256, &m.generator, &m.build_id, &m.abi_version,
                               &m.library, &m.library_sha256})
    if (f->empty()) return std::nullopt;
  return m;
}

std::string library_name(const std::string& robot, const std::string& library_sha256) {
  return robot + "-" + library_sha256.substr(0, kKeyDigits) + ".so";
}

/// The symbol through which a library records the build id of the generator that emitted its
/// sources (compiled in from build_id.cpp, beside the kernels).
std::string build_id_symbol(const Model& model) { return "dhgen_" + model.name + "_build_id"; }

fs::path entry_path(const fs::path& root, const Model& model) {
  return root / (model.name + "-" + model.sha256.substr(0, kKeyDigits) + "-" + generator_version() +
                 "-" + std::string(generator_build_id()).substr(0, kKeyDigits));
}

/// The manifest an entry of `model` built by this generator into a library with hash
/// `library_sha256` has.
Manifest expected_manifest(const Model& model, const std::string& library_sha256) {
  return {model.name,
          model.sha256,
          generator_version(),
          generator_build_id(),
          std::to_string(DHGEN_KERNEL_ABI_VERSION),
          library_name(model.name, library_sha256),
          library_sha256};
}

/// $CXX (validated as one program: it is run without a shell, so it cannot carry flags),
/// else the first of c++, g++, clang++ on PATH.
fs::path find_compiler() {
  const char* cxx = std::getenv("CXX");
  if (cxx && *cxx) {
    const std::string name = cxx;
    if (name.find_first_of(" \t\n") != std::string::npos || name[0] == '-')
      throw std::runtime_error("CXX='" + name +
                               "': expected one program (a name on PATH or a "
                               "path), without arguments");
    if (auto found = find_on_path(name)) return *found;
    throw std::runtime_error("no C++ compiler found: install g++ or set CXX (CXX='" + name +
                             "' is not an executable program)");
  }
  for (const char* name : {"c++", "g++", "clang++"})
    if (auto found = find_on_path(name)) return *found;
  throw std::runtime_error(
      "no C++ compiler found: install g++ or set CXX (none of c++, g++, clang++ is on PATH)");
}

/// The compiler's time limit in seconds: $DHGEN_COMPILE_TIMEOUT if set, else 300.
double compile_timeout() {
  const char* text = std::getenv("DHGEN_COMPILE_TIMEOUT");
  if (!text || !*text) return kDefaultCompileTimeout;
  char* end = nullptr;
  errno = 0;
  const double seconds = std::strtod(text, &end);
  if (*end != '\0' || errno != 0 || !std::isfinite(seconds) || seconds <= 0)
    throw std::runtime_error("DHGEN_COMPILE_TIMEOUT='" + std::string(text) +
                             "': expected the compiler's time limit in seconds, a positive "
                             "number");
  return seconds;
}

/// The directory holding Eigen/Core, which every generated header includes.
fs::path eigen_include_dir() {
  for (const char* dir : {"/usr/include/eigen3", "/usr/local/include/eigen3"})
    if (fs::is_regular_file(fs::path(dir) / "Eigen" / "Core")) return dir;
  throw std::runtime_error(
      "the Eigen headers were not found (looked for Eigen/Core in "
      "/usr/include/eigen3 and /usr/local/include/eigen3): install "
      "libeigen3-dev");
}

/// The end of the compiler's log at `path` for an error message: its last kLogTailLines lines,
/// within its last kLogTailBytes bytes however long the lines are.
std::string log_tail(const fs::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : 0;
  if (size <= 0) return "the compiler printed nothing";
  const std::streamoff from = std::max<std::streamoff>(0, size - std::streamoff(kLogTailBytes));
  std::string text(static_cast<std::size_t>(size - from), '\0');
  in.seekg(from);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  std::size_t start = text.size() - (!text.empty() && text.back() == '\n' ? 1 : 0);
  for (int n = 0; start > 0; --start)
    if (text[start - 1] == '\n' && ++n == kLogTailLines) break;
  const bool cut = from + static_cast<std::streamoff>(start) > 0;
  return "the compiler's last lines" +
         (cut ? " (the end of a " + std::to_string(size) + "-byte log)" : std::string()) + ":\n" +
         (start == 0 && from > 0 ? "..." : "") + text.substr(start);
}

/// A fresh, empty directory `<root>/<prefix><pid>-XXXXXX` (mode 0700), on the same file system
/// as the entries so that renaming it is atomic; the process id tells remove_stale whether its
/// creator still runs.
fs::path make_temp_dir(const fs::path& root, const std::string& prefix) {
  std::string name = (root / (prefix + std::to_string(::getpid()) + "-XXXXXX")).string();
  if (!::mkdtemp(name.data()))
    throw std::runtime_error("cannot create a directory in " + root.string() + ": " +
                             std::strerror(errno));
  return name;
}

/// Removes a directory when it goes out of scope, unless it was renamed away.
struct RemoveOnExit {
  fs::path dir;
  ~RemoveOnExit() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

/// Throws unless the existing cache root is a directory of this user's that nobody else can
/// write (require_private).
void check_root(const fs::path& root) {
  struct stat st;
  if (::stat(root.c_str(), &st) != 0)
    throw std::runtime_error("cannot use the kernel cache " + root.string() + ": " +
                             std::strerror(errno));
  if (!S_ISDIR(st.st_mode))
    throw std::runtime_error("the kernel cache " + root.string() +
                             " is not a directory: remove it or set DHGEN_CACHE");
  require_private(root, st);
}

/// Creates the cache root (mode 0700) if it does not exist yet, and checks it.
void make_root(const fs::path& root) {
  std::error_code ec;
  fs::create_directories(root.parent_path(), ec);
  if (::mkdir(root.c_str(), 0700) != 0 && errno != EEXIST)
    throw std::runtime_error("cannot create the kernel cache " + root.string() + ": " +
                             std::strerror(errno));
  check_root(root);
}

/// Removes the build and trash directories of killed processes from `root`: those whose
/// process (the id after the prefix, make_temp_dir) is gone, and those of older names or of a
/// process id now reused that were not modified for twice the compiler's time limit (an hour
/// at least), which no running build can still be using.
void remove_stale(const fs::path& root, double timeout) {
  const auto age = std::chrono::duration<double>(std::max(kMinStaleAge, 2 * timeout));
  const auto limit = fs::file_time_type::clock::now() -
                     std::chrono::duration_cast<fs::file_time_type::duration>(age);
  std::error_code ec;
  for (const auto& file : fs::directory_iterator(root, ec)) {
    const std::string name = file.path().filename().string();
    if (name.rfind(".build-", 0) != 0 && name.rfind(".trash-", 0) != 0) continue;
    if (fs::is_directory(fs::symlink_status(file.path(), ec)) &&
        (left_by_dead_process(name, name.substr(0, 7)) ||
         fs::last_write_time(file.path(), ec) < limit))
      fs::remove_all(file.path(), ec);
  }
}

/// Takes `entry` out of use: renamed first (atomic, so no process sees it half removed), then
/// removed. Losing a race with another process discarding it too is harmless.
void discard(const fs::path& entry) {
  RemoveOnExit trash{make_temp_dir(entry.parent_path(), ".trash-")};
  std::error_code ec;
  fs::rename(entry, trash.dir, ec);  // onto an empty directory: replaces it
}

/// A loaded library's kernel table; `handle` keeps the library open.
struct Loaded {
  std::shared_ptr<void> handle;
  const dhgen_kernel_table* table;
};

/// The kernels of `entry`, a directory that require_private accepted, if every check passes;
/// otherwise nullopt, with the first failed check in `why`.
std::optional<Loaded> load_entry(const fs::path& entry, const Model& model, std::string& why) {
  const std::optional<std::string> text = read_private(entry / kManifest);
  const std::optional<Manifest> m = text ? parse_manifest(*text) : std::nullopt;
  if (!m) {
    why = "its manifest is missing or unreadable";
    return std::nullopt;
  }
  // Compared as text, field by field; this also pins the library's file name inside the entry.
  if (to_text(*m) != to_text(expected_manifest(model, m->library_sha256))) {
    why = "its manifest does not match the model, this build of the generator or this kernel ABI";
    return std::nullopt;
  }
  const fs::path library = entry / m->library;
  const std::optional<std::string> bytes = read_private(library);
  if (!bytes || sha256_hex(*bytes) != m->library_sha256) {
    why = library.string() + " is missing or differs from the library its manifest records";
    return std::nullopt;
  }
  void* raw = ::dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!raw) {
    why = "dlopen failed: " + std::string(::dlerror());
    return std::nullopt;
  }
  std::shared_ptr<void> handle(raw, [](void* h) { ::dlclose(h); });
  const std::string symbol = "dhgen_" + model.name + "_kernels";
  auto* entry_point = reinterpret_cast<dhgen_table_fn>(::dlsym(raw, symbol.c_str()));
  const dhgen_kernel_table* table = entry_point ? entry_point() : nullptr;
  if (!table) {
    why = library.string() + " has no kernel table " + symbol;
    return std::nullopt;
  }
  if (table->abi_version != DHGEN_KERNEL_ABI_VERSION) {
    why = library.string() + " has kernel ABI version " + std::to_string(table->abi_version) +
          ", expected " + std::to_string(DHGEN_KERNEL_ABI_VERSION);
    return std::nullopt;
  }
  if (model.name != table->robot || model.sha256 != table->model_sha256 ||
      std::string(generator_version()) != table->generator || table->dof != model.dof() ||
      table->param_count != static_cast<int>(model.parameters.size())) {
    why = library.string() + " holds the kernels of " + table->robot + " (sha256 " +
          table->model_sha256 + ") by generator " + table->generator + ", not of " + model.name +
          " (sha256 " + model.sha256 + ") by generator " + generator_version();
    return std::nullopt;
  }
  const std::string id_symbol = build_id_symbol(model);
  const auto* id = static_cast<const char*>(::dlsym(raw, id_symbol.c_str()));
  if (!id || id != std::string(generator_build_id())) {
    why = library.string() + " was built from the sources of generator build " +
          (id ? std::string(id) : "(unrecorded: no symbol " + id_symbol + ")") +
          ", not of this build (" + generator_build_id() + ")";
    return std::nullopt;
  }
  return Loaded{std::move(handle), table};
}

/// Whether `entry` is a directory to look into. Anything else there (a symlink, dangling or
/// not) is removed without being followed. Throws when someone else could have written it
/// (require_private).
bool is_entry_directory(const fs::path& entry) {
  struct stat st;
  if (::lstat(entry.c_str(), &st) != 0) return false;
  if (!S_ISDIR(st.st_mode)) {
    std::error_code ec;
    fs::remove(entry, ec);  // the symlink itself, never its target
    return false;
  }
  require_private(entry, st);
  return true;
}

/// Generates and compiles `model`'s kernels into a fresh directory under `root`, then renames
/// it to `entry`. If another process renamed its own build there first, theirs is kept.
void build_entry(const Model& model, const fs::path& root, const fs::path& entry) {
  const fs::path compiler = find_compiler();
  const double timeout = compile_timeout();
  const fs::path eigen = eigen_include_dir();
  make_root(root);
  remove_stale(root, timeout);

  const KernelSources generated = kernel_sources(model);
  const RemoveOnExit build{make_temp_dir(root, ".build-")};
  const fs::path source = build.dir / (model.name + ".cpp");
  const fs::path object = build.dir / (model.name + ".so");
  const fs::path build_id = build.dir / kBuildId;
  write_files({{build.dir / (model.name + ".hpp"), generated.header},
               {source, generated.source},
               {build_id,
                "// The build of the generator that emitted the sources compiled with "
                "this file (runtime/jit/kernel_cache.hpp).\n"
                "extern \"C\" __attribute__((visibility(\"default\"))) const char " +
                    build_id_symbol(model) + "[] = \"" + generator_build_id() + "\";\n"}});
  std::vector<std::string> argv = {compiler.string()};
  argv.insert(argv.end(), std::begin(kKernelCompileFlags), std::end(kKernelCompileFlags));
  argv.insert(argv.end(), {"-I" + build.dir.string(), "-I" + eigen.string(), "-o", object.string(),
                           source.string(), build_id.string()});
  ProcessOptions run_options;
  run_options.log = build.dir / kLog;
  run_options.timeout_seconds = timeout;
  const ProcessResult result = run_process(argv, run_options);
  if (!result.ok() || !fs::is_regular_file(fs::symlink_status(object)))
    throw std::runtime_error(
        "compiling the kernels of '" + model.name + "' with " + compiler.string() + " failed (" +
        result.describe(run_options) +
        (result.timed_out ? "; set DHGEN_COMPILE_TIMEOUT to allow longer" : "") + "); " +
        log_tail(build.dir / kLog));

  const std::optional<std::string> bytes = read_file(object);
  if (!bytes) throw std::runtime_error("cannot read " + object.string());
  const Manifest manifest = expected_manifest(model, sha256_hex(*bytes));
  // The compiler creates the library as the umask says; only its owner may change it.
  fs::permissions(object, fs::perms::group_write | fs::perms::others_write,
                  fs::perm_options::remove);
  fs::rename(object, build.dir / manifest.library);
  write_file(build.dir / kManifest, to_text(manifest));

  std::error_code ec;
  fs::rename(build.dir, entry, ec);
  if (ec && !fs::is_directory(fs::symlink_status(entry)))
    throw std::runtime_error("cannot move " + build.dir.string() + " to " + entry.string() + ": " +
                             ec.message());
}

}  // namespace

fs::path kernel_cache_root() {
  if (const char* dir = std::getenv("DHGEN_CACHE"); dir && *dir) {
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(fs::absolute(dir), ec);
    if (!ec && real.relative_path().empty())  // the cache removes and replaces files in it
      throw std::runtime_error("refusing the kernel cache DHGEN_CACHE='" + std::string(dir) +
                               "': it is the file system's root; set DHGEN_CACHE to a private "
                               "folder of your own, e.g. mkdir -m 700 ~/.cache/dhgen");
    return fs::absolute(dir);
  }
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::absolute(fs::path(home) / ".cache" / "dhgen");
  throw std::runtime_error("no kernel cache directory: set DHGEN_CACHE or HOME");
}

fs::path kernel_cache_entry(const Model& model) { return entry_path(kernel_cache_root(), model); }

std::unique_ptr<Kernels> cached_kernels(const Model& model, std::vector<double> params) {
  const fs::path root = kernel_cache_root();
  const fs::path entry = entry_path(root, model);
  std::error_code ec;
  std::optional<Loaded> loaded;
  std::string why = "it is not there after being built";
  if (fs::exists(root, ec)) {
    check_root(root);
    if (is_entry_directory(entry) && !(loaded = load_entry(entry, model, why))) discard(entry);
  }
  if (!loaded) {
    std::cerr << "compiling kernels for " << model.name << " (first use)...\n";
    // The sources in the entry are generated with the file's parameter values as defaults;
    // the values in use are passed at run time.
    Model file_model = model;
    for (Parameter& p : file_model.parameters) p.value = p.file_value;
    build_entry(file_model, root, entry);
    if (is_entry_directory(entry)) loaded = load_entry(entry, model, why);
  }
  if (!loaded)
    throw std::runtime_error("the kernels compiled for '" + model.name + "' in " + entry.string() +
                             " cannot be used: " + why + "; " + log_tail(entry / kLog));
  return std::make_unique<GeneratedKernels>(loaded->table, std::move(params), loaded->handle);
}

}  // namespace dhgen
