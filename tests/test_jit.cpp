// Kernels compiled on demand (runtime/jit/kernel_cache.hpp): a model that is not bundled is
// generated, compiled, loaded and cached; the cache is reused without generating anything;
// stale or corrupt entries are rebuilt, never trusted (including entries built by another
// build of the generator for the same model file); a cache that others can write is refused;
// symlinks are never followed; the compiler is timed out and its log capped; a missing
// compiler gives the documented error.
//
// Compiling takes seconds, so the suite compiles four times: one entry shared by most tests
// (they work on copies of it), two rebuilds, and two processes racing to build one entry.
// Other compilers are shell scripts set as $CXX.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "backends.hpp"
#include "emit.hpp"
#include "jit/kernel_cache.hpp"
#include "kernels/bundled.hpp"
#include "kernels/numeric_reference.hpp"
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

/// The message of the std::runtime_error `f` throws; a test failure if it throws none.
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

/// Runs `f` expecting a std::runtime_error whose message contains `text`.
template <class F>
void expect_error(F f, const std::string& text) {
  const std::string message = error_of(f);
  EXPECT_NE(message.find(text), std::string::npos)
      << "expected an error saying '" << text << "', got: " << message;
}

/// Writes an executable shell script to `path`: a stand-in for the compiler.
void write_script(const fs::path& path, const std::string& body) {
  test::write_text(path, "#!/bin/sh\n" + body);
  fs::permissions(path, fs::perms::owner_all);
}

/// Whether process `pid` is still running (not gone, not a zombie) a second after a SIGKILL,
/// which takes effect asynchronously.
bool still_running(pid_t pid) {
  const auto running = [pid] {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return false;
    const std::size_t paren = line.rfind(')');
    return paren != std::string::npos && line.size() > paren + 2 && line[paren + 2] != 'Z';
  };
  for (int i = 0; i < 100 && running(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return running();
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
    test::write_text(root / "arm3.yaml", kArm3);
    arm3 = load_model((root / "arm3.yaml").string());
  }
  static void TearDownTestSuite() { fs::remove_all(root); }

  // Every test starts from the shared cache and the system compiler.
  void SetUp() override {
    use_cache(root / "cache");
    ::unsetenv("CXX");
    ::unsetenv("DHGEN_COMPILE_TIMEOUT");
  }
  void TearDown() override {
    ::unsetenv("CXX");
    ::unsetenv("DHGEN_COMPILE_TIMEOUT");
  }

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
  const std::string build_id = generator_build_id();
  ASSERT_EQ(build_id.size(), 64u);
  EXPECT_EQ(entry.filename(), "arm3-" + arm3.sha256.substr(0, 16) + "-" + generator_version() +
                                  "-" + build_id.substr(0, 16));
  for (const char* file : {"arm3.hpp", "arm3.cpp", "build_id.cpp", "manifest", "compile.log"})
    EXPECT_TRUE(fs::is_regular_file(entry / file)) << file;
  // The entry holds what this generator emits for the model, and records this build.
  const Generated g = generate(arm3);
  EXPECT_EQ(test::read_text(entry / "arm3.hpp"), g.header);
  EXPECT_EQ(test::read_text(entry / "arm3.cpp"), g.source);
  EXPECT_EQ(manifest_field(test::read_text(entry / "manifest"), "build_id"), build_id);
  EXPECT_NE(test::read_text(entry / "build_id.cpp").find("\"" + build_id + "\""),
            std::string::npos);
  // Compiled without a word from the compiler: no warning under the cache's flags.
  EXPECT_EQ(test::read_text(entry / "compile.log"), "");
  EXPECT_FALSE(library_of(entry).empty());
  EXPECT_TRUE(leftovers(root / "cache").empty());
  // Nobody but the owner can write the root, the entry or what it holds.
  EXPECT_EQ(fs::status(root / "cache").permissions(), fs::perms::owner_all);
  for (const fs::path& p : {entry, library_of(entry), entry / "manifest"}) {
    struct stat st;
    ASSERT_EQ(::lstat(p.c_str(), &st), 0) << p;
    EXPECT_EQ(st.st_uid, ::geteuid()) << p;
    EXPECT_EQ(st.st_mode & (S_IWGRP | S_IWOTH), 0u) << p;
  }
}

TEST_F(Jit, SecondCallReusesTheEntry) {
  make_kernels(arm3, "generated");
  const fs::path entry = kernel_cache_entry(arm3), library = library_of(entry);
  const auto library_time = fs::last_write_time(library);
  const auto manifest_time = fs::last_write_time(entry / "manifest");
  // With no compiler at all, only a cached entry can serve the call, and it generates nothing.
  ::setenv("CXX", "/nonexistent/c++", 1);
  const long generated = generate_calls();
  const auto again = make_kernels(arm3, "generated");
  EXPECT_EQ(generate_calls(), generated);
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
  const std::string bytes = test::read_text(library);
  test::write_text(library, bytes.substr(0, bytes.size() / 2));

  expect_same_kernels(*make_kernels(arm3, "generated"), NumericReference(arm3), 20);
  EXPECT_EQ(test::read_text(library_of(entry)), bytes);  // rebuilt (the compiler is deterministic)
  EXPECT_TRUE(leftovers(entry.parent_path()).empty());
}

TEST_F(Jit, GarbledManifestIsNotTrusted) {
  const fs::path entry = copy_of_arm3_entry("garbled");
  std::string manifest = test::read_text(entry / "manifest");
  manifest[manifest.find("library_sha256 ") + 20] ^= 1;
  test::write_text(entry / "manifest", manifest);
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
  std::string manifest = test::read_text(entry / "manifest");
  const std::string old_hash = manifest.substr(manifest.find("library_sha256 ") + 15, 64);
  const std::string junk = "not an ELF file";
  const std::string new_hash = sha256_hex(junk);
  fs::remove(library);
  test::write_text(entry / ("arm3-" + new_hash.substr(0, 16) + ".so"), junk);
  for (const std::string& h : {old_hash.substr(0, 16), old_hash}) {
    const std::size_t at = manifest.find(h);
    manifest.replace(at, h.size(), new_hash.substr(0, h.size()));
  }
  test::write_text(entry / "manifest", manifest);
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
  std::string manifest = test::read_text(entry / "manifest");
  manifest.replace(manifest.find(arm3.sha256), arm3.sha256.size(), edited.sha256);
  const fs::path stale = kernel_cache_entry(edited);
  fs::rename(entry, stale);
  test::write_text(stale / "manifest", manifest);
  ::setenv("CXX", "/nonexistent/c++", 1);
  expect_error([&] { make_kernels(edited, "generated"); }, kMissingCompiler);
  EXPECT_FALSE(fs::exists(stale));
}

TEST_F(Jit, EntryFromAnotherGeneratorBuildIsNotTrusted) {
  // Another build of the generator (same version number, other sources or templates) built an
  // entry for this very model file: its arm3.cpp differs, and its manifest records that build.
  const fs::path entry = copy_of_arm3_entry("older-generator");
  const std::string current = generator_build_id();
  const std::string older = sha256_hex("an older build of the generator");
  const std::string older_source =
      test::read_text(entry / "arm3.cpp") + "// emitted by an older generator\n";
  test::write_text(entry / "arm3.cpp", older_source);
  const std::string manifest = test::read_text(entry / "manifest");
  ASSERT_EQ(manifest_field(manifest, "build_id"), current);
  const std::string older_manifest = replace_once(manifest, current, older);
  test::write_text(entry / "manifest", older_manifest);

  // Under the name the current key gives it, it is discarded: the missing compiler shows that
  // a rebuild was attempted instead of the entry being loaded.
  ::setenv("CXX", "/nonexistent/c++", 1);
  expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
  EXPECT_FALSE(fs::exists(entry));
  EXPECT_TRUE(leftovers(entry.parent_path()).empty());

  // Under the name its own build gives it, and under the generator-version-only name of
  // earlier caches, it is not the current entry at all and is never looked at.
  const fs::path cache = entry.parent_path();
  const std::string model_key = "arm3-" + arm3.sha256.substr(0, 16) + "-" + generator_version();
  for (const fs::path& dir : {cache / (model_key + "-" + older.substr(0, 16)), cache / model_key}) {
    SCOPED_TRACE(dir.filename().string());
    fs::copy(root / "cache" / entry.filename(), dir, fs::copy_options::recursive);
    test::write_text(dir / "arm3.cpp", older_source);
    test::write_text(dir / "manifest", older_manifest);
    ASSERT_NE(kernel_cache_entry(arm3), dir);
    expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
    EXPECT_TRUE(fs::exists(dir));  // not the current entry: left alone
  }
}

TEST_F(Jit, LibraryBuiltByAnotherGeneratorBuildIsNotTrusted) {
  // The manifest claims this build, consistently with its library, but the library records
  // (in dhgen_arm3_build_id) that another build of the generator emitted its sources.
  const fs::path entry = copy_of_arm3_entry("other-build");
  const std::string current = generator_build_id();
  const std::string other = sha256_hex("another build of the generator");
  const fs::path library = library_of(entry);
  const std::string bytes = replace_once(test::read_text(library), current, other);
  const std::string old_hash = sha256_hex(test::read_text(library)), new_hash = sha256_hex(bytes);
  fs::remove(library);
  test::write_text(entry / ("arm3-" + new_hash.substr(0, 16) + ".so"), bytes);
  std::string manifest = test::read_text(entry / "manifest");
  for (const std::string& h : {old_hash.substr(0, 16), old_hash}) {
    const std::size_t at = manifest.find(h);
    ASSERT_NE(at, std::string::npos);
    manifest.replace(at, h.size(), new_hash.substr(0, h.size()));
  }
  test::write_text(entry / "manifest", manifest);
  ::setenv("CXX", "/nonexistent/c++", 1);
  expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
  EXPECT_FALSE(fs::exists(entry));
}

TEST_F(Jit, CacheThatOthersCanWriteIsRefused) {
  // A group-writable root: refused before anything in it is opened, with the fix in the message.
  const fs::path entry = copy_of_arm3_entry("group-writable");
  const fs::path cache = entry.parent_path();
  fs::permissions(cache, fs::perms::group_write, fs::perm_options::add);
  expect_error([] { make_kernels(arm3, "generated"); }, "writable by group or others");
  expect_error([] { make_kernels(arm3, "generated"); }, "chmod go-w '" + cache.string() + "'");
  fs::permissions(cache, fs::perms::group_write, fs::perm_options::remove);

  // A group-writable entry, then a world-writable library and manifest in it: refused, and
  // left as they are (the user decides).
  for (const fs::path& p : {entry, library_of(entry), entry / "manifest"}) {
    SCOPED_TRACE(p.string());
    const fs::perms before = fs::status(p).permissions();
    fs::permissions(p, p == entry ? fs::perms::group_write : fs::perms::others_write,
                    fs::perm_options::add);
    expect_error([] { make_kernels(arm3, "generated"); }, "chmod go-w '" + p.string() + "'");
    EXPECT_TRUE(fs::exists(p));
    fs::permissions(p, before);
  }
  expect_same_kernels(*make_kernels(arm3, "generated"), NumericReference(arm3), 2);  // fixed
}

TEST_F(Jit, SharedSystemFolderAsCacheIsRefusedWithoutAChmodAdvice) {
  // DHGEN_CACHE=/tmp (sticky, world-writable): "chmod go-w /tmp" would break the system, so
  // the message says to pick a private folder instead (issue #24).
  use_cache("/tmp");
  expect_error([] { make_kernels(arm3, "generated"); }, "is a shared folder");
  expect_error([] { make_kernels(arm3, "generated"); }, "set DHGEN_CACHE to a private folder");
  try {
    make_kernels(arm3, "generated");
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()).find("chmod"), std::string::npos) << e.what();
  }
}

TEST_F(Jit, CacheOwnedBySomeoneElseIsRefused) {
  if (::geteuid() != 0) GTEST_SKIP() << "giving an entry another owner needs root";
  const fs::path entry = copy_of_arm3_entry("foreign");
  const uid_t other = 54321;
  for (const fs::path& p : {entry.parent_path(), entry, library_of(entry)}) {
    SCOPED_TRACE(p.string());
    ASSERT_EQ(::lchown(p.c_str(), other, static_cast<gid_t>(-1)), 0);
    expect_error([] { make_kernels(arm3, "generated"); }, "is owned by uid 54321, not by you");
    expect_error([] { make_kernels(arm3, "generated"); }, "sudo chown -R 0 '" + p.string() + "'");
    EXPECT_TRUE(fs::exists(p));
    ASSERT_EQ(::lchown(p.c_str(), 0, static_cast<gid_t>(-1)), 0);
  }
}

TEST_F(Jit, SymlinkEntryIsReplacedNotFollowed) {
  // A symlink where the entry goes, to a valid copy of it elsewhere: not followed (the missing
  // compiler shows a rebuild was attempted), removed, and its target left alone.
  const fs::path entry = copy_of_arm3_entry("symlink");
  const fs::path elsewhere = root / "elsewhere";
  fs::rename(entry, elsewhere);
  fs::create_directory_symlink(elsewhere, entry);
  ::setenv("CXX", "/nonexistent/c++", 1);
  expect_error([] { make_kernels(arm3, "generated"); }, kMissingCompiler);
  EXPECT_FALSE(fs::is_symlink(entry));
  EXPECT_TRUE(fs::is_regular_file(elsewhere / "manifest"));

  // A dangling symlink: rebuilt as a directory; its target is never created.
  ::unsetenv("CXX");
  fs::create_directory_symlink(root / "nowhere", entry);
  expect_same_kernels(*make_kernels(arm3, "generated"), NumericReference(arm3), 5);
  EXPECT_TRUE(fs::is_directory(fs::symlink_status(entry)));
  EXPECT_FALSE(fs::exists(root / "nowhere"));
}

TEST_F(Jit, CompilerIsKilledAfterTheTimeLimit) {
  // A "compiler" that starts a child and waits forever: both are killed after the limit, the
  // error says how to allow longer, and no entry or build folder is left behind.
  const fs::path cache = root / "timeout";
  use_cache(cache);
  const fs::path pids = root / "timeout-pids";
  write_script(root / "slow-c++", "echo $$ > '" + pids.string() + "'\nsleep 60 &\necho $! >> '" +
                                      pids.string() + "'\nwait\n");
  ::setenv("CXX", (root / "slow-c++").c_str(), 1);
  ::setenv("DHGEN_COMPILE_TIMEOUT", "0.5", 1);
  expect_error([] { make_kernels(arm3, "generated"); }, "timed out after 0.5 s");
  expect_error([] { make_kernels(arm3, "generated"); }, "set DHGEN_COMPILE_TIMEOUT");
  std::ifstream in(pids);
  pid_t shell = 0, child = 0;
  ASSERT_TRUE(in >> shell >> child);
  EXPECT_FALSE(still_running(shell));
  EXPECT_FALSE(still_running(child));
  EXPECT_TRUE(fs::is_directory(cache));
  EXPECT_TRUE(fs::is_empty(cache));

  for (const char* bad : {"0", "-1", "abc", "5s", "inf", "nan"}) {
    ::setenv("DHGEN_COMPILE_TIMEOUT", bad, 1);
    expect_error([] { make_kernels(arm3, "generated"); },
                 "DHGEN_COMPILE_TIMEOUT='" + std::string(bad) + "': expected");
  }
}

TEST_F(Jit, CompilerLogInAnErrorIsCapped) {
  use_cache(root / "long-log");
  // One line of 1 MB (the issue's case: a 200 MB line was copied to stderr whole).
  write_script(root / "loud-c++", "head -c 1000000 /dev/zero | tr '\\0' x\nexit 1\n");
  ::setenv("CXX", (root / "loud-c++").c_str(), 1);
  const std::string loud = error_of([] { make_kernels(arm3, "generated"); });
  EXPECT_LT(loud.size(), 5000u);
  EXPECT_NE(loud.find("exit status 1"), std::string::npos) << loud.substr(0, 300);
  EXPECT_NE(loud.find("1000000-byte log"), std::string::npos) << loud.substr(0, 300);
  EXPECT_NE(loud.find("xxxxxxxx"), std::string::npos);

  // Many short lines: the last 20.
  write_script(root / "chatty-c++",
               "i=1\nwhile [ $i -le 100 ]; do echo \"line $i\"; i=$((i+1)); "
               "done\nexit 1\n");
  ::setenv("CXX", (root / "chatty-c++").c_str(), 1);
  const std::string chatty = error_of([] { make_kernels(arm3, "generated"); });
  EXPECT_NE(chatty.find("\nline 81\n"), std::string::npos) << chatty;
  EXPECT_NE(chatty.find("\nline 100"), std::string::npos) << chatty;
  EXPECT_EQ(chatty.find("\nline 80\n"), std::string::npos) << chatty;
}

TEST_F(Jit, StaleBuildFoldersAreRemoved) {
  // Left by killed processes: a build folder and a trash folder two days old, and a build
  // folder of a compile still running.
  const fs::path cache = root / "stale";
  fs::create_directories(cache);
  fs::permissions(cache, fs::perms::owner_all);
  use_cache(cache);
  const auto two_days_ago = fs::file_time_type::clock::now() - std::chrono::hours(48);
  for (const char* name : {".build-arm3-old123", ".trash-old123", ".build-arm3-new123"}) {
    fs::create_directories(cache / name);
    test::write_text(cache / name / "arm3.cpp", "// half written");
  }
  for (const char* name : {".build-arm3-old123", ".trash-old123"})
    fs::last_write_time(cache / name, two_days_ago);
  write_script(root / "failing-c++", "exit 1\n");
  ::setenv("CXX", (root / "failing-c++").c_str(), 1);
  expect_error([] { make_kernels(arm3, "generated"); }, "exit status 1");
  EXPECT_EQ(leftovers(cache), std::vector<std::string>{".build-arm3-new123"});
}

TEST_F(Jit, CompilerDiesWithDhgen) {
  // #24 item 8: dhgen killed (SIGKILL, SIGTERM) while its "compiler" (a shell with a child,
  // like g++ and cc1plus) runs: neither survives it, and the build folder the killed process
  // left is removed by the next build, not an hour later.
  for (const int signal : {SIGKILL, SIGTERM}) {
    SCOPED_TRACE(signal == SIGKILL ? "SIGKILL" : "SIGTERM");
    const fs::path cache = root / ("killed-" + std::to_string(signal));
    use_cache(cache);
    const fs::path pids = root / ("killed-pids-" + std::to_string(signal));
    write_script(root / "hung-c++", "sleep 60 &\necho $$ $! > '" + pids.string() + ".tmp'\nmv '" +
                                        pids.string() + ".tmp' '" + pids.string() + "'\nwait\n");
    ::setenv("CXX", (root / "hung-c++").c_str(), 1);
    const pid_t dhgen = ::fork();
    ASSERT_GE(dhgen, 0);
    if (dhgen == 0) {
      try {
        make_kernels(arm3, "generated");
      } catch (...) {
      }
      ::_exit(0);
    }
    for (int i = 0; i < 3000 && !fs::exists(pids); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ::kill(dhgen, signal);
    int status = 0;
    ASSERT_EQ(::waitpid(dhgen, &status, 0), dhgen);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal);
    std::ifstream in(pids);
    pid_t shell = 0, child = 0;
    ASSERT_TRUE(in >> shell >> child) << "the compiler did not start";
    EXPECT_FALSE(still_running(shell));
    EXPECT_FALSE(still_running(child));
    ASSERT_EQ(leftovers(cache).size(), 1u);  // the killed process's build folder

    write_script(root / "failing-c++", "exit 1\n");
    ::setenv("CXX", (root / "failing-c++").c_str(), 1);
    expect_error([] { make_kernels(arm3, "generated"); }, "exit status 1");
    EXPECT_TRUE(leftovers(cache).empty());
  }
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
  std::string text = test::read_text(test::robot_path("planar2r"));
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
