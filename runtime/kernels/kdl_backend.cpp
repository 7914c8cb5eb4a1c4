#include "kernels/kdl_backend.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "base_parameters.hpp"
#include "kernels/jacobian_derivatives.hpp"
#include "kernels/mass_matrix_solve.hpp"

namespace dhgen {

namespace {

KDL::Vector to_kdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

/// Position (3) then rotation (9, column-major): the layout of Kernels::fk and frames.
void store_frame(const KDL::Frame& f, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = f.p(i);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) out[3 + 3 * c + r] = f.M(r, c);
}

/// KDL solvers report failure by a non-zero status; with the sizes fixed at construction
/// that means a broken invariant, not bad input.
void check(int status, const char* solver) {
  if (status != 0)
    throw std::runtime_error(std::string("kdl backend: ") + solver + " failed with status " +
                             std::to_string(status));
}

bool finite(const NumericLink& link) {
  return std::isfinite(link.a) && std::isfinite(link.alpha) && std::isfinite(link.d) &&
         std::isfinite(link.theta) && std::isfinite(link.mass) && link.com.allFinite() &&
         link.inertia.allFinite();
}

/// Empty when KDL can hold `model`, else the reason.
std::string unrepresentable_reason(const NumericModel& model) {
  if (model.links.empty()) return "the model has no DH rows";
  int joints = 0;
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    if (!finite(model.links[i])) return "row " + std::to_string(i + 1) + " has a non-finite value";
    if (model.links[i].joint != JointType::fixed) ++joints;
  }
  if (joints == 0) return "the model has no joint variable";
  if (model.dof != joints)
    return "dof is " + std::to_string(model.dof) + " but the rows have " + std::to_string(joints) +
           " joint variables";
  if (!model.gravity.allFinite()) return "gravity has a non-finite component";
  for (int row : model.task)
    if (row < 0 || row > 5)
      return "task row " + std::to_string(row) + " is not 0 to 5 (x, y, z, wx, wy, wz)";
  return "";
}

/// The link's inertial data in its own frame, which is the segment's tip frame.
KDL::RigidBodyInertia link_inertia(const NumericLink& link) {
  const Eigen::Matrix3d& I = link.inertia;
  return KDL::RigidBodyInertia(
      link.mass, to_kdl(link.com),
      KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
}

/// The joint inertia KDL adds to M's diagonal: the motor's G^2 Jm.
double rotor_inertia(const NumericLink& link) { return link.G * link.G * link.Jm; }

/// Standard DH, T = Rz(theta) Tz(d) Tx(a) Rx(alpha) (docs/methods.md §1): the joint acts about
/// or along the root z axis, first, as in a KDL segment. f_tip is the row at q = 0.
KDL::Segment standard_segment(const NumericLink& link) {
  const KDL::Joint joint(link.joint == JointType::revolute    ? KDL::Joint::RotZ
                         : link.joint == JointType::prismatic ? KDL::Joint::TransZ
                                                              : KDL::Joint::Fixed,
                         1.0, 0.0, rotor_inertia(link));
  return KDL::Segment(joint, KDL::Frame::DH(link.a, link.alpha, link.d, link.theta),
                      link_inertia(link));
}

/// Modified DH, T = Rx(alpha) Tx(a) Rz(theta) Tz(d): the joint comes after Rx Tx. Since
/// Rx(alpha) Rz(q) = Rot(Rx(alpha) z, q) Rx(alpha), that is a joint about (or along) the
/// axis (0, -sin alpha, cos alpha) through (a, 0, 0) of the root frame, so one segment
/// per row still ends in the row's frame and carries the link's inertia unchanged.
KDL::Segment modified_segment(const NumericLink& link) {
  const KDL::Frame at_zero = KDL::Frame::DH_Craig1989(link.a, link.alpha, link.d, link.theta);
  if (link.joint == JointType::fixed)
    return KDL::Segment(KDL::Joint(KDL::Joint::Fixed), at_zero, link_inertia(link));
  const KDL::Vector origin(link.a, 0.0, 0.0);
  const KDL::Vector axis(0.0, -std::sin(link.alpha), std::cos(link.alpha));
  const KDL::Joint joint(
      origin, axis,
      link.joint == JointType::revolute ? KDL::Joint::RotAxis : KDL::Joint::TransAxis, 1.0, 0.0,
      rotor_inertia(link));
  return KDL::Segment(joint, at_zero, link_inertia(link));
}

KDL::Chain build_chain(const NumericModel& model) {
  const std::string reason = unrepresentable_reason(model);
  if (!reason.empty())
    throw std::runtime_error("kdl backend cannot represent model '" + model.name + "': " + reason);
  KDL::Chain chain;
  for (const NumericLink& link : model.links)
    chain.addSegment(model.convention == Convention::standard ? standard_segment(link)
                                                              : modified_segment(link));
  return chain;
}

/// The chain with every inertia zero, the motors' rotor inertias too (the regressor holds
/// the links alone, docs/methods.md §8).
KDL::Chain massless(NumericModel model) {
  for (NumericLink& link : model.links) link.Jm = 0;
  KDL::Chain chain = build_chain(model);
  for (KDL::Segment& s : chain.segments) s.setInertia(KDL::RigidBodyInertia::Zero());
  return chain;
}

/// Standard parameter p (base_parameters.hpp) at unit value, the others zero, as a
/// RigidBodyInertia about the joint frame's origin. RigidBodyInertia(m, c, Ic) has the first
/// moment m c and the inertia Ic + m (|c|^2 1 - c c^T) about the origin, so a first moment
/// alone is a unit mass at e_i less a unit mass at the origin and less e_i's point inertia.
KDL::RigidBodyInertia unit_body(int p) {
  using KDL::RigidBodyInertia;
  using KDL::RotationalInertia;
  if (p == 0) return RigidBodyInertia(1.0);
  if (p <= 3) {
    KDL::Vector e = KDL::Vector::Zero();
    e(p - 1) = 1;
    double d[3] = {1, 1, 1};
    d[p - 1] = 0;
    return RigidBodyInertia(1.0, e) + (-1.0) * RigidBodyInertia(1.0) +
           (-1.0) * RigidBodyInertia(0.0, KDL::Vector::Zero(), RotationalInertia(d[0], d[1], d[2]));
  }
  static const int r[] = {0, 0, 0, 1, 1, 2}, c[] = {0, 1, 2, 1, 2, 2};
  double I[3][3] = {};
  I[r[p - 4]][c[p - 4]] = I[c[p - 4]][r[p - 4]] = 1;
  return RigidBodyInertia(0.0, KDL::Vector::Zero(),
                          RotationalInertia(I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]));
}

/// For each joint row: its segment and the unit bodies of its body's ten standard parameters in
/// the segment's (the row's) frame. The joint frame (docs/methods.md §8) is, in standard DH,
/// Rot_x(-alpha) at (-a, 0, 0) of the row's frame, in modified DH the row's frame itself.
std::vector<std::pair<int, std::vector<KDL::RigidBodyInertia>>> unit_bodies(
    const NumericModel& model) {
  std::vector<std::pair<int, std::vector<KDL::RigidBodyInertia>>> out;
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    const NumericLink& link = model.links[i];
    if (link.joint == JointType::fixed) continue;
    const KDL::Frame joint = model.convention == Convention::standard
                                 ? KDL::Frame(KDL::Rotation::RotX(-link.alpha),
                                              KDL::Vector(-link.a, 0, 0))
                                 : KDL::Frame::Identity();
    std::vector<KDL::RigidBodyInertia> units;
    for (int p = 0; p < parameters_per_body; ++p) units.push_back(joint * unit_body(p));
    out.push_back({static_cast<int>(i), units});
  }
  return out;
}

}  // namespace

bool KdlKernels::can_represent(const NumericModel& model, std::string* why) {
  const std::string reason = unrepresentable_reason(model);
  if (why) *why = reason;
  return reason.empty();
}

KdlKernels::KdlKernels(const NumericModel& model, std::vector<double> lower,
                       std::vector<double> upper)
    : model_(model),
      lower_(std::move(lower)),
      upper_(std::move(upper)),
      dof_(model.dof),
      task_(model.task),
      gravity_(to_kdl(model.gravity)),
      chain_(build_chain(model)),
      fk_solver_(chain_),
      fk_vel_solver_(chain_),
      jac_solver_(chain_),
      jac_dot_solver_(chain_),
      dyn_param_(chain_, gravity_),
      id_solver_(chain_, gravity_),
      fd_solver_(chain_, gravity_),
      unit_chain_(massless(model)),
      unit_solver_(unit_chain_, gravity_),
      unit_bodies_(unit_bodies(model)),
      state_(dof_),
      qdd_(dof_),
      torque_(dof_),
      torque_minus_(dof_),
      velocity_(dof_),
      regressor_(dof_, parameters_per_body * dof_),
      jac_(dof_),
      mass_(dof_),
      identity_(Eigen::MatrixXd::Identity(dof_, dof_)),
      frames_(chain_.getNrOfSegments()),
      frame_vels_(chain_.getNrOfSegments()),
      no_external_wrenches_(chain_.getNrOfSegments(), KDL::Wrench::Zero()) {
  require_joint_count(model.name, model.dof);
  if (lower_.empty()) lower_.assign(dof_, -std::numeric_limits<double>::infinity());
  if (upper_.empty()) upper_.assign(dof_, std::numeric_limits<double>::infinity());
  if (static_cast<int>(lower_.size()) != dof_ || static_cast<int>(upper_.size()) != dof_)
    throw std::invalid_argument("joint limits: expected " + std::to_string(dof_) + " each");
  for (const NumericLink& link : model.links)
    if (link.joint != JointType::fixed) revolute_.push_back(link.joint == JointType::revolute);
  jac_dot_solver_.setHybridRepresentation();
  const auto regressor = [this](const double* q, const double* qd, const double* qdd, double* Y) {
    KdlKernels::regressor(q, qd, qdd, Y);
  };
  base_columns_ = find_base_parameters(regressor, dof_).columns;
}

void KdlKernels::set_q(const double* q) const {
  state_.q.data = Eigen::Map<const Eigen::VectorXd>(q, dof_);
}

void KdlKernels::set_qd(const double* qd) const {
  state_.qdot.data = Eigen::Map<const Eigen::VectorXd>(qd, dof_);
}

void KdlKernels::update_frames(const double* q) const {
  set_q(q);
  check(fk_solver_.JntToCart(state_.q, frames_), "ChainFkSolverPos_recursive");
}

void KdlKernels::fk(const double* q, double* out) const {
  set_q(q);
  KDL::Frame end;
  check(fk_solver_.JntToCart(state_.q, end), "ChainFkSolverPos_recursive");
  store_frame(end, out);
}

void KdlKernels::frames(const double* q, double* out) const {
  update_frames(q);
  for (std::size_t i = 0; i < frames_.size(); ++i) store_frame(frames_[i], out + 12 * i);
}

void KdlKernels::jacobian_geometric(const double* q, double* out) const {
  set_q(q);
  check(jac_solver_.JntToJac(state_.q, jac_), "ChainJntToJacSolver");
  Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic>>(out, 6, dof_) = jac_.data;
}

void KdlKernels::jacobian(const double* q, double* out) const {
  set_q(q);
  check(jac_solver_.JntToJac(state_.q, jac_), "ChainJntToJacSolver");
  const int m = task_rows();
  for (int c = 0; c < dof_; ++c)
    for (int r = 0; r < m; ++r) out[r + m * c] = jac_(task_[r], c);
}

void KdlKernels::jacobian_dot(const double* q, const double* qd, double* out) const {
  set_q(q);
  set_qd(qd);
  check(jac_dot_solver_.JntToJacDot(state_, jac_), "ChainJntToJacDotSolver");
  const int m = task_rows();
  for (int c = 0; c < dof_; ++c)
    for (int r = 0; r < m; ++r) out[r + m * c] = jac_(task_[r], c);
}

void KdlKernels::mass_matrix(const double* q, double* out) const {
  set_q(q);
  check(dyn_param_.JntToMass(state_.q, mass_), "ChainDynParam::JntToMass");
  Eigen::Map<Eigen::MatrixXd>(out, dof_, dof_) = mass_.data;
}

void KdlKernels::coriolis_vector(const double* q, const double* qd, double* out) const {
  set_q(q);
  set_qd(qd);
  check(dyn_param_.JntToCoriolis(state_.q, state_.qdot, torque_), "ChainDynParam::JntToCoriolis");
  Eigen::Map<Eigen::VectorXd>(out, dof_) = torque_.data;
}

void KdlKernels::coriolis(const double* q, const double* qd, double* out) const {
  set_q(q);
  const Eigen::Map<const Eigen::VectorXd> v(qd, dof_);
  Eigen::Map<Eigen::MatrixXd> C(out, dof_, dof_);
  const double s = v.cwiseAbs().maxCoeff();
  if (s == 0.0) {
    C.setZero();
    return;
  }
  for (int j = 0; j < dof_; ++j) {
    velocity_.data = v;
    velocity_(j) += s;
    check(dyn_param_.JntToCoriolis(state_.q, velocity_, torque_), "ChainDynParam::JntToCoriolis");
    velocity_(j) = v[j] - s;
    check(dyn_param_.JntToCoriolis(state_.q, velocity_, torque_minus_),
          "ChainDynParam::JntToCoriolis");
    C.col(j) = (torque_.data - torque_minus_.data) / (4.0 * s);
  }
}

void KdlKernels::gravity(const double* q, double* out) const {
  set_q(q);
  check(dyn_param_.JntToGravity(state_.q, torque_), "ChainDynParam::JntToGravity");
  Eigen::Map<Eigen::VectorXd>(out, dof_) = torque_.data;
}

void KdlKernels::inverse_dynamics(const double* q, const double* qd, const double* qdd,
                                  double* out) const {
  set_q(q);
  set_qd(qd);
  qdd_.data = Eigen::Map<const Eigen::VectorXd>(qdd, dof_);
  check(id_solver_.CartToJnt(state_.q, state_.qdot, qdd_, no_external_wrenches_, torque_),
        "ChainIdSolver_RNE");
  joint_friction(model_, qd, out);
  Eigen::Map<Eigen::VectorXd>(out, dof_) += torque_.data;
}

void KdlKernels::friction(const double*, const double* qd, double* out) const {
  joint_friction(model_, qd, out);
}

void KdlKernels::kinetic_energy(const double* q, const double* qd, double* out) const {
  set_q(q);
  set_qd(qd);
  check(fk_vel_solver_.JntToCart(state_, frame_vels_), "ChainFkSolverVel_recursive");
  double twice_t = 0.0;
  for (std::size_t i = 0; i < frame_vels_.size(); ++i) {
    // The segment twist in its tip frame, tip origin as reference point: the frame and
    // point its RigidBodyInertia is expressed in.
    const KDL::Twist twist = frame_vels_[i].GetFrame().M.Inverse(frame_vels_[i].GetTwist());
    twice_t += KDL::dot(twist, chain_.getSegment(i).getInertia() * twist);
  }
  // The rotors: KDL's joint inertia times qd^2.
  for (unsigned int i = 0, j = 0; i < chain_.getNrOfSegments(); ++i)
    if (chain_.getSegment(i).getJoint().getType() != KDL::Joint::Fixed) {
      twice_t += chain_.getSegment(i).getJoint().getInertia() * qd[j] * qd[j];
      ++j;
    }
  *out = 0.5 * twice_t;
}

void KdlKernels::potential_energy(const double* q, double* out) const {
  update_frames(q);
  double v = 0.0;
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const KDL::RigidBodyInertia& inertia = chain_.getSegment(i).getInertia();
    v -= inertia.getMass() * KDL::dot(gravity_, frames_[i] * inertia.getCOG());
  }
  *out = v;
}

void KdlKernels::forward_dynamics(const double* q, const double* qd, const double* tau,
                                  double* out) const {
  set_q(q);
  set_qd(qd);
  // KDL has no friction: the motors' share tau_f (the numeric reference's) is taken off first.
  joint_friction(model_, qd, qdd_.data.data());
  torque_.data = Eigen::Map<const Eigen::VectorXd>(tau, dof_) - qdd_.data;
  const int status =
      fd_solver_.CartToJnt(state_.q, state_.qdot, torque_, no_external_wrenches_, qdd_);
  Eigen::Map<Eigen::VectorXd> result(out, dof_);
  result = qdd_.data;
  // KDL's LDL^T divides by a zero pivot without saying so: a singular M is flagged here.
  if (status != 0 || !result.allFinite()) result.setConstant(std::nan(""));
}

void KdlKernels::mass_matrix_inverse(const double* q, double* out) const {
  set_q(q);
  check(dyn_param_.JntToMass(state_.q, mass_), "ChainDynParam::JntToMass");
  solve_mass_matrix(mass_.data.data(), dof_, identity_.data(), dof_, out);
}

void KdlKernels::inverse_dynamics_derivatives(const double*, const double*, const double*,
                                              double*) const {
  throw std::logic_error("inverse_dynamics_derivatives: not available in KDL");
}

bool KdlKernels::provides(std::size_t index) const {
  return kernel_names().at(index) != "inverse_dynamics_derivatives";

}

void KdlKernels::regressor(const double* q, const double* qd, const double* qdd,
                           double* out) const {
  set_q(q);
  set_qd(qd);
  qdd_.data = Eigen::Map<const Eigen::VectorXd>(qdd, dof_);
  for (std::size_t k = 0; k < unit_bodies_.size(); ++k) {
    KDL::Segment& segment = unit_chain_.segments[unit_bodies_[k].first];
    for (int p = 0; p < parameters_per_body; ++p) {
      segment.setInertia(unit_bodies_[k].second[p]);
      check(unit_solver_.CartToJnt(state_.q, state_.qdot, qdd_, no_external_wrenches_, torque_),
            "ChainIdSolver_RNE");
      Eigen::Map<Eigen::VectorXd>(out + (parameters_per_body * k + p) * dof_, dof_) = torque_.data;
    }
    segment.setInertia(KDL::RigidBodyInertia::Zero());
  }
}

void KdlKernels::regressor_base(const double* q, const double* qd, const double* qdd,
                                double* out) const {
  regressor(q, qd, qdd, regressor_.data());
  for (std::size_t c = 0; c < base_columns_.size(); ++c)
    Eigen::Map<Eigen::VectorXd>(out + c * dof_, dof_) = regressor_.col(base_columns_[c]);
}

}  // namespace dhgen

namespace dhgen {

void KdlKernels::jacobian_hessian(const double* q, double* out) const {
  jacobian_hessian_by_rates(*this, q, out);
}

void KdlKernels::manipulability_gradient(const double* q, double* out) const {
  manipulability_gradient_by_duals(*this, q, out);
}

}  // namespace dhgen
