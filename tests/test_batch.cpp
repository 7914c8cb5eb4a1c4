// The batch entry points (kernel_abi.h, name_batch; Kernels::call_batch) against the kernels
// of one state: every output bit for bit the same (memcmp), at every lane width this processor
// has (DHGEN_BATCH_LANES caps it), for counts around the widths, on several threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include "kernel_sources.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

constexpr std::ptrdiff_t kStates = 100000;

/// Row-major states (count x n): mostly uniform in [-pi, pi] and rates in [-3, 3], with the
/// cases the sines and cosines treat apart (0, -0, multiples of pi/2, angles beyond 1e5
/// rad, where libm takes over) and zero rates (the sign of the friction's Coulomb term).
std::vector<double> random_rows(std::ptrdiff_t count, int n, unsigned seed, double range) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-range, range);
  std::uniform_int_distribution<int> kind(0, 63), k(-40, 40);
  std::vector<double> rows(static_cast<std::size_t>(count * n));
  for (double& x : rows) {
    switch (kind(rng)) {
      case 0: x = 0.0; break;
      case 1: x = -0.0; break;
      case 2: x = k(rng) * (M_PI / 2); break;
      case 3: x = u(rng) * 1e5; break;
      default: x = u(rng);
    }
  }
  return rows;
}

struct Batch {
  std::ptrdiff_t count;
  std::vector<double> q, qd, qdd;
};

Batch states(std::ptrdiff_t count, int n) {
  return {count, random_rows(count, n, 7, M_PI), random_rows(count, n, 8, 3.0),
          random_rows(count, n, 9, 3.0)};
}

/// The outputs of kernel k at the first `count` states, one state at a time.
std::vector<double> one_by_one(const Kernels& kernels, std::size_t k, const Batch& b,
                               std::ptrdiff_t count) {
  const std::ptrdiff_t n = kernels.dof(), size = kernels.output_size(k);
  std::vector<double> out(static_cast<std::size_t>(count * size));
  for (std::ptrdiff_t i = 0; i < count; ++i)
    kernels.call(k, b.q.data() + n * i, b.qd.data() + n * i, b.qdd.data() + n * i,
                 out.data() + size * i);
  return out;
}

/// The same through call_batch, with a guard after the outputs that must stay untouched.
std::vector<double> batched(const Kernels& kernels, std::size_t k, const Batch& b,
                            std::ptrdiff_t count, int threads = 1) {
  const std::ptrdiff_t size = kernels.output_size(k);
  std::vector<double> out(static_cast<std::size_t>(count * size + 8), 12345.0);
  kernels.call_batch(k, count, b.q.data(), b.qd.data(), b.qdd.data(), out.data(), threads);
  for (std::size_t i = out.size() - 8; i < out.size(); ++i)
    EXPECT_EQ(out[i], 12345.0) << "written past the end of " << count << " states";
  out.resize(out.size() - 8);
  return out;
}

/// Index of the first value where a and b differ in their bits, or -1.
std::ptrdiff_t first_difference(const std::vector<double>& a, const std::vector<double>& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) return static_cast<std::ptrdiff_t>(i);
  return -1;
}

/// The widths this processor has (the batch's dispatch chooses the widest; DHGEN_BATCH_LANES
/// caps it).
std::vector<const char*> widths() {
  std::vector<const char*> out = {"2"};
  if (__builtin_cpu_supports("avx2")) out.push_back("4");
  if (__builtin_cpu_supports("avx512f")) out.push_back("8");
  return out;
}

class BatchOfBundled : public test::GeneratedAndNumeric {
 protected:
  void TearDown() override { unsetenv("DHGEN_BATCH_LANES"); }
};

TEST_P(BatchOfBundled, EveryKernelBitForBitAtEveryWidth) {
  const Batch b = states(kStates, generated->dof());
  for (std::size_t k = 0; k < kernel_table().size(); ++k) {
    const std::vector<double> expected = one_by_one(*generated, k, b, kStates);
    for (const char* width : widths()) {
      SCOPED_TRACE(std::string(kernel_table()[k].name) + ", " + width + " lanes");
      if (std::string(width) == "8")
        unsetenv("DHGEN_BATCH_LANES");
      else
        setenv("DHGEN_BATCH_LANES", width, 1);
      // The widest on all the states, the others on a tenth.
      const std::ptrdiff_t count = std::string(width) == widths().back() ? kStates : kStates / 10 + 3;
      std::vector<double> batch = batched(*generated, k, b, count);
      const std::ptrdiff_t at = first_difference(
          batch, std::vector<double>(expected.begin(), expected.begin() + batch.size()));
      EXPECT_EQ(at, -1) << "state " << at / generated->output_size(k) << ", entry "
                        << at % generated->output_size(k);
    }
  }
}

TEST_P(BatchOfBundled, CountsAroundTheWidths) {
  const Batch b = states(64, generated->dof());
  for (const char* width : widths()) {
    if (std::string(width) == "8")
      unsetenv("DHGEN_BATCH_LANES");
    else
      setenv("DHGEN_BATCH_LANES", width, 1);
    const int w = std::atoi(width);
    for (std::ptrdiff_t count : {0, 1, w - 1, w, w + 1, 2 * w + 1, 63})
      for (std::size_t k = 0; k < kernel_table().size(); ++k) {
        SCOPED_TRACE(std::string(kernel_table()[k].name) + ", " + width + " lanes, " +
                     std::to_string(count) + " states");
        EXPECT_EQ(first_difference(batched(*generated, k, b, count), one_by_one(*generated, k, b, count)), -1);
      }
  }
}

// A batch above Kernels::batch_split runs on several threads; the outputs do not depend on how
// many (or on DHGEN_THREADS, which sets the default).
TEST_P(BatchOfBundled, ThreadsChangeNothing) {
  const std::ptrdiff_t count = 3 * Kernels::batch_split + 5;
  const Batch b = states(count, generated->dof());
  for (std::size_t k : {std::size_t{0}, std::size_t{8}, kernel_table().size() - 1}) {
    SCOPED_TRACE(kernel_table()[k].name);
    const std::vector<double> one = batched(*generated, k, b, count, 1);
    for (int threads : {2, 3, 7}) EXPECT_EQ(first_difference(batched(*generated, k, b, count, threads), one), -1);
    setenv("DHGEN_THREADS", "2", 1);
    EXPECT_EQ(batch_threads(), 2);
    EXPECT_EQ(first_difference(batched(*generated, k, b, count, 0), one), -1);
    unsetenv("DHGEN_THREADS");
  }
}

// The numeric reference's batch is its kernel state by state.
TEST_P(BatchOfBundled, NumericBackendOneByOne) {
  const Batch b = states(37, numeric->dof());
  for (std::size_t k = 0; k < kernel_table().size(); ++k)
    EXPECT_EQ(first_difference(batched(*numeric, k, b, 37, 2), one_by_one(*numeric, k, b, 37)), -1)
        << kernel_table()[k].name;
}

INSTANTIATE_TEST_SUITE_P(Bundled, BatchOfBundled, ::testing::ValuesIn(test::bundled_model_names()),
                         [](const auto& info) { return info.param; });

TEST(BatchThreads, EnvironmentIsChecked) {
  setenv("DHGEN_THREADS", "0", 1);
  EXPECT_THROW(batch_threads(), std::invalid_argument);
  setenv("DHGEN_THREADS", "two", 1);
  EXPECT_THROW(batch_threads(), std::invalid_argument);
  setenv("DHGEN_THREADS", "3", 1);
  EXPECT_EQ(batch_threads(), 3);
  unsetenv("DHGEN_THREADS");
}

/// A spatial chain of n revolute joints (alpha alternating +-pi/2, short links, light bodies).
std::string chain_text(int n) {
  std::string s = "name: chain" + std::to_string(n) +
                  "\nconvention: standard\ngravity: [0, 0, -9.81]\ntask: [x, y, z]\nlinks:\n";
  for (int i = 0; i < n; ++i)
    s += std::string("  - joint: revolute\n    a: 0.05\n    alpha: ") + (i % 2 == 0 ? "pi/2" : "-pi/2") +
         "\n    d: 0.02\n    theta: 0\n    mass: " + std::to_string(0.2 + 0.01 * i) +
         "\n    com: [-0.02, 0.003, 0.005]\n    inertia: [0.0004, 0.0005, 0.0006]\n";
  return s;
}

// A kernel of more than 4000 temporaries is printed as parts, functions of their own
// (generator/printer.hpp, PartSizes), and its batch runs them on 2 lanes (docs/design.md,
// Batches). No bundled arm has one; the 12-joint chain has (its first such kernel is taken),
// compiled on demand here (minutes under load: the compiler's limit is raised).
TEST(BatchOfSplitKernel, BitForBitAtEveryWidth) {
  const Model model = load_model_text(chain_text(12), "chain12.yaml");
  const std::string source = kernel_sources(model).source;
  const std::size_t part = source.find("_part0(");
  ASSERT_NE(part, std::string::npos) << "no kernel of the chain is split: the test needs a larger arm";
  const std::size_t name_start = source.rfind(' ', part) + 1;
  const std::string split = source.substr(name_start, part - name_start);
  setenv("DHGEN_CACHE", (std::filesystem::path(DHGEN_BINARY).parent_path() / "test-split-cache").c_str(), 1);
  setenv("DHGEN_COMPILE_TIMEOUT", "1800", 1);
  const std::unique_ptr<Kernels> generated = make_kernels(model, "generated");
  unsetenv("DHGEN_COMPILE_TIMEOUT");
  const std::size_t k = kernel_index(split);
  SCOPED_TRACE("the split kernel " + split);
  const Batch b = states(2000, generated->dof());
  const std::vector<double> expected = one_by_one(*generated, k, b, 2000);
  for (const char* width : widths()) {
    SCOPED_TRACE(std::string(width) + " lanes");
    setenv("DHGEN_BATCH_LANES", width, 1);
    for (std::ptrdiff_t count : {0, 1, 3, 8, 9, 2000}) {
      const std::vector<double> batch = batched(*generated, k, b, count);
      EXPECT_EQ(first_difference(batch, std::vector<double>(expected.begin(),
                                                            expected.begin() + batch.size())),
                -1)
          << count << " states";
    }
    unsetenv("DHGEN_BATCH_LANES");
  }
}

}  // namespace
}  // namespace dhgen
