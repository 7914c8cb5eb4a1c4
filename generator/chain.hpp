// A Model as a chain of joint frames with exact symbolic constants: the form every
// algorithm of algorithms.hpp works on.
//
// Both DH conventions reduce to one chain. Body k (one per joint variable) has a joint
// frame whose z axis is the joint axis and whose origin lies on it; it is reached from the
// previous joint frame (or the base) by a constant transform `pre`, then the joint's own
// motion: Rot_z(theta_k) for a revolute joint (theta_k = q_k + offset), Trans_z(q_k) for a
// prismatic one. Standard DH rows split as [Rot_z(theta) Trans_z(d)] [Trans_x(a) Rot_x(alpha)]
// and modified rows as [Rot_x(alpha) Trans_x(a)] [Rot_z(theta) Trans_z(d)]; the constant
// halves and every fixed row fold into the `pre` of the next joint (or the tip). Each
// link's inertia is moved, exactly, into the joint frame of the body it is rigidly part of.
// This is the link-by-link, local-frame formulation of SYMORO and Craig's Newton-Euler,
// which keeps twists of +-pi/2 exact and the closed forms small.
#pragma once

#include <ginac/ginac.h>

#include <array>
#include <vector>

#include "model.hpp"
#include "symbolic.hpp"

namespace dhgen {

/// A rigid transform: x_parent = R x_child + p.
struct Transform {
  Mat3 R;
  Vec3 p;
};

Transform identity_transform();
/// a * b
Transform compose(const Transform& a, const Transform& b);

/// Mass, first moment h = m c and rotational inertia about the frame origin of a rigid body,
/// all in one frame's axes.
struct BodyInertia {
  GiNaC::ex mass = 0;
  Vec3 h{0, 0, 0};
  Mat3 I{Vec3{0, 0, 0}, Vec3{0, 0, 0}, Vec3{0, 0, 0}};
};

struct Body {
  JointType joint;      // revolute or prismatic
  Transform pre;        // constant: previous joint frame (base for k = 0) to the axis frame
  GiNaC::ex angle;      // revolute: q_k + offset; prismatic: 0
  GiNaC::ex c, s;       // cos and sin of `angle`
  BodyInertia inertia;  // everything rigidly attached to body k, in its joint frame
  // The joint's motor and gear, referred to the joint (docs/methods.md §4): rotor inertia
  // G^2 Jm, viscous coefficient G^2 B, Coulomb levels |G| Tc+ (qd > 0) and |G| Tc- (qd < 0).
  GiNaC::ex rotor = 0, viscous = 0;
  std::array<GiNaC::ex, 2> coulomb{0, 0};
};

/// Where a DH frame sits: `owner` is the body it moves with (-1: the base), `offset` the
/// constant transform from that body's joint frame to the DH frame.
struct FrameRef {
  int owner;
  Transform offset;
};

/// The symbols a kernel takes as inputs.
struct Inputs {
  std::vector<GiNaC::symbol> q, qd, qdd;  // joint positions, rates, accelerations
  std::vector<GiNaC::symbol> params;      // named model parameters, declaration order
  std::vector<double> param_values;       // their values in the model file
};

struct Chain {
  Inputs in;
  std::vector<Body> bodies;
  std::vector<FrameRef> frames;  // one per DH row
  Vec3 gravity;                  // base frame
  BodyInertia base_inertia;      // links fixed to the base (they contribute only to V)
  std::vector<int> task;
  Coulomb coulomb = Coulomb::sign;  // the sign of the Coulomb term: sign(qd) or tanh(qd / v)
  GiNaC::ex coulomb_velocity = 0;   // v, exact
};

/// cos and sin of `angle`, exact for offsets that are multiples of pi/2
/// (cos(q + pi) = -cos q); GiNaC leaves such shifts unevaluated.
std::pair<GiNaC::ex, GiNaC::ex> cos_sin(const GiNaC::ex& angle);

/// Builds the chain of `model`. Numbers become exact rationals, named parameters symbols.
Chain build_chain(const Model& model);

/// The chain with its inertial parameters grouped (docs/methods.md §8), as Khalil & Bennis's
/// rules do for a revolute joint (mass, first moment along the axis and Iyy move to the
/// parent body) and a prismatic one (the inertia moves to the parent), from the tip to the
/// base, where what arrives is dropped; the first revolute joint's rotor inertia joins its
/// Izz. Exact, and valid for every value of the named parameters: the joint torques of
/// Newton-Euler on it are those of `chain` at every state, with many parameters exactly zero;
/// a last revolute body left symmetric about its axis is taken at angle 0 (its wrench on its
/// parent is the same at every angle).
/// Not the same bodies: energies, frames and the regressor keep `chain`.
Chain grouped_chain(const Chain& chain);

/// The ModelError for a derivation of `model` beyond its Budget (policy.hpp); `what` says
/// where and which bound. It is located at the model's value with the most terms once
/// expanded and lists the largest few, whose products grew too large.
ModelError budget_error(const Model& model, const std::string& what);

/// The GiNaC value of a model expression; `params` maps parameter names to symbols.
GiNaC::ex to_ginac(const Expr& e, const std::map<std::string, GiNaC::symbol>& params);

}  // namespace dhgen
