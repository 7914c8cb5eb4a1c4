// `dhgen compare`: the generated kernels held against the numeric reference and KDL at
// random states — relative errors, identities, and time per call, measured side by side.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "model.hpp"

namespace dhgen {

struct KernelComparison {
  std::string kernel;                  // as in kernel_names()
  std::map<std::string, double> error;  // backend -> max relative error vs generated
  std::map<std::string, double> ns;     // backend -> median time per call, ns
};

struct Comparison {
  std::string robot;
  int samples = 0;
  std::vector<std::string> backends;  // "generated" first
  std::vector<KernelComparison> kernels;
  // Identities on the generated kernels, worst over the samples (relative).
  double symmetry_error = 0;           // |M - M^T| / |M|
  double min_mass_eigenvalue = 0;      // > 0: M positive definite
  double skew_error = 0;               // |S + S^T| / |S|, S = Mdot - 2C (Mdot by differences)
  double lagrange_error = 0;           // |tau - (M qdd + C qd + g)| / |tau|
};

class Kernels;

/// The first of fk and M on which `a` and `b` differ at `q` by more than `rtol` relative to
/// the larger (a cheap check that two backends hold the same model), e.g. "M: relative
/// difference 3e-05"; empty when they agree.
std::string disagreement(const Kernels& a, const Kernels& b, const Eigen::VectorXd& q,
                         double rtol = 1e-8);

/// Compares every kernel at `samples` random states (joint values in [-pi, pi], rates in
/// [-2, 2], accelerations in [-5, 5], from `seed`). KDL is included when it can hold the model.
Comparison compare_backends(const Model& model, int samples, unsigned seed = 1);

}  // namespace dhgen
