// Identification (docs/methods.md §8): base parameters estimated from samples synthesised from
// the bundled models with noise must lie within their reported uncertainty of the model's own
// values; without noise they are the model's to rounding; bad samples files are rejected with
// FILE:LINE:COLUMN messages, by the library and by `dhgen identify`.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "analysis/identification.hpp"
#include "backends.hpp"
#include "kernels/numeric_reference.hpp"
#include "output/csv.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         (name + "_" + std::to_string(::getpid()) + ".csv");
}

/// `count` samples of the model at random states, torques from the numeric reference plus
/// Gaussian noise of standard deviation `noise` (N m), written as a samples file.
std::filesystem::path synthesise(const std::string& robot, int count, double noise,
                                 unsigned seed) {
  const NumericReference reference(load_model(test::robot_path(robot)));
  const int n = reference.dof();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-2, 2), accel(-5, 5);
  std::normal_distribution<double> error(0, noise);
  CsvTable table(sample_columns(n));
  for (int s = 0; s < count; ++s) {
    Eigen::VectorXd q(n), qd(n), qdd(n);
    for (int j = 0; j < n; ++j) q[j] = angle(rng), qd[j] = rate(rng), qdd[j] = accel(rng);
    const Eigen::VectorXd tau = reference.tau(q, qd, qdd);
    table.row();
    for (const Eigen::VectorXd* v : {&q, &qd, &qdd})
      for (int j = 0; j < n; ++j) table.add((*v)[j]);
    for (int j = 0; j < n; ++j) table.add(tau[j] + (noise > 0 ? error(rng) : 0.0));
  }
  const auto path = temp_file("dhgen_samples_" + robot);
  test::write_text(path, table.text());
  return path;
}

class Identify : public ::testing::TestWithParam<std::string> {};

TEST_P(Identify, NoisyEstimatesLieWithinFourSigmaOfTheModel) {
  const Model model = load_model(test::robot_path(GetParam()));
  const auto kernels = make_kernels(model, "generated");
  const double noise = 0.05;
  const auto path = synthesise(GetParam(), 400, noise, 3);
  const Identification id = identify(*kernels, read_samples(path.string(), kernels->dof()), evaluate_model(model));
  std::filesystem::remove(path);
  ASSERT_EQ(id.estimate.size(), static_cast<int>(kernels->base_columns().size()));
  EXPECT_NEAR(id.residual_rms, noise, 0.1 * noise);  // the noise is what is left
  EXPECT_GT(id.condition, 1);
  EXPECT_LT(id.condition, 1e6);
  for (int i = 0; i < id.estimate.size(); ++i) {
    EXPECT_GT(id.sigma[i], 0) << id.names[i];
    EXPECT_LE(std::abs(id.estimate[i] - id.model[i]), 4 * id.sigma[i])
        << id.names[i] << ": " << id.estimate[i] << " vs " << id.model[i] << " +- "
        << id.sigma[i];
  }
}

TEST_P(Identify, ExactTorquesGiveTheModelsBaseParameters) {
  const Model model = load_model(test::robot_path(GetParam()));
  const NumericReference reference(model);
  const auto kernels = make_kernels(model, "generated");
  const auto path = synthesise(GetParam(), 60, 0, 4);
  const Identification id = identify(*kernels, read_samples(path.string(), kernels->dof()), evaluate_model(model));
  std::filesystem::remove(path);
  // pi_b = K pi of the model file, independently of the identification's own fit.
  const Eigen::VectorXd expected = id.base.map * reference.standard_parameters();
  EXPECT_MATRIX_NEAR(id.estimate, expected, 1e-9);
  EXPECT_MATRIX_NEAR(id.model, expected, 1e-9);
  EXPECT_LT(id.residual_rms, 1e-10);
  // A base parameter the model makes zero (K pi within 1e-13 of its largest) is exactly 0, not
  // the fit's 1e-16 (issue #23 §6); the others are left as fitted.
  // (planar2r has 2 such, puma3 6, puma560 16, stanford 19.)
  for (int i = 0; i < expected.size(); ++i)
    if (std::abs(expected[i]) <= 1e-13 * expected.cwiseAbs().maxCoeff())
      EXPECT_EQ(id.model[i], 0.0) << id.names[i];
}

INSTANTIATE_TEST_SUITE_P(Bundled, Identify, ::testing::ValuesIn(test::bundled_model_names()),
                         [](const auto& info) { return info.param; });

/// The message read_samples throws for `text` as a planar 2R samples file ("" if none).
std::string samples_error(const std::string& text) {
  const auto path = temp_file("dhgen_bad_samples");
  test::write_text(path, text);
  std::string message;
  try {
    read_samples(path.string(), 2);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  std::filesystem::remove(path);
  return message.empty() ? "" : message.substr(message.find(".csv") + 4);
}

TEST(ReadSamples, BadFilesAreRejectedWithLineAndColumn) {
  const std::string header = "q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2\n";
  EXPECT_EQ(samples_error("q1,q2,qd1,qd2,qdd1,qdd2,tau1,torque2\n"),
            ":1:30: unknown column 'torque2'; expected q1..q2, qd1..qd2, qdd1..qdd2, tau1..tau2");
  EXPECT_EQ(samples_error("q1,q2,qd1,qd2,qdd1,qdd2,tau1\n"), ":1: missing column 'tau2'");
  EXPECT_EQ(samples_error("q1,q1,qd1,qd2,qdd1,qdd2,tau1,tau2\n"),
            ":1:4: column 'q1' appears twice");
  EXPECT_EQ(samples_error(header + "0,0,0,0,0,0,1,2\n# a comment\n\n0,0,0,0,0,0,1\n"),
            ":5: 7 fields, expected 8 (as in the header)");
  EXPECT_EQ(samples_error(header + "0, 0.5,0,0,0,0,1,abc\n"),
            ":2:18: 'abc' (tau2) is not a finite number");
  EXPECT_EQ(samples_error(header + "0,nan,0,0,0,0,1,2\n"), ":2:3: 'nan' (q2) is not a finite number");
  EXPECT_EQ(samples_error(""), ": no header line (and no samples)");
  EXPECT_EQ(samples_error(header + "0,0,0,0,0,0,1,2\r\n"), "");  // CRLF is fine
}

TEST(ReadSamples, HostileFilesAreRefusedAndEchoedSafely) {
  const std::string header = "q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2\n";
  // Terminal escapes are shown as \xNN; a long name is cut short.
  EXPECT_EQ(samples_error("q1,q2,qd1,qd2,qdd1,qdd2,tau1,\x1b[31mred\n"),
            ":1:30: unknown column '\\x1b[31mred'; expected q1..q2, qd1..qd2, qdd1..qdd2, "
            "tau1..tau2");
  const std::string huge = samples_error("q1," + std::string(100000, 'x') + "\n");
  EXPECT_NE(huge.find("longer than 64 KiB"), std::string::npos) << huge.substr(0, 200);
  EXPECT_LT(huge.size(), 200u);
  const std::string long_name = samples_error("q1," + std::string(1000, 'y') + "\n");
  EXPECT_NE(long_name.find("...'"), std::string::npos);
  EXPECT_LT(long_name.size(), 200u);
  EXPECT_EQ(samples_error(header + std::string("0,0,0,\0,0,0,1,2\n", 17)), ":2:7: a NUL byte");
  // A FIFO with no writer, a device, a folder: refused at once, not read.
  const auto fifo = std::filesystem::temp_directory_path() / "dhgen_samples_fifo";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& path : {fifo.string(), std::string("/dev/zero"), std::string("/tmp")}) {
    try {
      read_samples(path, 2);
      ADD_FAILURE() << path << " accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()),
                path + ": not a regular file (a samples file is a CSV file)");
    }
  }
  std::filesystem::remove(fifo);
}

/// Ten samples of the planar 2R, of lines first_line, first_line + 1, ... (0: not from a file).
std::vector<MotionSample> planar_samples(int first_line) {
  std::vector<MotionSample> samples;
  for (int i = 0; i < 10; ++i)
    samples.push_back({Eigen::Vector2d(0.1 * i, 0.2), Eigen::Vector2d(0.3, -0.1 * i),
                       Eigen::Vector2d(1, 2), Eigen::Vector2d(1, 2), first_line ? first_line + i : 0});
  return samples;
}

TEST(Identify, NonFiniteRegressorNamesTheSample) {
  // qd = 1e160 squares to infinity in the regressor: named, not a NaN estimate.
  const Model model = load_model(test::robot_path("planar2r"));
  const auto kernels = make_kernels(model, "numeric");
  std::vector<MotionSample> samples = planar_samples(10);
  samples[6].qd[0] = 1e160;
  try {
    identify(*kernels, samples, evaluate_model(model));
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "sample 7 (line 16 of the samples file): its regressor or torques are not finite "
                 "(rates or accelerations too large for double precision)");
  }
}

TEST(Identify, ASampleOfTheWrongSizeIsNamed) {
  // A sample built in code with too few values: an error naming it and its field, not a read
  // beyond its end.
  const Model model = load_model(test::robot_path("planar2r"));
  const auto kernels = make_kernels(model, "numeric");
  std::vector<MotionSample> samples = planar_samples(0);
  samples[3].qdd = Eigen::VectorXd::Ones(1);
  try {
    identify(*kernels, samples, evaluate_model(model));
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "sample 4: qdd has 1 values, the arm has 2 joints");
  }
}

TEST(ReadSamples, ColumnsMayComeInAnyOrder) {
  const auto path = temp_file("dhgen_shuffled_samples");
  test::write_text(path, "tau2,tau1,qdd2,qdd1,qd2,qd1,q2,q1\n8,7,6,5,4,3,2,1\n");
  const std::vector<MotionSample> s = read_samples(path.string(), 2);
  std::filesystem::remove(path);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].q, Eigen::Vector2d(1, 2));
  EXPECT_EQ(s[0].qd, Eigen::Vector2d(3, 4));
  EXPECT_EQ(s[0].qdd, Eigen::Vector2d(5, 6));
  EXPECT_EQ(s[0].tau, Eigen::Vector2d(7, 8));
}

TEST(Identify, TooFewOrUnexcitingSamplesAreReported) {
  const Model model = load_model(test::robot_path("planar2r"));
  const auto kernels = make_kernels(model, "numeric");
  MotionSample rest{Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(),
                    Eigen::Vector2d(1, 2)};
  try {
    identify(*kernels, {rest, rest}, evaluate_model(model));
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "2 samples give 4 equations for 6 base parameters: at least 4 samples are needed");
  }
  // The same state ten times: no motion tells the inertias apart.
  try {
    identify(*kernels, std::vector<MotionSample>(10, rest), evaluate_model(model));
    ADD_FAILURE() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("numerically singular"), std::string::npos) << e.what();
  }
}

struct Outcome {
  int status;
  std::string out;
};

Outcome dhgen(const std::string& args) {
  FILE* pipe = popen((std::string(DHGEN_BINARY) + " " + args + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer;
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(IdentifyCommand, PrintsEstimatesAndRejectsBadFiles) {
  const auto path = synthesise("planar2r", 200, 0.01, 5);
  const Outcome json = dhgen("identify planar2r --data " + path.string() + " --json");
  ASSERT_EQ(json.status, 0) << json.out;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["base_count"], 6);
  EXPECT_EQ(j["equations"], 400);
  ASSERT_EQ(j["base"].size(), 6u);
  EXPECT_EQ(j["base"][2]["name"], "Izz1 + 0.0625 m2");
  for (const auto& b : j["base"])
    EXPECT_LE(std::abs(b["estimate"].get<double>() - b["model"].get<double>()),
              4 * b["sigma"].get<double>())
        << b;
  const Outcome text = dhgen("identify planar2r --data " + path.string());
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("condition number of the stacked regressor"), std::string::npos);
  EXPECT_NE(text.out.find("mx1 + 0.25 m2"), std::string::npos) << text.out;

  test::write_text(path, "q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2\n0,0,0,x,0,0,1,2\n");
  const Outcome bad = dhgen("identify planar2r --data " + path.string());
  std::filesystem::remove(path);
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find(path.string() + ":2:7: 'x' (qd2) is not a finite number"),
            std::string::npos)
      << bad.out;
}

}  // namespace
}  // namespace dhgen
