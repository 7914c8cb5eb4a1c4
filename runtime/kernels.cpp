#include "kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace dhgen {

namespace {

constexpr int Q = 1, QD = 2, QDD = 3;

/// The wrappers' argument check: an Eigen vector of the wrong size is an error, never an
/// out-of-bounds read.
void check_size(const char* wrapper, const char* argument, const Eigen::VectorXd& v, int expected) {
  if (v.size() != expected)
    throw std::invalid_argument(std::string(wrapper) + ": " + argument + " has " +
                                std::to_string(v.size()) + " entries, expected " +
                                std::to_string(expected));
}

}  // namespace

void require_joint_count(const std::string& robot, int dof) {
  if (dof > max_joints)
    throw std::invalid_argument("model '" + robot + "': " + std::to_string(dof) +
                                " joints, expected at most " + std::to_string(max_joints));
}

void require_regular(const char* what, const double* out, std::ptrdiff_t size,
                     std::initializer_list<NamedInput> inputs) {
  if (std::all_of(out, out + size, [](double v) { return std::isfinite(v); })) return;
  for (const NamedInput& in : inputs)
    for (std::ptrdiff_t i = 0; i < in.size; ++i)
      if (!std::isfinite(in.data[i]))
        throw std::domain_error(std::string(what) + ": " + in.name + "[" + std::to_string(i) +
                                "] is not finite (" + std::to_string(in.data[i]) + ")");
  throw std::domain_error(std::string(what) +
                          ": the mass matrix M(q) is singular at this q (a joint moves no mass)");
}

const std::vector<KernelInfo>& kernel_table() {
  using namespace kernel_dim;
#define DHGEN_KERNEL_INFO(name, inputs, rows, cols, symbol, tex, summary) \
  KernelInfo{#name, inputs, rows, cols, symbol, tex, summary},
  static const std::vector<KernelInfo> table = {DHGEN_KERNELS(DHGEN_KERNEL_INFO)};
#undef DHGEN_KERNEL_INFO
  return table;
}

const std::vector<std::string>& kernel_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const KernelInfo& k : kernel_table()) out.push_back(k.name);
    return out;
  }();
  return names;
}

std::size_t kernel_index(const std::string& name) {
  const std::vector<std::string>& names = kernel_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::out_of_range("no kernel '" + name + "'");
  return static_cast<std::size_t>(it - names.begin());
}

int KernelInfo::size(int n, int m, int L, int b) const {
  const auto dim = [&](int d) {
    using namespace kernel_dim;
    if (d == BASE && b < 0) throw std::logic_error(std::string(name) + ": size needs the base count");
    return d == DOF        ? n
           : d == TASK     ? m
           : d == FRAMES   ? L
           : d == DOF2     ? 2 * n
           : d == DOFSQ    ? n * n
           : d == STANDARD ? 10 * n
           : d == BASE     ? b
                           : d;
  };
  return dim(rows) * dim(cols);
}

// The arguments each kind of kernel is called with.
#define DHGEN_PASS_Q q, out
#define DHGEN_PASS_QD q, qd, out
#define DHGEN_PASS_QDD q, qd, qdd, out
#define DHGEN_PASS_SINCOS_Q q, sin_q, cos_q, out
#define DHGEN_PASS_SINCOS_QD q, sin_q, cos_q, qd, out
#define DHGEN_PASS_SINCOS_QDD q, sin_q, cos_q, qd, qdd, out

std::string Kernels::ik_structure() const {
  return "numeric only (the " + backend() + " backend has no closed form)";
}

void Kernels::inverse_kinematics(const double*, const double*, double*, int*, int*) const {
  throw std::logic_error("inverse_kinematics: " + ik_structure());
}

void Kernels::call(std::size_t index, const double* q, const double* qd, const double* qdd,
                   double* out) const {
#define DHGEN_CALL_KERNEL(name, inputs, ...) \
  if (index-- == 0) return name(DHGEN_PASS_##inputs);
  DHGEN_KERNELS(DHGEN_CALL_KERNEL)
#undef DHGEN_CALL_KERNEL
  throw std::out_of_range("no kernel " + std::to_string(index + kernel_table().size()));
}

void Kernels::call_sincos(std::size_t index, const double* q, const double* sin_q,
                          const double* cos_q, const double* qd, const double* qdd,
                          double* out) const {
#define DHGEN_CALL_KERNEL(name, inputs, ...) \
  if (index-- == 0) return name##_sincos(DHGEN_PASS_SINCOS_##inputs);
  DHGEN_KERNELS(DHGEN_CALL_KERNEL)
#undef DHGEN_CALL_KERNEL
  throw std::out_of_range("no kernel " + std::to_string(index + kernel_table().size()));
}

int Kernels::output_size(std::size_t index) const {
  const KernelInfo& info = kernel_table().at(index);
  const bool base = info.rows == kernel_dim::BASE || info.cols == kernel_dim::BASE;
  return info.size(dof(), task_rows(), frame_count(),
                   base ? static_cast<int>(base_columns().size()) : -1);
}

void Kernels::batch(std::size_t index, std::ptrdiff_t count, const double* q, const double* qd,
                    const double* qdd, double* out) const {
  const std::ptrdiff_t n = dof(), size = output_size(index);
  for (std::ptrdiff_t i = 0; i < count; ++i)
    call(index, q + n * i, qd ? qd + n * i : nullptr, qdd ? qdd + n * i : nullptr, out + size * i);
}

void Kernels::call_batch(std::size_t index, std::ptrdiff_t count, const double* q,
                         const double* qd, const double* qdd, double* out, int threads) const {
  if (count <= 0) return;
  if (threads <= 0) threads = batch_threads();
  if (!thread_safe() || count <= batch_split) threads = 1;
  if (threads == 1) return batch(index, count, q, qd, qdd, out);
  // Contiguous shares of whole blocks of 8 states (the widest lanes): each state's output is
  // the same whichever share, and lane, computes it.
  const std::ptrdiff_t n = dof(), size = output_size(index);
  const std::ptrdiff_t share = (count / threads + 7) / 8 * 8;
#pragma omp parallel for num_threads(threads) schedule(static, 1)
  for (int t = 0; t < threads; ++t) {
    const std::ptrdiff_t begin = std::min(count, share * t);
    const std::ptrdiff_t end = t + 1 == threads ? count : std::min(count, begin + share);
    const auto at = [&](const double* x) { return x ? x + n * begin : nullptr; };
    batch(index, end - begin, q + n * begin, at(qd), at(qdd), out + size * begin);
  }
}

int batch_threads() {
  if (const char* text = std::getenv("DHGEN_THREADS")) {
    const std::string value(text);
    const bool digits = !value.empty() && value.size() <= 4 &&
                        std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; });
    const int threads = digits ? std::stoi(value) : 0;
    if (threads < 1 || threads > 1024)
      throw std::invalid_argument("DHGEN_THREADS: '" + value.substr(0, 40) +
                                  "' is not a number of threads from 1 to 1024");
    return threads;
  }
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

// Backends without an entry point of their own from sines and cosines compute from q.
#define DHGEN_FROM_Q(name, inputs, ...)                              \
  void Kernels::name##_sincos(DHGEN_SINCOS_ARGS_##inputs) const {    \
    static_cast<void>(sin_q), static_cast<void>(cos_q);              \
    name(DHGEN_PASS_##inputs);                                       \
  }
DHGEN_KERNELS(DHGEN_FROM_Q)
#undef DHGEN_FROM_Q

Eigen::VectorXd Kernels::position(const Eigen::VectorXd& q) const {
  check_size("position", "q", q, dof());
  double out[12];
  fk(q.data(), out);
  return Eigen::Vector3d(out[0], out[1], out[2]);
}

Eigen::Matrix3d Kernels::orientation(const Eigen::VectorXd& q) const {
  check_size("orientation", "q", q, dof());
  double out[12];
  fk(q.data(), out);
  return Eigen::Map<const Eigen::Matrix3d>(out + 3);
}

Eigen::MatrixXd Kernels::J(const Eigen::VectorXd& q) const {
  check_size("J", "q", q, dof());
  Eigen::MatrixXd out(task_rows(), dof());
  jacobian(q.data(), out.data());
  return out;
}

Eigen::MatrixXd Kernels::Jgeo(const Eigen::VectorXd& q) const {
  check_size("Jgeo", "q", q, dof());
  Eigen::MatrixXd out(6, dof());
  jacobian_geometric(q.data(), out.data());
  return out;
}

Eigen::MatrixXd Kernels::Jdot(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  check_size("Jdot", "q", q, dof());
  check_size("Jdot", "qd", qd, dof());
  Eigen::MatrixXd out(task_rows(), dof());
  jacobian_dot(q.data(), qd.data(), out.data());
  return out;
}

Eigen::MatrixXd Kernels::dJ(const Eigen::VectorXd& q) const {
  check_size("dJ", "q", q, dof());
  Eigen::MatrixXd out(task_rows(), dof() * dof());
  jacobian_hessian(q.data(), out.data());
  return out;
}

Eigen::VectorXd Kernels::dw(const Eigen::VectorXd& q) const {
  check_size("dw", "q", q, dof());
  Eigen::VectorXd out(dof());
  manipulability_gradient(q.data(), out.data());
  return out;
}

Eigen::MatrixXd Kernels::M(const Eigen::VectorXd& q) const {
  check_size("M", "q", q, dof());
  Eigen::MatrixXd out(dof(), dof());
  mass_matrix(q.data(), out.data());
  return out;
}

Eigen::MatrixXd Kernels::C(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  check_size("C", "q", q, dof());
  check_size("C", "qd", qd, dof());
  Eigen::MatrixXd out(dof(), dof());
  coriolis(q.data(), qd.data(), out.data());
  return out;
}

Eigen::VectorXd Kernels::g(const Eigen::VectorXd& q) const {
  check_size("g", "q", q, dof());
  Eigen::VectorXd out(dof());
  gravity(q.data(), out.data());
  return out;
}

Eigen::VectorXd Kernels::tau(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                             const Eigen::VectorXd& qdd) const {
  check_size("tau", "q", q, dof());
  check_size("tau", "qd", qd, dof());
  check_size("tau", "qdd", qdd, dof());
  Eigen::VectorXd out(dof());
  inverse_dynamics(q.data(), qd.data(), qdd.data(), out.data());
  return out;
}

double Kernels::T(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  check_size("T", "q", q, dof());
  check_size("T", "qd", qd, dof());
  double out = 0.0;
  kinetic_energy(q.data(), qd.data(), &out);
  return out;
}

namespace {

/// The wrappers of the QDD kernels with an n x cols output.
Eigen::MatrixXd call_qdd(const Kernels& k, const char* wrapper, int cols, const Eigen::VectorXd& q,
                         const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                         void (Kernels::*kernel)(DHGEN_ARGS_QDD) const) {
  check_size(wrapper, "q", q, k.dof());
  check_size(wrapper, "qd", qd, k.dof());
  check_size(wrapper, "qdd", qdd, k.dof());
  Eigen::MatrixXd out(k.dof(), cols);
  (k.*kernel)(q.data(), qd.data(), qdd.data(), out.data());
  return out;
}

}  // namespace

Eigen::MatrixXd Kernels::Y(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                           const Eigen::VectorXd& qdd) const {
  return call_qdd(*this, "Y", 10 * dof(), q, qd, qdd, &Kernels::regressor);
}

Eigen::MatrixXd Kernels::Yb(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                            const Eigen::VectorXd& qdd) const {
  return call_qdd(*this, "Yb", static_cast<int>(base_columns().size()), q, qd, qdd,
                  &Kernels::regressor_base);
}

double Kernels::V(const Eigen::VectorXd& q) const {
  check_size("V", "q", q, dof());
  double out = 0.0;
  potential_energy(q.data(), &out);
  return out;
}

Eigen::VectorXd Kernels::tau_f(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  check_size("tau_f", "q", q, dof());
  check_size("tau_f", "qd", qd, dof());
  Eigen::VectorXd out(dof());
  friction(q.data(), qd.data(), out.data());
  return out;
}

Eigen::VectorXd Kernels::acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                      const Eigen::VectorXd& torque) const {
  check_size("acceleration", "q", q, dof());
  check_size("acceleration", "qd", qd, dof());
  check_size("acceleration", "tau", torque, dof());
  Eigen::VectorXd out(dof());
  forward_dynamics(q.data(), qd.data(), torque.data(), out.data());
  require_regular("forward dynamics", out.data(), out.size(),
                  {{"q", q.data(), q.size()},
                   {"qd", qd.data(), qd.size()},
                   {"tau", torque.data(), torque.size()}});
  return out;
}

Eigen::MatrixXd Kernels::M_inverse(const Eigen::VectorXd& q) const {
  check_size("M_inverse", "q", q, dof());
  Eigen::MatrixXd out(dof(), dof());
  mass_matrix_inverse(q.data(), out.data());
  require_regular("M inverse", out.data(), out.size(), {{"q", q.data(), q.size()}});
  return out;
}

Eigen::MatrixXd Kernels::tau_derivatives(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                         const Eigen::VectorXd& qdd) const {
  check_size("tau_derivatives", "q", q, dof());
  check_size("tau_derivatives", "qd", qd, dof());
  check_size("tau_derivatives", "qdd", qdd, dof());
  Eigen::MatrixXd out(dof(), 2 * dof());
  inverse_dynamics_derivatives(q.data(), qd.data(), qdd.data(), out.data());
  return out;
}

}  // namespace dhgen
