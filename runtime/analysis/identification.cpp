#include "analysis/identification.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <sys/stat.h>

#include "output/csv.hpp"

namespace dhgen {

namespace {

constexpr double max_condition = 1e12;
constexpr std::size_t max_line_bytes = 64 << 10;
constexpr long long max_samples_bytes = 256LL << 20;

/// std::getline that stops reading a line past max_line_bytes (the caller then reports it), so
/// that a file without newlines is not read into memory whole.
bool bounded_getline(std::istream& in, std::string& line) {
  line.clear();
  char c;
  while (in.get(c)) {
    if (c == '\n') return true;
    line += c;
    if (line.size() > max_line_bytes) return true;
  }
  return !line.empty();
}

struct Field {
  std::string text;
  int column;  // 1-based character position
};

std::vector<Field> split_fields(const std::string& line) {
  std::vector<Field> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = std::min(line.find(',', start), line.size());
    std::size_t a = start, b = end;
    while (a < b && (line[a] == ' ' || line[a] == '\t')) ++a;
    while (b > a && (line[b - 1] == ' ' || line[b - 1] == '\t')) --b;
    out.push_back({line.substr(a, b - a), static_cast<int>(a + 1)});
    if (end == line.size()) return out;
    start = end + 1;
  }
}

/// W: Y_b at `count` states stacked, n rows a state, from one batch of regressor_base
/// (Kernels::call_batch: the lanes and threads of docs/design.md Batches, the same bits as
/// one state at a time); q, qd, qdd row-major, count x n.
Eigen::MatrixXd stacked_regressor(const Kernels& kernels, std::ptrdiff_t count, const double* q,
                                  const double* qd, const double* qdd, int b) {
  const std::ptrdiff_t n = kernels.dof();
  std::vector<double> Y(static_cast<std::size_t>(n * b * count));  // n x b column-major each
  kernels.call_batch(kernel_index("regressor_base"), count, q, qd, qdd, Y.data());
  Eigen::MatrixXd W(n * count, b);
  for (std::ptrdiff_t s = 0; s < count; ++s)
    W.middleRows(s * n, n) = Eigen::Map<const Eigen::MatrixXd>(&Y[s * n * b], n, b);
  return W;
}

/// The states of `samples` as rows (count x n each): q, then qd, then qdd. Every vector of a
/// sample must hold n values (a sample built in code may not; a file's are checked on reading).
std::vector<double> state_rows(const std::vector<MotionSample>& samples, int n) {
  const std::size_t count = samples.size();
  std::vector<double> rows(3 * n * count);
  for (std::size_t s = 0; s < count; ++s) {
    const MotionSample& m = samples[s];
    for (const auto& [field, v] : {std::pair{"q", &m.q}, std::pair{"qd", &m.qd},
                                   std::pair{"qdd", &m.qdd}, std::pair{"tau", &m.tau}})
      if (v->size() != n)
        throw std::runtime_error(fmt::format(
            "sample {}{}: {} has {} values, the arm has {} joints", s + 1,
            m.line > 0 ? fmt::format(" (line {} of the samples file)", m.line) : "", field,
            v->size(), n));
    for (int j = 0; j < n; ++j) {
      rows[s * n + j] = samples[s].q[j];
      rows[(count + s) * n + j] = samples[s].qd[j];
      rows[(2 * count + s) * n + j] = samples[s].qdd[j];
    }
  }
  return rows;
}

/// The state of the kernels' own model at random states, and pi_b fitted to its torques:
/// the model's base parameters, exact to rounding. An entry within the fit's rounding (64 eps
/// times the condition number of the stacked Y_b, by the QR's diagonal, times the largest
/// entry) is the model's exact zero, and written as 0, not 3.65e-16.
Eigen::VectorXd model_base_parameters(const Kernels& k, const NumericModel& motors, int b) {
  const int n = k.dof(), states = 3 * b / n + 3;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  Eigen::MatrixXd rows(n, 3 * states);  // column s: q, s + states: qd, s + 2 states: qdd
  for (int s = 0; s < states; ++s)
    for (int j = 0; j < n; ++j)
      rows(j, s) = u(rng), rows(j, states + s) = u(rng), rows(j, 2 * states + s) = u(rng);
  const double* q = rows.data();
  const Eigen::MatrixXd W = stacked_regressor(k, states, q, q + n * states, q + 2 * n * states, b);
  Eigen::VectorXd tau(states * n);
  for (int s = 0; s < states; ++s) {
    const Eigen::VectorXd qd = rows.col(states + s), qdd = rows.col(2 * states + s);
    tau.segment(s * n, n) = k.tau(rows.col(s), qd, qdd) - motor_torque(motors, qd, qdd);
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(W);
  Eigen::VectorXd pi_b = qr.solve(tau);
  const Eigen::VectorXd diagonal = qr.matrixR().diagonal().cwiseAbs();
  const double condition = diagonal.maxCoeff() / diagonal.minCoeff();
  const double rounding =
      64 * std::numeric_limits<double>::epsilon() * condition * pi_b.cwiseAbs().maxCoeff();
  for (double& x : pi_b)
    if (std::abs(x) <= rounding) x = 0;
  return pi_b;
}

}  // namespace

std::vector<std::string> sample_columns(int dof) {
  std::vector<std::string> out;
  for (const char* prefix : {"q", "qd", "qdd", "tau"})
    for (int j = 1; j <= dof; ++j) out.push_back(prefix + std::to_string(j));
  return out;
}

std::vector<MotionSample> read_samples(const std::string& path, int dof) {
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0)
    throw std::runtime_error(path + ": cannot read the samples file");
  if (!S_ISREG(status.st_mode))
    throw std::runtime_error(path + ": not a regular file (a samples file is a CSV file)");
  if (status.st_size > max_samples_bytes)
    throw std::runtime_error(fmt::format("{}: {} bytes; a samples file holds at most {} MiB",
                                         path, status.st_size, max_samples_bytes >> 20));
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the samples file");
  const std::vector<std::string> expected = sample_columns(dof);
  const auto fail = [&](int line, int column, const std::string& what) {
    throw std::runtime_error(column > 0 ? fmt::format("{}:{}:{}: {}", path, line, column, what)
                                        : fmt::format("{}:{}: {}", path, line, what));
  };
  std::vector<int> slot;  // file column -> index into expected
  std::vector<MotionSample> out;
  std::string line;
  for (int number = 1; bounded_getline(in, line); ++number) {
    if (line.size() > max_line_bytes)
      fail(number, 0, fmt::format("a line longer than {} KiB", max_line_bytes >> 10));
    if (const std::size_t nul = line.find('\0'); nul != std::string::npos)
      fail(number, static_cast<int>(nul + 1), "a NUL byte");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    const std::vector<Field> fields = split_fields(line);
    if (slot.empty()) {
      std::map<std::string, int> seen;
      for (const Field& f : fields) {
        const auto it = std::find(expected.begin(), expected.end(), f.text);
        if (it == expected.end())
          fail(number, f.column,
               fmt::format("unknown column {}; expected q1..q{n}, qd1..qd{n}, qdd1..qdd{n}, "
                           "tau1..tau{n}",
                           quote_for_message(f.text), fmt::arg("n", dof)));
        if (!seen.emplace(f.text, f.column).second)
          fail(number, f.column, "column " + quote_for_message(f.text) + " appears twice");
        slot.push_back(static_cast<int>(it - expected.begin()));
      }
      for (const std::string& name : expected)
        if (!seen.count(name)) fail(number, 0, "missing column '" + name + "'");
      continue;
    }
    if (fields.size() != slot.size())
      fail(number, 0,
           fmt::format("{} fields, expected {} (as in the header)", fields.size(), slot.size()));
    MotionSample s{Eigen::VectorXd(dof), Eigen::VectorXd(dof), Eigen::VectorXd(dof),
                   Eigen::VectorXd(dof), number};
    Eigen::VectorXd* parts[] = {&s.q, &s.qd, &s.qdd, &s.tau};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::optional<double> v = parse_number(fields[i].text);
      if (!v)
        fail(number, fields[i].column,
             quote_for_message(fields[i].text) + " (" + expected[slot[i]] +
                 ") is not a finite number");
      (*parts[slot[i] / dof])[slot[i] % dof] = *v;
    }
    out.push_back(s);
  }
  if (slot.empty()) throw std::runtime_error(path + ": no header line (and no samples)");
  return out;
}

Identification identify(const Kernels& kernels, const std::vector<MotionSample>& samples,
                        const NumericModel& motors) {
  const int n = kernels.dof();
  Identification id;
  const auto regressor = [&](const double* q, const double* qd, const double* qdd, double* Y) {
    kernels.regressor(q, qd, qdd, Y);
  };
  id.base = find_base_parameters(regressor, n);
  if (id.base.columns != kernels.base_columns())
    throw std::runtime_error(fmt::format(
        "the base parameters at these parameter values ({}) are not those the {} kernels hold "
        "({}): regenerate the kernels for these values",
        id.base.count(), kernels.backend(), kernels.base_columns().size()));
  const int b = id.base.count();
  const std::vector<std::string> standard = standard_parameter_names(n);
  for (int i = 0; i < b; ++i) id.names.push_back(id.base.grouping(i, standard));

  id.equations = static_cast<int>(samples.size()) * n;
  if (id.equations <= b)
    throw std::runtime_error(fmt::format(
        "{} samples give {} equations for {} base parameters: at least {} samples are needed",
        samples.size(), id.equations, b, b / n + 1));
  const std::vector<double> rows = state_rows(samples, n);
  const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(samples.size());
  const Eigen::MatrixXd W =
      stacked_regressor(kernels, count, rows.data(), &rows[n * count], &rows[2 * n * count], b);
  Eigen::VectorXd tau(id.equations);
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const MotionSample& m = samples[s];
    tau.segment(s * n, n) = m.tau - motor_torque(motors, m.qd, m.qdd);
    if (!W.middleRows(s * n, n).allFinite() || !tau.segment(s * n, n).allFinite())
      throw std::runtime_error(fmt::format(
          "sample {}{}: its regressor or torques are not finite (rates or accelerations too "
          "large for double precision)",
          s + 1, m.line > 0 ? fmt::format(" (line {} of the samples file)", m.line) : ""));
  }
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(W).singularValues();
  id.condition = sv[b - 1] > 0 ? sv[0] / sv[b - 1] : INFINITY;
  if (!(id.condition <= max_condition))
    throw std::runtime_error(fmt::format(
        "the stacked regressor is numerically singular (condition number {:.3g}): the samples "
        "do not excite every base parameter; use richer motions",
        id.condition));
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(W);
  id.estimate = qr.solve(tau);
  const Eigen::VectorXd residual = tau - W * id.estimate;
  id.residual_rms = std::sqrt(residual.squaredNorm() / id.equations);
  // Covariance sigma^2 (W^T W)^-1 with sigma^2 = |r|^2 / (rows - b); (W^T W)^-1 from the QR's R.
  const double variance = residual.squaredNorm() / (id.equations - b);
  const Eigen::MatrixXd R = qr.matrixR().topLeftCorner(b, b).triangularView<Eigen::Upper>();
  const Eigen::MatrixXd Rinv = R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(b, b));
  const Eigen::MatrixXd P = qr.colsPermutation();
  const Eigen::MatrixXd cov = variance * (P * Rinv * Rinv.transpose() * P.transpose());
  id.sigma = cov.diagonal().cwiseSqrt();
  id.model = model_base_parameters(kernels, motors, b);
  return id;
}

}  // namespace dhgen
