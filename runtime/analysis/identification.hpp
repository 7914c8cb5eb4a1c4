// Identification of the base inertial parameters from measured motions (docs/methods.md §8):
// the base regressor Y_b stacked over the samples, W pi_b = tau, solved by least squares, with
// the standard deviation of every estimate (Gautier & Khalil's weighting-free form: the residual
// variance times the diagonal of (W^T W)^-1) and the condition number of W.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "base_parameters.hpp"
#include "kernels.hpp"
#include "kernels/numeric_reference.hpp"

namespace dhgen {

/// One measured state and the joint torques (or forces) there.
struct MotionSample {
  Eigen::VectorXd q, qd, qdd, tau;
  int line = 0;  // of the samples file (0: not from a file)
};

/// The column names of a samples file for an arm of `dof` joints, in their documented order:
/// q1..qn, qd1..qdn, qdd1..qddn, tau1..taun.
std::vector<std::string> sample_columns(int dof);

/// Reads a samples file: a header naming every column of sample_columns once (in any order, no
/// others), then one sample per line; blank lines and lines starting with '#' are skipped.
/// Throws std::runtime_error "FILE:LINE:COLUMN: what" (COLUMN the 1-based character position of
/// the field) for an unknown, repeated or missing column, a row with the wrong number of fields,
/// a field that is not a finite number, a line longer than 64 KiB and a NUL byte, and
/// "FILE: what" for a file that is not a regular file (a FIFO, a device: it could block or
/// never end) or is larger than 256 MiB. Echoed text is escaped and cut short.
std::vector<MotionSample> read_samples(const std::string& path, int dof);

struct Identification {
  BaseParameters base;             // at the kernels' parameter values
  std::vector<std::string> names;  // each base parameter as its sum of standard ones
  Eigen::VectorXd estimate;        // pi_b, least squares (b)
  Eigen::VectorXd sigma;           // standard deviation of each estimate (b)
  Eigen::VectorXd model;           // pi_b of the kernels' own model, for comparison (b)
  double condition = 0;            // 2-norm condition number of the stacked W (n samples x b)
  double residual_rms = 0;         // of tau - W pi_b, N m (or N)
  int equations = 0;               // rows of W
};

/// Estimates the base parameters of `kernels`' arm from `samples` (docs/methods.md §8).
/// Throws std::runtime_error when a sample's regressor or torques are not finite (naming its
/// line), when there are fewer equations than base parameters plus one,
/// when W is numerically rank-deficient (condition number above 1e12: the motions do not
/// excite every base parameter), or when the base parameters found at the kernels' values
/// are not those its regressor_base holds.
/// The motors (rotor inertia and friction, docs/methods.md §4) are not identified: their torque
/// from `motors` (the model's values) is taken off each sample's tau first.
Identification identify(const Kernels& kernels, const std::vector<MotionSample>& samples,
                        const NumericModel& motors);

}  // namespace dhgen
