// Power and mechanical energy along a sampled trajectory (docs/methods.md §7).
//
// Joint power p_j = τ_j q̇_j; the power model decides what a joint draws from it:
//   abs      |p_j|        (the thesis's: negative power is still spent; the default)
//   signed   p_j          (full regeneration)
//   positive max(p_j, 0)  (no regeneration)
// E_j = ∫ model(p_j) dt by composite Simpson h/3 [f0 + 4 Σ_odd + 2 Σ_even + f_N] (trapezoid
// for comparison), E = Σ E_j. The signed energy must equal ΔT + ΔV + W_f (work–energy theorem
// for τ = M q̈ + C q̇ + g + τ_f, W_f = ∫ τ_f · q̇ dt >= 0 the energy the motors' friction
// dissipates, docs/methods.md §7): the difference is reported as the energy balance residual. With a
// reduced joint selection only the moving joints count (the fixed ones do no work).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "analysis/trajectory.hpp"

namespace dhgen {

enum class PowerModel { abs, signed_power, positive };
const char* to_string(PowerModel model);  // "abs", "signed", "positive"
std::optional<PowerModel> parse_power_model(const std::string& name);

enum class Quadrature { simpson, trapezoid };
const char* to_string(Quadrature rule);  // "simpson", "trapezoid"

/// Composite Simpson's rule over f(t_0) ... f(t_N), equally spaced by h; N = f.size() − 1 must
/// be even and >= 2 (std::invalid_argument otherwise). Exact for cubics, O(h⁴).
double simpson(const Eigen::Ref<const Eigen::VectorXd>& f, double h);
/// Composite trapezoid rule, N >= 1. O(h²).
double trapezoid(const Eigen::Ref<const Eigen::VectorXd>& f, double h);
double integrate(const Eigen::Ref<const Eigen::VectorXd>& f, double h, Quadrature rule);

/// model(τ_j q̇_j) per joint and sample: k x (N + 1).
Eigen::MatrixXd joint_power(const Eigen::MatrixXd& tau, const Eigen::MatrixXd& qd,
                            PowerModel model);
/// Running trapezoid integral of f, 0 at the first sample (for plots; its last value differs
/// from simpson(f, h) by the rules' difference).
Eigen::VectorXd cumulative_integral(const Eigen::Ref<const Eigen::VectorXd>& f, double h);

struct EnergyOptions {
  PowerModel power = PowerModel::abs;
  Quadrature quadrature = Quadrature::simpson;
};

struct EnergyReport {
  PowerModel power = PowerModel::abs;
  Quadrature quadrature = Quadrature::simpson;
  int samples = 0;          // N
  Eigen::VectorXd E_joint;  // per moving joint (J)
  double E = 0;             // Σ E_joint
  // The same power model applied to the two parts of τ alone (with abs they do not add up to E).
  Eigen::VectorXd E_static_joint, E_inertial_joint;
  // Averages over the motion, (1/tf) ∫ ... dt (docs/methods.md §7).
  double kappa_r_mean = 0;    // κ̄_r
  double kappa_a_r_mean = 0;  // κ̄^a_r
  double omega_mean = 0;      // ω̄ = mean ‖q̇‖ (rad/s)
  double alpha_mean = 0;      // ᾱ = mean ‖q̈‖ (rad/s²)
  // The thesis's tables 6.2/6.4 print κ̄ = 1/κ̄_r and κ̄^a = 1/κ̄^a_r beside them (0 when the
  // mean is 0).
  double kappa_mean = 0, kappa_a_mean = 0;
  // Peaks over the samples.
  double peak_power = 0;                                   // max_t Σ_j model(p_j) (W)
  Eigen::VectorXd peak_power_joint;                        // max_t model(p_j) (W)
  Eigen::VectorXd peak_torque;                             // max_t |τ_j|
  Eigen::VectorXd peak_static_torque;                      // max_t |g_j(q)|
  Eigen::VectorXd peak_inertial_torque;                    // max_t |(M q̈ + C q̇)_j|
  Eigen::VectorXd rms_static_torque, rms_inertial_torque;  // sqrt((1/tf) ∫ τ² dt)
  // Friction loss W_f = ∫ τ_f · q̇ dt (J), per moving joint and in all; part of E_signed.
  Eigen::VectorXd friction_loss_joint;
  double friction_loss = 0;
  // Work–energy balance: E_signed (the signed model's E, by the same rule) vs ΔT + ΔV + W_f.
  double E_signed = 0, delta_T = 0, delta_V = 0;
  double energy_balance_residual = 0;  // E_signed − (ΔT + ΔV + W_f) (J)
};

/// Energy, averages, peaks and balance of `trajectory`.
EnergyReport energy(const Trajectory& trajectory, const EnergyOptions& options = {});

}  // namespace dhgen
