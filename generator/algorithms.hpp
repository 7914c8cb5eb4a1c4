// The algorithms of the derivation, one per file, over exact symbolic values:
//   kinematics.cpp            poses of the joint frames, DH frames, Jacobians
//   newton_euler.cpp          recursive Newton-Euler inverse dynamics
//   composite_rigid_body.cpp  mass matrix (composite-rigid-body algorithm)
//   christoffel.cpp           Coriolis matrix (Christoffel form), recursive or from dM/dq
//   energy.cpp                kinetic and potential energy, gravity torque
//   actuation.cpp             joint friction of the motors and gears
//   forward_dynamics.cpp      M = L^T D L (Featherstone's LTL), forward dynamics, M^-1
//   manipulability.cpp        dJ/dq and the gradient of the manipulability w
//   regressor.cpp             the inertial-parameter regressor (identification)
//   newton_euler_derivatives.cpp  tau and [dtau/dq, dtau/dqd]
// Every algorithm takes a Derivation: the chain (chain.hpp) and the algebra through whose
// policy (policy.hpp) every formed quantity goes. With the CSE policy of the generated code
// each non-trivial vector component becomes a temporary as soon as it is formed, which keeps
// the PUMA 560's mass matrix at a few hundred operations instead of ~17,000 expanded terms.
//
// Dynamics run link by link in the joint frames of chain.hpp (Craig's Newton-Euler, the
// composite-rigid-body algorithm); base-frame kinematics accumulate the angles of
// consecutive parallel joints, so that cos(q2 + q3) appears instead of products of sines.
#pragma once

#include <array>
#include <utility>
#include <vector>

#include "chain.hpp"
#include "policy.hpp"
#include "symbolic.hpp"

namespace dhgen {

/// One derivation: a chain, the algebra (and so the policy) it derives with, and the frame
/// changes between consecutive joint frames that every algorithm uses.
class Derivation {
 public:
  Derivation(const Chain& chain, Policy& policy) : chain(chain), alg(policy) {}

  const Chain& chain;
  Algebra alg;

  int n() const { return static_cast<int>(chain.bodies.size()); }
  const Body& body(int k) const { return chain.bodies[k]; }
  bool revolute(int k) const { return body(k).joint == JointType::revolute; }
  const Inputs& in() const { return chain.in; }
  /// -g, the base acceleration that stands for gravity.
  Vec3 minus_gravity() const { return {-chain.gravity[0], -chain.gravity[1], -chain.gravity[2]}; }

  /// Origin of joint frame k in its parent joint frame (pre.p, plus q_k along the axis for a
  /// prismatic joint).
  Vec3 offset(int k);
  /// Parent joint-frame coordinates -> joint frame k: Rot_z(angle)^T pre.R^T v.
  Vec3 to_child(int k, const Vec3& v);
  /// Joint frame k -> parent joint-frame coordinates: pre.R Rot_z(angle) v.
  Vec3 to_parent(int k, const Vec3& v);
};

// ---- kinematics.cpp ---------------------------------------------------------------------

/// Pose of every joint frame in the base: origin o_k, axis z_k, rotation R_k.
struct Poses {
  std::vector<Vec3> origin, axis;
  std::vector<Vec3> step;  // origin[k] - origin[k-1] (origin[-1] = base origin)
  std::vector<Mat3> rotation;
};
Poses joint_poses(Derivation& d);
/// Pose (position, rotation) of DH frame `f` in the base.
std::pair<Vec3, Mat3> frame_pose(Derivation& d, const Poses& poses, int f);
/// Geometric Jacobian of the end point, one column [v; w] (6) per joint.
std::vector<std::array<GiNaC::ex, 6>> geometric_jacobian(Derivation& d, const Poses& poses);
/// The task rows of the geometric Jacobian, column-major m x n.
std::vector<GiNaC::ex> task_jacobian(Derivation& d, const Poses& poses);

// ---- newton_euler.cpp -------------------------------------------------------------------

/// Which terms a Newton-Euler pass includes (all of them: inverse dynamics; none but
/// `velocity`: the Coriolis and centrifugal torques C qd; none but `gravity`: g).
struct NewtonEulerTerms {
  bool velocity = true;      // qd
  bool acceleration = true;  // qdd
  bool gravity = true;       // the base acceleration -g
};
/// Joint torques tau (n) of the recursive Newton-Euler algorithm with the given terms.
std::vector<GiNaC::ex> newton_euler(Derivation& d, const NewtonEulerTerms& terms);
/// Motion of joint frame k in its own axes: angular velocity w and acceleration wd,
/// acceleration a of its origin (with -g when the terms include gravity), U = [wd x] + [w x]^2.
struct BodyMotion {
  Vec3 w, wd, a;
  Mat3 U;
};
/// The forward pass of newton_euler: every body's motion.
std::vector<BodyMotion> body_motions(Derivation& d, const NewtonEulerTerms& terms);
/// The Newton-Euler wrench of body k alone (force over `sigma`, moment about its joint
/// frame's origin), from its motion: m a + U h and I wd + w x (I w) + h x a.
std::pair<Vec3, Vec3> body_wrench(Derivation& d, int k, const BodyMotion& motion,
                                  const GiNaC::ex& sigma = 1);
/// wrench_to_parent for a force given over the constant `sigma`, the moment formed about the
/// joint axis before turning (newton_euler.cpp).
std::pair<Vec3, Vec3> wrench_to_parent_split(Derivation& d, int k, const Vec3& f, const Vec3& m,
                                             const GiNaC::ex& sigma);
/// A wrench (force f, moment m about the origin) of joint frame k as force and moment about
/// the origin of its parent joint frame, in the parent's axes.
std::pair<Vec3, Vec3> wrench_to_parent(Derivation& d, int k, const Vec3& f, const Vec3& m);

// ---- newton_euler_derivatives.cpp -------------------------------------------------------

/// tau (n): Newton-Euler on the grouped parameters (grouped_chain, docs/methods.md §8) plus
/// G^2 Jm qdd and the friction of each joint.
std::vector<GiNaC::ex> inverse_dynamics(Derivation& d);
/// [dtau/dq, dtau/dqd], column-major n x 2n, by whichever of three derivations gives the
/// smallest generated code (docs/methods.md §4): forward differentiation of tau's program;
/// dtau/dq so and dtau/dqd = 2 C + dtau_f/dqd (C Christoffel's); the recursion of the
/// derivatives on the Newton-Euler quantities of the recursive C.
std::vector<GiNaC::ex> inverse_dynamics_derivatives(Derivation& d);
/// The three derivations of [dtau/dq, dtau/dqd] named above.
enum class TauDerivatives { forward, christoffel, recursive };
/// [dtau/dq, dtau/dqd] by one of them (the tests compare each with the numeric reference).
std::vector<GiNaC::ex> inverse_dynamics_derivatives(Derivation& d, TauDerivatives form);

// ---- regressor.cpp ----------------------------------------------------------------------

/// The inertial-parameter regressor Y (n x 10 n, column-major): tau = Y pi for the standard
/// parameters of base_parameters.hpp (docs/methods.md §8), by Newton-Euler with each
/// parameter's unit body in turn.
std::vector<GiNaC::ex> regressor(Derivation& d);

// ---- composite_rigid_body.cpp -----------------------------------------------------------

/// Spatial vectors of joint frame k in its own axes (Featherstone's Plücker coordinates at
/// the frame's origin): a motion (angular velocity w, velocity v of the origin) and a wrench
/// (force f, moment m about the origin).
struct Motion {
  Vec3 w, v;
};
struct Wrench {
  Vec3 f, m;
};
/// The motion subspace of joint k in its own frame: (z, 0) revolute, (0, z) prismatic.
Motion joint_axis(const Derivation& d, int k);
/// The spatial inertia b times a motion: m = I w + h x v, f = m v - h x w (a momentum).
Wrench inertia_times(Algebra& alg, const BodyInertia& b, const Motion& s);
/// A body's inertia (or any quantity of the same form, linear in m, h, I) moved from joint
/// frame k into its parent joint frame.
BodyInertia inertia_to_parent(Derivation& d, int k, const BodyInertia& b);
/// The composites sum_{i >= k} own_i, each moved into joint frame k, for every k.
std::vector<BodyInertia> composite_inertias(Derivation& d, std::vector<BodyInertia> own);
/// The inertia of each body in its joint frame.
std::vector<BodyInertia> own_inertias(const Derivation& d);
/// Joint-space inertia matrix M(q), column-major n x n, with the rotor inertias G^2 Jm on
/// its diagonal.
std::vector<GiNaC::ex> mass_matrix(Derivation& d);

// ---- christoffel.cpp --------------------------------------------------------------------

/// Coriolis matrix C(q, qd) in Christoffel form (docs/methods.md §4), column-major n x n,
/// by whichever of its two formulations gives the smaller generated code: coriolis_recursive
/// or coriolis_from_mass_matrix (the bundled arms; the recursive one from 7-10 joints on, and
/// always above 12).
std::vector<GiNaC::ex> coriolis_matrix(Derivation& d);
/// C by the recursive algorithm of Echeandia & Wensing over the Newton-Euler quantities,
/// O(n^2) operations.
std::vector<GiNaC::ex> coriolis_recursive(Derivation& d);
/// C = 1/2 Mdot + 1/2 (P - P^T) with P = d(M qd)/dq, from the program of M (computed with
/// the same derivation's policy), O(n^3) operations.
std::vector<GiNaC::ex> coriolis_from_mass_matrix(Derivation& d, const Program& mass_matrix);

/// Spatial algebra in one joint frame's axes, as the recursions of christoffel.cpp and
/// newton_euler_derivatives.cpp use it: a x b of two motions, s x* h of a motion and a
/// wrench, sums, multiples, the power s^T f and a wrench moved to the parent joint frame.
Motion cross(Algebra& alg, const Motion& a, const Motion& b);
Wrench cross(Algebra& alg, const Motion& s, const Wrench& h);
Wrench add(Algebra& alg, const Wrench& a, const Wrench& b);
Wrench scale(Algebra& alg, const GiNaC::ex& k, const Wrench& a);
GiNaC::ex power(Algebra& alg, const Motion& s, const Wrench& f);
Wrench to_parent(Derivation& d, int k, const Wrench& f);
/// Idot = v x* I - I v x, the rate of a body's inertia b in fixed axes as it moves with
/// twist t, in the form of an inertia (mass 0).
BodyInertia inertia_rate(Algebra& alg, const BodyInertia& b, const Motion& t);

// ---- energy.cpp -------------------------------------------------------------------------

/// The twist of every joint frame in its own axes (w, and v of the origin).
std::vector<Motion> body_velocities(Derivation& d);
/// Kinetic energy T(q, qd) of the links and the rotors (1/2 G^2 Jm qd^2 each).
GiNaC::ex kinetic_energy(Derivation& d);
/// Potential energy V(q) of gravity.
GiNaC::ex potential_energy(Derivation& d, const Poses& poses);
/// Gravity torque g = dV/dq (n), from composite first moments.
std::vector<GiNaC::ex> gravity_torque(Derivation& d);

// ---- actuation.cpp ----------------------------------------------------------------------

/// Joint friction torque tau_f(qd) (n) of the motors and gears, referred to the joints.
std::vector<GiNaC::ex> joint_friction(Derivation& d);

// ---- forward_dynamics.cpp ---------------------------------------------------------------

/// M = L^T D L (Featherstone, RBDA 6.5, the LTL factorisation for a chain): L unit lower
/// triangular (column-major n x n, its strict lower part; zeros that M's structure keeps
/// zero cost nothing), D's reciprocals as pivot_inverse (program.hpp), so that a singular M
/// is flagged by the generated code.
struct LtlFactors {
  std::vector<GiNaC::ex> L;              // L(i, j) = L[j n + i], i > j
  std::vector<GiNaC::ex> inverse_pivot;  // 1 / D_k
  std::vector<GiNaC::ex> pivot;          // D_k
};
/// The factors of any symmetric positive definite M (column-major, its size from M's).
LtlFactors ltl_factorise(Derivation& d, const std::vector<GiNaC::ex>& M);
/// x = M^-1 b from M's factors.
std::vector<GiNaC::ex> ltl_solve(Derivation& d, const LtlFactors& f, std::vector<GiNaC::ex> b);
/// qdd = M^-1 (tau - C qd - g) from the LTL factors of the closed-form M, with tau the
/// kernel's third input (the qdd symbols).
std::vector<GiNaC::ex> forward_dynamics(Derivation& d);
/// M^-1 = L^-1 D^-1 L^-T, column-major n x n.
std::vector<GiNaC::ex> mass_matrix_inverse(Derivation& d);

// ---- manipulability.cpp -----------------------------------------------------------------

/// dJ/dq_k (k = 0..n-1) of the task-row Jacobian, each m x n column-major, one after another
/// (m x n^2), by forward differentiation of J's program.
std::vector<GiNaC::ex> jacobian_hessian(Derivation& d);
/// dw/dq (n) of w = sqrt(det(J J^T)): dw/dq_k = w tr(J^+ dJ/dq_k), J^+ = J^T (J J^T)^-1, with
/// J J^T = L^T D L factorised (ltl_factorise) and w = sqrt(prod D) (docs/methods.md §3).
std::vector<GiNaC::ex> manipulability_gradient(Derivation& d);

}  // namespace dhgen
