// The kernel interface: the spine of dhgen (docs/design.md, Data flow).
//
// Two implementations hold the same quantities: the generated kernels (closed forms emitted
// by the generator) and the numeric reference model (computed directly from the DH rows).
// Every analysis runs on either, and `dhgen compare` holds them against each other.
//
// Conventions for every kernel:
//  - n = dof() joint variables, m = task_rows() task rows, L = frame_count() DH rows.
//  - Inputs first (q, qd, qdd: n each, rad or m, and their rates), then one output pointer
//    to caller-owned storage of the documented size. Kernels never allocate.
//  - Matrices are stored column-major (Eigen's default), vectors as plain arrays.
//  - Everything is expressed in the base frame unless a comment says otherwise.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace dhgen {

/// Names of the kernels, as in the emitted C++ and in `dhgen generate --json`.
inline const std::vector<std::string>& kernel_names() {
  static const std::vector<std::string> names = {
      "fk",       "frames",  "jacobian",         "jacobian_geometric", "jacobian_dot",
      "mass_matrix", "coriolis", "gravity", "inverse_dynamics", "kinetic_energy",
      "potential_energy"};
  return names;
}

class Kernels {
 public:
  virtual ~Kernels() = default;

  virtual std::string backend() const = 0;  // "generated", "numeric", "kdl"
  virtual int dof() const = 0;
  virtual int task_rows() const = 0;
  virtual int frame_count() const = 0;

  /// End point (origin of the last DH frame): out[0..2] = position (m),
  /// out[3..11] = orientation P_n, 3x3 column-major.
  virtual void fk(const double* q, double* out) const = 0;
  /// Every DH frame after row i (i = 1..L): out[12 (i-1) ...] = position (3) then
  /// rotation (9, column-major). Size 12 L.
  virtual void frames(const double* q, double* out) const = 0;
  /// Task-row position Jacobian du/dq, m x n.
  virtual void jacobian(const double* q, double* out) const = 0;
  /// Geometric Jacobian of the end point, 6 x n: rows 0..2 linear velocity, 3..5 angular.
  virtual void jacobian_geometric(const double* q, double* out) const = 0;
  /// Time derivative of the task-row Jacobian, sum_j dJ/dq_j qd_j, m x n.
  virtual void jacobian_dot(const double* q, const double* qd, double* out) const = 0;
  /// Joint-space inertia matrix M(q), n x n (kg m^2, kg m, kg).
  virtual void mass_matrix(const double* q, double* out) const = 0;
  /// Coriolis/centrifugal matrix C(q, qd) in Christoffel form (docs/methods.md §4), n x n.
  virtual void coriolis(const double* q, const double* qd, double* out) const = 0;
  /// Gravity torque g(q) = dV/dq, n (N m or N).
  virtual void gravity(const double* q, double* out) const = 0;
  /// tau = M qdd + C qd + g, n.
  virtual void inverse_dynamics(const double* q, const double* qd, const double* qdd,
                                double* out) const = 0;
  /// Kinetic energy T (J), 1.
  virtual void kinetic_energy(const double* q, const double* qd, double* out) const = 0;
  /// Potential energy V = -sum m_i g^T r_i (J), 1.
  virtual void potential_energy(const double* q, double* out) const = 0;

  // Convenience wrappers for analyses (these allocate their results; the kernels do not).
  Eigen::VectorXd position(const Eigen::VectorXd& q) const;
  Eigen::Matrix3d orientation(const Eigen::VectorXd& q) const;
  Eigen::MatrixXd J(const Eigen::VectorXd& q) const;
  Eigen::MatrixXd Jgeo(const Eigen::VectorXd& q) const;
  Eigen::MatrixXd Jdot(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  Eigen::MatrixXd M(const Eigen::VectorXd& q) const;
  Eigen::MatrixXd C(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  Eigen::VectorXd g(const Eigen::VectorXd& q) const;
  Eigen::VectorXd tau(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                      const Eigen::VectorXd& qdd) const;
  double T(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const;
  double V(const Eigen::VectorXd& q) const;
};

}  // namespace dhgen
