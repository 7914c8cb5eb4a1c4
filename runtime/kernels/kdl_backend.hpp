// The Orocos KDL peer: the kernel interface computed by an independent library
// (docs/design.md, Data flow), so `dhgen compare` can hold the generated kernels and the
// numeric reference against code dhgen did not write.
//
// The model becomes a KDL::Chain with one segment per DH row, built so that the tip of
// segment i is the frame row i ends in (docs/methods.md §1). KDL conventions this relies on,
// read from KDL 1.5.1's sources:
//  - Segment::pose(q) = joint.pose(q) * f_tip, and the constructor stores
//    joint.pose(0)^-1 * f_tip: the f_tip passed in is the row's transform at q = 0.
//  - A segment's RigidBodyInertia is expressed in its tip frame with the tip origin as
//    reference point (ChainIdSolver_RNE multiplies it by tip-frame twists);
//    RigidBodyInertia(m, c, Ic) takes the COM c from that origin and Ic about the COM.
//  - Jacobians (ChainJntToJacSolver, ChainJntToJacDotSolver in its HYBRID
//    representation) have the end point as reference point and base-frame axes, rows
//    0..2 linear and 3..5 angular: the layout of Kernels::jacobian_geometric.
//  - The gravity vector given to ChainDynParam and ChainIdSolver_RNE is the gravitational
//    acceleration, e.g. (0, 0, -9.81); JntToGravity returns g(q) = dV/dq.
//
//  - A joint's rotor inertia G^2 Jm (docs/methods.md §4) is KDL's joint inertia, which
//    ChainDynParam::JntToMass adds to M's diagonal and ChainIdSolver_RNE (1.5.1) adds times qdd
//    to the joint torque.
//
// Thread safety: none. KDL's solvers keep mutable work data (and RotAxis joints cache
// their last pose), so a KdlKernels object, although its kernels are const, must not be
// used from two threads at once. Give each thread its own object.
#pragma once

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainfksolvervel_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntarrayvel.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <string>
#include <vector>

#include "kernels.hpp"
#include "kernels/numeric_reference.hpp"
#include "model.hpp"

namespace dhgen {

class KdlKernels : public Kernels {
 public:
  /// Builds the chain and its solvers once. Throws std::runtime_error naming the reason
  /// when can_represent(model) is false.
  /// `lower`, `upper`: the joint limits inverse_kinematics keeps its solutions within (n
  /// each; empty: none).
  explicit KdlKernels(const NumericModel& model, std::vector<double> lower = {},
                      std::vector<double> upper = {});
  // KDL's solvers hold references to chain_: the object cannot be copied or moved.
  KdlKernels(const KdlKernels&) = delete;
  KdlKernels& operator=(const KdlKernels&) = delete;

  /// Whether KDL can hold `model`; if not and `why` is given, says why. Standard and
  /// modified DH, revolute, prismatic and fixed rows are all representable; rejected are
  /// models without a joint variable, non-finite values, a dof field that disagrees with
  /// the rows, and task rows other than 0, 1, 2.
  static bool can_represent(const NumericModel& model, std::string* why = nullptr);

  std::string backend() const override { return "kdl"; }
  /// KDL's solvers keep mutable work data: one thread at a time.
  bool thread_safe() const override { return false; }
  int dof() const override { return dof_; }
  int task_rows() const override { return static_cast<int>(task_.size()); }
  int frame_count() const override { return static_cast<int>(chain_.getNrOfSegments()); }
  /// Found from this backend's own regressor at the model's values (base_parameters.hpp).
  const std::vector<int>& base_columns() const override { return base_columns_; }

  // Every kernel of the table (DHGEN_KERNELS; kernels.hpp says what each computes). How KDL
  // gives those it has no solver for:
  // - coriolis: Christoffel C(q, qd), n x n (docs/methods.md §4). KDL gives only the vector
  //   c(v) = C(q, v) v; since the Christoffel symbols are symmetric in their two velocity
  //   indices, c is a quadratic form whose polarisation recovers C exactly: column j of C is
  //   [c(qd + s e_j) - c(qd - s e_j)] / (4 s) for any s > 0 (s = |qd|_inf here).
  //   Costs 2n RNE passes.
  // - kinetic_energy: T = 1/2 sum_i (twist_i . I_i twist_i), from the segment twists of
  //   ChainFkSolverVel_recursive and the segment inertias.
  // - friction: KDL has no friction model: this is the numeric reference's joint_friction,
  //   which inverse_dynamics adds to KDL's torques, so that KDL is held to the rigid-body part
  //   and the rotor inertia only (`dhgen compare` leaves this kernel out of KDL's errors).
  // - forward_dynamics: ChainFdSolver_RNE (KDL's M from ChainDynParam, its bias from
  //   ChainIdSolver_RNE, its own LDL^T); NaN entries where M is singular, as kernels.hpp
  //   documents.
  // - mass_matrix_inverse: KDL's M (ChainDynParam::JntToMass) inverted by solve_mass_matrix:
  //   KDL has no M^-1.
  // - inverse_dynamics_derivatives: not available: KDL has no derivatives of the dynamics
  //   (throws std::logic_error; provides() says so).
  // - regressor: Y (docs/methods.md §8) from KDL's RNE on a copy of the chain whose only
  //   inertia is, in turn, the unit body of each standard parameter (KDL's RigidBodyInertia is
  //   linear in m, h and I, and the RNE in the inertias): 10 n RNE passes.
  // - jacobian_hessian, manipulability_gradient: from KDL's J and J̇ (ChainJntToJacDotSolver at
  //   qd = e_k gives dJ/dq_k), w differentiated on dual numbers (kernels/jacobian_derivatives.hpp).
#define DHGEN_OVERRIDE_KERNEL(name, inputs, ...) void name(DHGEN_ARGS_##inputs) const override;
  DHGEN_KERNELS(DHGEN_OVERRIDE_KERNEL)
#undef DHGEN_OVERRIDE_KERNEL
  bool provides(std::size_t index) const override;

  /// Every solution of a pose of a six-joint arm by ChainIkSolverPos_LMA from ik_seeds
  /// deterministic seeds (the middle of the limits, then uniform draws within them), each end
  /// polished by Newton steps with KDL's Jacobian (KDL's diff() rounds rotations below 1e-6
  /// rad to zero, where LMA stops): the converged ends (position and rotation errors <= 1e-10) within the limits, revolute joints
  /// in (-pi, pi] or a turn from it, distinct (1e-6, modulo a turn), at most 8, flags 0 (no
  /// branch labels). None: DHGEN_IK_UNREACHABLE and the least position error reached (m).
  bool has_inverse_kinematics() const override;
  std::string ik_structure() const override;
  void inverse_kinematics(const double* pose, const double* free_joints, double* solutions,
                          int* out_count, int* flags) const override;
  static constexpr int ik_seeds = 64;  // as dhgen ik's numeric search

  /// C(q, qd) qd as KDL computes it (ChainDynParam::JntToCoriolis), n. One RNE pass.
  void coriolis_vector(const double* q, const double* qd, double* out) const;

 private:
  void set_q(const double* q) const;
  void set_qd(const double* qd) const;
  void update_frames(const double* q) const;
  Eigen::Matrix<double, 6, 1> polish(const KDL::Frame& goal, KDL::JntArray& q) const;

  NumericModel model_;  // for the friction KDL does not model
  std::vector<double> lower_, upper_;  // joint limits (inverse_kinematics)
  std::vector<bool> revolute_;
  int dof_;
  std::vector<int> task_;
  KDL::Vector gravity_;  // gravitational acceleration, base frame, m/s^2
  KDL::Chain chain_;     // declared before the solvers, which keep a reference to it

  mutable KDL::ChainFkSolverPos_recursive fk_solver_;
  mutable KDL::ChainFkSolverVel_recursive fk_vel_solver_;
  mutable KDL::ChainJntToJacSolver jac_solver_;
  mutable KDL::ChainJntToJacDotSolver jac_dot_solver_;
  mutable KDL::ChainDynParam dyn_param_;
  mutable KDL::ChainIdSolver_RNE id_solver_;
  mutable KDL::ChainFdSolver_RNE fd_solver_;
  // The regressor's chain (all inertias zero but one) and its solver; the segment and the
  // unit bodies of the ten standard parameters, in the segment's frame, for each joint.
  mutable KDL::Chain unit_chain_;
  mutable KDL::ChainIdSolver_RNE unit_solver_;
  std::vector<std::pair<int, std::vector<KDL::RigidBodyInertia>>> unit_bodies_;
  std::vector<int> base_columns_;

  // Work data sized once, so the kernels do not allocate.
  mutable KDL::JntArrayVel state_;  // q and qd
  mutable KDL::JntArray qdd_, torque_, torque_minus_, velocity_;
  mutable Eigen::MatrixXd regressor_;
  mutable KDL::Jacobian jac_;
  mutable KDL::JntSpaceInertiaMatrix mass_;
  const Eigen::MatrixXd identity_;  // n x n, the right-hand side of M^-1
  mutable std::vector<KDL::Frame> frames_;
  mutable std::vector<KDL::FrameVel> frame_vels_;
  const KDL::Wrenches no_external_wrenches_;
};

}  // namespace dhgen
