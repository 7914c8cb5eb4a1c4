#include "analysis/energy.hpp"

#include <cmath>
#include <stdexcept>

namespace dhgen {

const char* to_string(PowerModel model) {
  switch (model) {
    case PowerModel::abs: return "abs";
    case PowerModel::signed_power: return "signed";
    case PowerModel::positive: return "positive";
  }
  return "";
}

std::optional<PowerModel> parse_power_model(const std::string& name) {
  for (PowerModel m : {PowerModel::abs, PowerModel::signed_power, PowerModel::positive})
    if (name == to_string(m)) return m;
  return std::nullopt;
}

const char* to_string(Quadrature rule) { return rule == Quadrature::simpson ? "simpson" : "trapezoid"; }

double simpson(const Eigen::Ref<const Eigen::VectorXd>& f, double h) {
  const Eigen::Index N = f.size() - 1;
  if (N < 2 || N % 2 != 0)
    throw std::invalid_argument("Simpson's rule needs an even number N >= 2 of intervals, got " + std::to_string(N));
  double odd = 0, even = 0;
  for (Eigen::Index i = 1; i < N; i += 2) odd += f[i];
  for (Eigen::Index i = 2; i < N; i += 2) even += f[i];
  return h / 3 * (f[0] + 4 * odd + 2 * even + f[N]);
}

double trapezoid(const Eigen::Ref<const Eigen::VectorXd>& f, double h) {
  const Eigen::Index N = f.size() - 1;
  if (N < 1) throw std::invalid_argument("the trapezoid rule needs at least 2 samples");
  return h * (f.sum() - (f[0] + f[N]) / 2);
}

double integrate(const Eigen::Ref<const Eigen::VectorXd>& f, double h, Quadrature rule) {
  return rule == Quadrature::simpson ? simpson(f, h) : trapezoid(f, h);
}

Eigen::MatrixXd joint_power(const Eigen::MatrixXd& tau, const Eigen::MatrixXd& qd, PowerModel model) {
  if (tau.rows() != qd.rows() || tau.cols() != qd.cols())
    throw std::invalid_argument("joint_power: tau and qd differ in size");
  const Eigen::ArrayXXd p = tau.array() * qd.array();
  switch (model) {
    case PowerModel::abs: return p.abs().matrix();
    case PowerModel::signed_power: return p.matrix();
    case PowerModel::positive: return p.max(0.0).matrix();
  }
  return {};
}

Eigen::VectorXd cumulative_integral(const Eigen::Ref<const Eigen::VectorXd>& f, double h) {
  Eigen::VectorXd out(f.size());
  if (f.size() == 0) return out;
  out[0] = 0;
  for (Eigen::Index i = 1; i < f.size(); ++i) out[i] = out[i - 1] + h * (f[i - 1] + f[i]) / 2;
  return out;
}

namespace {

/// ∫ of each row of `values`.
Eigen::VectorXd integrate_rows(const Eigen::MatrixXd& values, double h, Quadrature rule) {
  Eigen::VectorXd out(values.rows());
  for (Eigen::Index j = 0; j < values.rows(); ++j) out[j] = integrate(values.row(j).transpose(), h, rule);
  return out;
}

Eigen::VectorXd peak(const Eigen::MatrixXd& values) { return values.cwiseAbs().rowwise().maxCoeff(); }

Eigen::VectorXd rms(const Eigen::MatrixXd& values, double h, Quadrature rule, double tf) {
  return (integrate_rows(values.cwiseAbs2(), h, rule) / tf).cwiseSqrt();
}

}  // namespace

EnergyReport energy(const Trajectory& tr, const EnergyOptions& options) {
  const double h = tr.step(), tf = tr.motion.duration;
  const Quadrature rule = options.quadrature;
  const auto mean = [&](const Eigen::VectorXd& f) { return integrate(f, h, rule) / tf; };
  EnergyReport r;
  r.power = options.power;
  r.quadrature = rule;
  r.samples = tr.samples();
  const Eigen::MatrixXd p = joint_power(tr.tau, tr.qd, options.power);
  r.E_joint = integrate_rows(p, h, rule);
  r.E = r.E_joint.sum();
  r.E_static_joint = integrate_rows(joint_power(tr.tau_static, tr.qd, options.power), h, rule);
  r.E_inertial_joint = integrate_rows(joint_power(tr.tau_inertial, tr.qd, options.power), h, rule);
  r.kappa_r_mean = mean(tr.kappa_r);
  r.kappa_a_r_mean = mean(tr.kappa_a_r);
  r.omega_mean = mean(tr.qd.colwise().norm().transpose());
  r.alpha_mean = mean(tr.qdd.colwise().norm().transpose());
  r.kappa_mean = r.kappa_r_mean > 0 ? 1 / r.kappa_r_mean : 0;
  r.kappa_a_mean = r.kappa_a_r_mean > 0 ? 1 / r.kappa_a_r_mean : 0;
  r.peak_power = p.colwise().sum().maxCoeff();
  r.peak_power_joint = p.rowwise().maxCoeff();
  r.peak_torque = peak(tr.tau);
  r.peak_static_torque = peak(tr.tau_static);
  r.peak_inertial_torque = peak(tr.tau_inertial);
  r.rms_static_torque = rms(tr.tau_static, h, rule, tf);
  r.rms_inertial_torque = rms(tr.tau_inertial, h, rule, tf);
  r.E_signed = integrate_rows(joint_power(tr.tau, tr.qd, PowerModel::signed_power), h, rule).sum();
  r.delta_T = tr.kinetic_end - tr.kinetic_start;
  r.delta_V = tr.potential_end - tr.potential_start;
  r.energy_balance_residual = r.E_signed - (r.delta_T + r.delta_V);
  return r;
}

}  // namespace dhgen
