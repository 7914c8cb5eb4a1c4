#include "kernels.hpp"

namespace dhgen {

Eigen::VectorXd Kernels::position(const Eigen::VectorXd& q) const {
  double out[12];
  fk(q.data(), out);
  return Eigen::Vector3d(out[0], out[1], out[2]);
}

Eigen::Matrix3d Kernels::orientation(const Eigen::VectorXd& q) const {
  double out[12];
  fk(q.data(), out);
  return Eigen::Map<const Eigen::Matrix3d>(out + 3);
}

Eigen::MatrixXd Kernels::J(const Eigen::VectorXd& q) const {
  Eigen::MatrixXd out(task_rows(), dof());
  jacobian(q.data(), out.data());
  return out;
}

Eigen::MatrixXd Kernels::Jgeo(const Eigen::VectorXd& q) const {
  Eigen::MatrixXd out(6, dof());
  jacobian_geometric(q.data(), out.data());
  return out;
}

Eigen::MatrixXd Kernels::Jdot(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  Eigen::MatrixXd out(task_rows(), dof());
  jacobian_dot(q.data(), qd.data(), out.data());
  return out;
}

Eigen::MatrixXd Kernels::M(const Eigen::VectorXd& q) const {
  Eigen::MatrixXd out(dof(), dof());
  mass_matrix(q.data(), out.data());
  return out;
}

Eigen::MatrixXd Kernels::C(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  Eigen::MatrixXd out(dof(), dof());
  coriolis(q.data(), qd.data(), out.data());
  return out;
}

Eigen::VectorXd Kernels::g(const Eigen::VectorXd& q) const {
  Eigen::VectorXd out(dof());
  gravity(q.data(), out.data());
  return out;
}

Eigen::VectorXd Kernels::tau(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                             const Eigen::VectorXd& qdd) const {
  Eigen::VectorXd out(dof());
  inverse_dynamics(q.data(), qd.data(), qdd.data(), out.data());
  return out;
}

double Kernels::T(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) const {
  double out = 0.0;
  kinetic_energy(q.data(), qd.data(), &out);
  return out;
}

double Kernels::V(const Eigen::VectorXd& q) const {
  double out = 0.0;
  potential_energy(q.data(), &out);
  return out;
}

}  // namespace dhgen
