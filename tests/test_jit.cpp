// Kernels compiled on demand (runtime/kernel_cache.hpp): a model that is not bundled is
// generated, compiled, loaded and cached; the cache is reused; stale or corrupt entries are
// rebuilt, never trusted (including entries built from another generator's output for the same
// model file); a missing compiler gives the documented error.
//
// Compiling takes seconds, so the suite compiles three times: one entry shared by most tests
// (they work on copies of it), one rebuild, and two processes racing to build one entry.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "backends.hpp"
#include "bundled.hpp"
#include "emit.hpp"
#include "kernel_cache.hpp"
#include "numeric_reference.hpp"
#include "sha256.hpp"
#include "support.hpp"
#include "version.hpp"

namespace dhgen {
namespace {

namespace fs = std::filesystem;

constexpr double kTol = 1e-10;
constexpr const char* kMissingCompiler = "no C++ compiler found: install g++ or set CXX";

// An RRP arm with named parameters; no robot of this name is bundled.
constexpr const char* kArm3 = R"(name: arm3
description: RRP test arm for kernels compiled on demand
convention: standard
gravity: [0, 0, -9.81]
task: [x, y, z]
parameters:
  h: 0.4
  l2: 0.3
  m1: 2.0
  m2: 1.5
  m3: 0.8
links:
  - name: base
    joint: revolute
    a: 0
    alpha: pi/2
    d: h
    theta: 0
    mass: m1
    com: [0, -h/2, 0]
    inertia: [0.02, 0.01, 0.02]
  - name: upper
    joint: revolute
    a: l2
    alpha: -pi/2
    d: 0
    theta: pi/2
    mass: m2
    com: [-l2/2, 0, 0]
    inertia: [0.001, m2*l2^2/12, m2*l2^2/12]
  - name: slider
    joint: prismatic
    a: 0
    alpha: 0
    d: 0.1
    theta: 0
    mass: m3
    com: [0, 0, -0.05]
    inertia: [0.003, 0.003, 0.0005]
)";

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// The sha256 by which the cache identifies the generator's output for `model`
/// (runtime/kernel_cache.hpp): of <robot>.hpp, a NUL byte and <robot>.cpp.
std::string source_sha256(const Model& model) {
  const Generated g = generate(model);
  return sha256_hex(g.header + '\0' + g.source);
}

/// The value of manifest field `key`.
std::string manifest_field(const std::string& manifest, const std::string& key) {
  const std::size_t at = manifest.find("\n" + key + " ");
  if (at == std::string::npos) return {};
  const std::size_t start = at + key.size() + 2;
  return manifest.substr(start, manifest.find('\n', start) - start);
}

/// `text` with its only occurrence of `from` replaced by `to`.
std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// The one shared library in a cache entry.
fs::path library_of(const fs::path& entry) {
  for (const auto& file : fs::directory_iterator(entry))
    if (file.path().extension() == ".so") return file.path();
  return {};
}

/// Every kernel of `a` against `b` at random states.
void expect_same_kernels(const Kernels& a, const Kernels& b, int states) {
  ASSERT_EQ(a.dof(), b.dof());
  ASSERT_EQ(a.task_rows(), b.task_rows());
  ASSERT_EQ(a.frame_count(), b.frame_count());
  test::RandomStates rs(99);
  const int n = a.dof();
  for (int s = 0; s < states; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    const Eigen::VectorXd q = rs.vector(n), qd = rs.vector(n, 2.0), qdd = rs.vector(n, 5.0);
    Eigen::VectorXd fa(12 * a.frame_count()), fb(12 * b.frame_count());
    a.frames(q.data(), fa.data());
    b.frames(q.data(), fb.data());
    EXPECT_MATRIX_NEAR(fa, fb, kTol);
    EXPECT_MATRIX_NEAR(a.position(q), b.position(q), kTol);
    EXPECT_MATRIX_NEAR(a.orientation(q), b.orientation(q), kTol);
    EXPECT_MATRIX_NEAR(a.J(q), b.J(q), kTol);
    EXPECT_MATRIX_NEAR(a.Jgeo(q), b.Jgeo(q), kTol);
    EXPECT_MATRIX_NEAR(a.Jdot(q, qd), b.Jdot(q, qd), kTol);
    EXPECT_MATRIX_NEAR(a.M(q), b.M(q), kTol);
    EXPECT_MATRIX_NEAR(a.C(q, qd), b.C(q, qd), kTol);
    EXPECT_MATRIX_NEAR(a.g(q), b.g(q), kTol);
    EXPECT_MATRIX_NEAR(a.tau(q, qd, qdd), b.tau(q, qd, qdd), kTol);
    EXPECT_NEAR(a.T(q, qd), b.T(q, qd), kTol * std::max(1.0, std::abs(b.T(q, qd))));
    EXPECT_NEAR(a.V(q), b.V(q), kTol * std::max(1.0, std::abs(b.V(q))));
    if (::testing::Test::HasFailure()) return;
  }
}

/// Runs `f` expecting a std::runtime_error whose message contains `text`.
template <class F>
void expect_error(F f, const std::string& text) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one saying '" << text << "'";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

/// Names in `dir` other than the entries: build and trash directories left behind.
std::vector<std::string> leftovers(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& file : fs::directory_iterator(dir))
    if (file.path().filename().string()[0] == '.') names.push_back(file.path().filename());
  return names;
}

class Jit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string dir = (fs::temp_directory_path() / "dhgen-test-jit-XXXXXX").string();
    ASSERT_NE(::mkdtemp(dir.data()), nullptr);
    root = dir;
    write(root / "arm3.yaml", kArm3);
    arm3 = load_model((root / "arm3.yaml").string());
  }
  static void TearDownTestSuite() { fs::remove_all(root); }

  // Every test starts from the shared cache and the system compiler.
  void SetUp() override {
    use_cache(root / "cache");
    ::unsetenv("CXX");
  }
  void TearDown() override { ::unsetenv("CXX"); }

  static void use_cache(const fs::path& dir) { ::setenv("DHGEN_CACHE", dir.c_str(), 1); }

  /// A fresh cache holding a copy of the shared cache's (built) arm3 entry; returns the copy.
  static fs::path copy_of_arm3_entry(const std::string& name) {
    make_kernels(arm3, "generated");  // builds the shared entry if no test has yet
    const fs::path entry = kernel_cache_entry(arm3), cache = root / name;
    fs::create_directories(cache);
    fs::copy(entry, cache / entry.filename(), fs::copy_options::recursive);
    use_cache(cache);
    return cache / entry.filename();
  }

  static fs::path root;
  static Model arm3;
};

fs::path Jit::root;
Model Jit::arm3;

TEST_F(Jit, UnbundledModelIsCompiledAndMatchesTheNumericReference) {
  ASSERT_EQ(find_bundled("arm3"), nullptr);
  const auto generated = make_kernels(arm3, "generated");
  EXPECT_EQ(generated->backend(), "generated");
  expect_same_kernels(*generated, NumericReference(arm3), 100);

  // Named parameters reach the loaded kernels.
  const std::vector<double> params = {0.55, 0.2, 3.0, 0.7, 1.9};
  expect_same_kernels(*make_kernels(arm3, "generated", params), NumericReference(arm3, params), 20);

  const fs::path entry = kernel_cache_entry(arm3);
  EXPECT_EQ(entry.parent_path(), root / "cache");
  const std::string source_hash = source_sha256(arm3);
  EXPECT_EQ(entry.filename(), "arm3-" + arm3.sha256.substr(0, 16) + "-" + generator_version() +
                                  "-" + source_hash.substr(0, 16));
  for (const char* file : {"arm3.hpp", "arm3.cpp", "source_id.cpp", "manifest",
                           "compile.log"})
    EXPECT_TRUE(fs::is_regular_file(entry / file)) << file;
  EXPECT_EQ(sha256_hex(read(entry / "arm3.hpp") + '\0' + read(entry / "arm3.cpp")), source_hash);
  EXPECT_EQ(manifest_field(read(entry / "manifest"), "source_sha256"), source_hash);
  EXPECT_FALSE(library_of(entry).empty());
  EXPECT_TRUE(leftovers(root / "cache").empty());
}

TEST_F(Jit, SecondCallReusesTheEntry) {
  make_kernels(arm3, "generated");
  const fs::path entry = kernel_cache_entry(arm3), library = library_of(entry);
  const auto library_time = fs::last_write_time(library);
  const auto manifest_time = fs::last_write_time(entry / "manifest");
  // With no compiler at all, only a cached entry can serve the call.
  ::setenv("CXX", "/nonexistent/c++", 1);
  const auto again = make_kernels(arm3, "generated");
  EXPECT_EQ(library_of(entry), library);
  EXPECT_EQ(fs::last_write_time(library), library_time);
  EXPECT_EQ(fs::last_write_time(entry / "manifest"), manifest_time);
  expect_same_kernels(*again, NumericReference(arm3), 5);
}

TEST_F(Jit, BundledModelIsNotCompiled) {
  use_cache(root / "bundled-cache");
  const auto kernels = make_kernels(load_model(test::robot_path("planar2r")), "generated");
  EXPECT_EQ(kernels->backend(), "generated");
  EXPECT_FALSE(fs::exists(root / "bundled-cache"));
}

TEST_F(Jit, TruncatedLibraryIsRebuilt) {
  const fs::path entry = copy_of_arm3_entry("truncated");
  const fs::path library = library_of(entry);
  const std::string bytes = read(library);
  write(library, bytes.substr(0, bytes.size() / 2));

  expect_same_kernels(*make_kernels(arm3, "generated"), NumericReference(arm3), 20);
  EXPECT_EQ(read(library_of(entry)), bytes);  // rebuilt (the compiler is deterministic)
  EXPECT_TRUE(leftovers(entry.parent_path()).empty());
}

TEST_F(Jit, GarbledManifestIsNotTrusted) {
  const fs::path entry = copy_of_arm3_entry("garbled");
  std::string manifest = read(entry / "manifest");
  manifest[manifest.find("library_sha256 ") + 20] ^= 1;
  write(entry / "manifest", manifest);
  // The entry must be rebuilt, which the missing compiler makes visible.
  ::setenv("CXX", "/nonexistent/c++", 1);
  expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
  EXPECT_FALSE(fs::exists(entry));
  EXPECT_TRUE(leftovers(entry.parent_path()).empty());
}

TEST_F(Jit, UnloadableLibraryIsNotTrusted) {
  // A manifest consistent with its library, which is not a shared object.
  const fs::path entry = copy_of_arm3_entry("unloadable");
  const fs::path library = library_of(entry);
  std::string manifest = read(entry / "manifest");
  const std::string old_hash = manifest.substr(manifest.find("library_sha256 ") + 15, 64);
  const std::string junk = "not an ELF file";
  const std::string new_hash = sha256_hex(junk);
  fs::remove(library);
  write(entry / ("arm3-" + new_hash.substr(0, 16) + ".so"), junk);
  for (const std::string& h : {old_hash.substr(0, 16), old_hash}) {
    const std::size_t at = manifest.find(h);
    manifest.replace(at, h.size(), new_hash.substr(0, h.size()));
  }
  write(entry / "manifest", manifest);
  ::setenv("CXX", "/nonexistent/c++", 1);
  expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
  EXPECT_FALSE(fs::exists(entry));
}

TEST_F(Jit, LibraryOfAnotherModelFileIsNotTrusted) {
  // arm3's entry passed off as that of an edited arm3.yaml: the manifest is made to agree,
  // but the library's kernel table still names the old file's sha256.
  const fs::path entry = copy_of_arm3_entry("stale");
  const Model edited = load_model_text(std::string(kArm3) + "# edited\n", "edited.yaml");
  ASSERT_NE(edited.sha256, arm3.sha256);
  std::string manifest = read(entry / "manifest");
  manifest.replace(manifest.find(arm3.sha256), arm3.sha256.size(), edited.sha256);
  manifest = replace_once(manifest, source_sha256(arm3), source_sha256(edited));
  const fs::path stale = kernel_cache_entry(edited);
  fs::rename(entry, stale);
  write(stale / "manifest", manifest);
  ::setenv("CXX", "/nonexistent/c++", 1);
  expect_error([&] { make_kernels(edited, "generated"); }, kMissingCompiler);
  EXPECT_FALSE(fs::exists(stale));
}

TEST_F(Jit, EntryFromAnotherGeneratorOutputIsNotTrusted) {
  // An older generator (same version number, other output) built an entry for this very model
  // file: its arm3.cpp differs, and its manifest records that source's hash consistently.
  const fs::path entry = copy_of_arm3_entry("older-generator");
  const std::string current = source_sha256(arm3);
  const std::string older_source = read(entry / "arm3.cpp") + "// emitted by an older generator\n";
  write(entry / "arm3.cpp", older_source);
  const std::string older = sha256_hex(read(entry / "arm3.hpp") + '\0' + older_source);
  const std::string manifest = read(entry / "manifest");
  ASSERT_EQ(manifest_field(manifest, "source_sha256"), current);
  const std::string older_manifest = replace_once(manifest, current, older);
  write(entry / "manifest", older_manifest);

  // Under the name the current key gives it, it is discarded: the missing compiler shows that
  // a rebuild was attempted instead of the entry being loaded.
  ::setenv("CXX", "/nonexistent/c++", 1);
  expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
  EXPECT_FALSE(fs::exists(entry));
  EXPECT_TRUE(leftovers(entry.parent_path()).empty());

  // Under the name its own output gives it, and under the generator-version-only name of
  // earlier caches, it is not the current entry at all and is never looked at.
  const fs::path cache = entry.parent_path();
  const std::string model_key = "arm3-" + arm3.sha256.substr(0, 16) + "-" + generator_version();
  for (const fs::path& dir : {cache / (model_key + "-" + older.substr(0, 16)), cache / model_key}) {
    SCOPED_TRACE(dir.filename().string());
    fs::copy(root / "cache" / entry.filename(), dir, fs::copy_options::recursive);
    write(dir / "arm3.cpp", older_source);
    write(dir / "manifest", older_manifest);
    ASSERT_NE(kernel_cache_entry(arm3), dir);
    expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
    EXPECT_TRUE(fs::exists(dir));  // not the current entry: left alone
  }
}

TEST_F(Jit, LibraryBuiltFromOtherSourcesIsNotTrusted) {
  // The manifest claims the current sources, consistently with its library, but the library
  // records (in dhgen_arm3_source_sha256) that it was built from other sources.
  const fs::path entry = copy_of_arm3_entry("other-sources");
  const std::string current = source_sha256(arm3);
  const std::string other = sha256_hex("other sources");
  const fs::path library = library_of(entry);
  const std::string bytes = replace_once(read(library), current, other);
  const std::string old_hash = sha256_hex(read(library)), new_hash = sha256_hex(bytes);
  fs::remove(library);
  write(entry / ("arm3-" + new_hash.substr(0, 16) + ".so"), bytes);
  std::string manifest = read(entry / "manifest");
  for (const std::string& h : {old_hash.substr(0, 16), old_hash}) {
    const std::size_t at = manifest.find(h);
    ASSERT_NE(at, std::string::npos);
    manifest.replace(at, h.size(), new_hash.substr(0, h.size()));
  }
  write(entry / "manifest", manifest);
  ::setenv("CXX", "/nonexistent/c++", 1);
  expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
  EXPECT_FALSE(fs::exists(entry));
}

TEST_F(Jit, MissingCompilerGivesTheDocumentedError) {
  use_cache(root / "no-compiler");
  ::setenv("CXX", "/nonexistent/c++", 1);
  expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
  ::setenv("CXX", "no-such-compiler-dhgen", 1);
  expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
  ::setenv("CXX", "g++ -O3", 1);
  expect_error([] { make_kernels(arm3, "generated"); }, "expected one program");

  // No CXX and no compiler on PATH.
  ::unsetenv("CXX");
  const std::string path = std::getenv("PATH");
  ::setenv("PATH", (root / "empty").c_str(), 1);
  expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_FALSE(fs::exists(root / "no-compiler"));  // nothing is written before a compiler is found
}

TEST_F(Jit, ConcurrentBuildsOfOneEntryAgree) {
  // A bundled robot's name with another link length: compiled, and it must not be confused
  // with the compiled-in kernels of the same name.
  std::string text = read(test::robot_path("planar2r"));
  const std::size_t at = text.find("l1: 0.25");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 8, "l1: 0.35");
  const Model longer = load_model_text(text, "planar2r-longer.yaml");
  const fs::path cache = root / "race";
  use_cache(cache);

  const auto check = [&] {
    const auto kernels = make_kernels(longer, "generated");
    const NumericReference numeric(longer);
    const Eigen::Vector2d q(0.3, -1.1), qd(0.7, 0.2);
    return (kernels->M(q) - numeric.M(q)).norm() < 1e-12 &&
           (kernels->position(q) - numeric.position(q)).norm() < 1e-12 &&
           (kernels->C(q, qd) - numeric.C(q, qd)).norm() < 1e-12;
  };
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    bool ok = false;
    try {
      ok = check();
    } catch (...) {
    }
    ::_exit(ok ? 0 : 1);
  }
  EXPECT_TRUE(check());
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the other process failed";

  std::vector<fs::path> entries;
  for (const auto& file : fs::directory_iterator(cache)) entries.push_back(file.path());
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0], kernel_cache_entry(longer));
  expect_same_kernels(*make_kernels(longer, "generated"), NumericReference(longer), 20);
}

}  // namespace
}  // namespace dhgen
