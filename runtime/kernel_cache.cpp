#include "kernel_cache.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "emit.hpp"
#include "generated_backend.hpp"
#include "kernel_abi.h"
#include "process.hpp"
#include "sha256.hpp"
#include "version.hpp"


namespace dhgen {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kKeyDigits = 16;  // hex digits of a sha256 in entry and library names
constexpr const char* kManifest = "manifest";
constexpr const char* kLog = "compile.log";
constexpr const char* kSourceId = "source_id.cpp";
constexpr int kLogTailLines = 20;

std::optional<std::string> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return text.str();
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

/// What an entry claims to hold; every field must match before its library is opened.
struct Manifest {
  std::string robot, model_sha256, generator, source_sha256, abi_version, library,
      library_sha256;
};

std::string to_text(const Manifest& m) {
  return "robot " + m.robot + "\nmodel_sha256 " + m.model_sha256 + "\ngenerator " + m.generator +
         "\nsource_sha256 " + m.source_sha256 + "\nabi_version " + m.abi_version +
         "\nlibrary " + m.library + "\nlibrary_sha256 " + m.library_sha256 + "\n";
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
                         : key == "source_sha256"  ? &m.source_sha256
                         : key == "abi_version"    ? &m.abi_version
                         : key == "library"        ? &m.library
                         : key == "library_sha256" ? &m.library_sha256
                                                   : nullptr;
    if (!field || !field->empty() || value.empty()) return std::nullopt;
    *field = value;
  }
  for (const std::string* f : {&m.robot, &m.model_sha256, &m.generator, &m.source_sha256,
                               &m.abi_version, &m.library, &m.library_sha256})
    if (f->empty()) return std::nullopt;
  return m;
}

std::string library_name(const std::string& robot, const std::string& library_sha256) {
  return robot + "-" + library_sha256.substr(0, kKeyDigits) + ".so";
}

/// The sha256 of the generated sources: <robot>.hpp, a NUL byte, <robot>.cpp. Generated text
/// holds no NUL, so the boundary is unambiguous.
std::string source_sha256(const Generated& generated) {
  return sha256_hex(generated.header + '\0' + generated.source);
}

/// The symbol through which a library records the source_sha256 of the sources it was built
/// from (compiled in from source_id.cpp, beside the kernels).
std::string source_id_symbol(const Model& model) {
  return "dhgen_" + model.name + "_source_sha256";
}

/// The entry of `model` whose generated sources have sha256 `source_hash`.
fs::path entry_path(const Model& model, const std::string& source_hash) {
  return kernel_cache_root() /
         (model.name + "-" + model.sha256.substr(0, kKeyDigits) + "-" + generator_version() +
          "-" + source_hash.substr(0, kKeyDigits));
}

/// The manifest an entry of `model`, built from generated sources with hash `source_hash` into
/// a library with hash `library_sha256`, has.
Manifest expected_manifest(const Model& model, const std::string& source_hash,
                           const std::string& library_sha256) {
  return {model.name,
          model.sha256,
          generator_version(),
          source_hash,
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
      throw std::runtime_error("CXX='" + name + "': expected one program (a name on PATH or a "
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

/// The directory holding Eigen/Core, which every generated header includes.
fs::path eigen_include_dir() {
  for (const char* dir : {"/usr/include/eigen3", "/usr/local/include/eigen3"})
    if (fs::is_regular_file(fs::path(dir) / "Eigen" / "Core")) return dir;
  throw std::runtime_error("the Eigen headers were not found (looked for Eigen/Core in "
                           "/usr/include/eigen3 and /usr/local/include/eigen3): install "
                           "libeigen3-dev");
}

/// The last `lines` lines of the compiler's log at `path`, introduced for an error message.
std::string log_tail(const fs::path& path, int lines) {
  const std::string text = read_file(path).value_or("");
  if (text.empty()) return "the compiler printed nothing";
  std::size_t start = text.size() - (text.back() == '\n' ? 1 : 0);
  for (int n = 0; start > 0; --start)
    if (text[start - 1] == '\n' && ++n == lines) break;
  return "the compiler's last lines:\n" + text.substr(start);
}

/// A fresh, empty directory `<root>/<prefix>XXXXXX`, on the same file system as the entries so
/// that renaming it is atomic.
fs::path make_temp_dir(const fs::path& root, const std::string& prefix) {
  std::string name = (root / (prefix + "XXXXXX")).string();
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

/// Takes `entry` out of use: renamed first (atomic, so no process sees it half removed), then
/// removed. Losing a race with another process discarding it too is harmless.
void discard(const fs::path& entry) {
  RemoveOnExit trash{make_temp_dir(entry.parent_path(), ".trash-")};
  std::error_code ec;
  fs::rename(entry, trash.dir, ec);  // onto an empty directory: replaces it
  if (ec && fs::exists(entry) && !fs::is_directory(entry)) fs::remove(entry, ec);  // not an entry
}

/// A loaded library's kernel table; `handle` keeps the library open.
struct Loaded {
  std::shared_ptr<void> handle;
  const dhgen_kernel_table* table;
};

/// The kernels of `entry` if every check passes; otherwise nullopt, with the first failed check
/// in `why`.
std::optional<Loaded> load_entry(const fs::path& entry, const Model& model,
                                 const std::string& source_hash, std::string& why) {
  const std::optional<std::string> text = read_file(entry / kManifest);
  const std::optional<Manifest> m = text ? parse_manifest(*text) : std::nullopt;
  if (!m) {
    why = "its manifest is missing or unreadable";
    return std::nullopt;
  }
  // Compared as text, field by field; this also pins the library's file name inside the entry.
  if (to_text(*m) != to_text(expected_manifest(model, source_hash, m->library_sha256))) {
    why = "its manifest does not match the model, this generator, the sources it generates "
          "now or this kernel ABI";
    return std::nullopt;
  }
  const fs::path library = entry / m->library;
  const std::optional<std::string> bytes = read_file(library);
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
  const std::string id_symbol = source_id_symbol(model);
  const auto* id = static_cast<const char*>(::dlsym(raw, id_symbol.c_str()));
  if (!id || id != source_hash) {
    why = library.string() + " was built from generated sources with sha256 " +
          (id ? std::string(id) : "(unrecorded: no symbol " + id_symbol + ")") +
          ", not from this generator's output for " + model.name + " (sha256 " + source_hash +
          ")";
    return std::nullopt;
  }
  return Loaded{std::move(handle), table};
}

/// Compiles `generated`, `model`'s kernels with sha256 `source_hash`, into a fresh directory,
/// then renames it to `entry`. If another process renamed its own build there first, theirs is
/// kept.
void build_entry(const Model& model, const Generated& generated, const std::string& source_hash,
                 const fs::path& entry) {
  const fs::path compiler = find_compiler();
  const fs::path eigen = eigen_include_dir();

  fs::create_directories(entry.parent_path());
  const RemoveOnExit build{make_temp_dir(entry.parent_path(), ".build-" + model.name + "-")};
  const fs::path source = build.dir / (model.name + ".cpp");
  const fs::path object = build.dir / (model.name + ".so");
  write_file(build.dir / (model.name + ".hpp"), generated.header);
  write_file(source, generated.source);
  const fs::path source_id = build.dir / kSourceId;
  write_file(source_id,
             "// The sha256 of the generated sources compiled with this file "
             "(runtime/kernel_cache.hpp).\n"
             "extern \"C\" __attribute__((visibility(\"default\"))) const char " +
                 source_id_symbol(model) + "[] = \"" + source_hash + "\";\n");
  // -Bsymbolic: the library's references to its own kernels bind inside it, even when the
  // loading program exports functions of the same name (a bundled robot of that name).
  const std::vector<std::string> argv = {compiler.string(), "-std=c++17", "-O2", "-fPIC",
                                         "-shared", "-Wl,-Bsymbolic", "-I" + build.dir.string(),
                                         "-I" + eigen.string(), "-o", object.string(),
                                         source.string(), source_id.string()};
  ProcessOptions run_options;
  run_options.log = build.dir / kLog;
  const ProcessResult result = run_process(argv, run_options);
  if (!result.ok() || !fs::is_regular_file(object))
    throw std::runtime_error("compiling the kernels of '" + model.name + "' with " +
                             compiler.string() + " failed (" + result.describe(run_options) +
                             "); " + log_tail(build.dir / kLog, kLogTailLines));

  const std::optional<std::string> bytes = read_file(object);
  if (!bytes) throw std::runtime_error("cannot read " + object.string());
  const Manifest manifest = expected_manifest(model, source_hash, sha256_hex(*bytes));
  fs::rename(object, build.dir / manifest.library);
  write_file(build.dir / kManifest, to_text(manifest));

  std::error_code ec;
  fs::rename(build.dir, entry, ec);
  if (ec && !fs::is_directory(entry))
    throw std::runtime_error("cannot move " + build.dir.string() + " to " + entry.string() + ": " +
                             ec.message());
}

}  // namespace

fs::path kernel_cache_root() {
  if (const char* dir = std::getenv("DHGEN_CACHE"); dir && *dir) return fs::absolute(dir);
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::absolute(fs::path(home) / ".cache" / "dhgen");
  throw std::runtime_error("no kernel cache directory: set DHGEN_CACHE or HOME");
}

fs::path kernel_cache_entry(const Model& model) {
  return entry_path(model, source_sha256(generate(model)));
}

std::unique_ptr<Kernels> cached_kernels(const Model& model, std::vector<double> params) {
  // The generator's output, not its version number, says whether an entry is current: the
  // version stays the same from commit to commit while the output changes.
  const Generated generated = generate(model);
  const std::string source_hash = source_sha256(generated);
  const fs::path entry = entry_path(model, source_hash);
  std::string why;
  std::optional<Loaded> loaded;
  if (fs::exists(entry) && !(loaded = load_entry(entry, model, source_hash, why))) discard(entry);
  if (!loaded) {
    build_entry(model, generated, source_hash, entry);
    loaded = load_entry(entry, model, source_hash, why);
  }
  if (!loaded)
    throw std::runtime_error("the kernels compiled for '" + model.name + "' in " +
                             entry.string() + " cannot be used: " + why + "; " +
                             log_tail(entry / kLog, kLogTailLines));
  return std::make_unique<GeneratedKernels>(loaded->table, std::move(params), loaded->handle);
}

}  // namespace dhgen
