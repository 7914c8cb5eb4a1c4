// Motors and gears (Corke's model, docs/methods.md §4): the joint friction torque. The rotor
// inertia G^2 Jm enters the mass matrix (composite_rigid_body.cpp), the kinetic energy
// (energy.cpp) and tau (derive.cpp) where those are formed.
#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

/// tau_f,k = G^2 B qd + |G| Tc(qd) with Tc(qd) = s (Tc_d + Tc_o s), Tc_d = (Tc+ - Tc-)/2,
/// Tc_o = (Tc+ + Tc-)/2 and s = sign(qd) or tanh(qd / v): Tc+ for qd > 0, Tc- for qd < 0 and 0
/// at rest with the sign; a smooth blend of the two with tanh.
std::vector<ex> joint_friction(Derivation& d) {
  Algebra& alg = d.alg;
  std::vector<ex> tau(d.n());
  for (int k = 0; k < d.n(); ++k) {
    const Body& b = d.body(k);
    const ex qd = d.in().qd[k];
    const ex half_difference = alg.reduce((b.coulomb[0] - b.coulomb[1]) / 2);
    const ex half_sum = alg.reduce((b.coulomb[0] + b.coulomb[1]) / 2);
    ex coulomb = 0;
    if (!half_difference.is_zero() || !half_sum.is_zero()) {
      const ex s =
          alg.reduce(d.chain.coulomb == Coulomb::sign ? GiNaC::csgn(qd)
                                                      : GiNaC::tanh(qd / d.chain.coulomb_velocity));
      coulomb = s * alg.reduce(half_difference + half_sum * s);  // 2 mul, 2 add
    }
    tau[k] = alg.reduce(b.viscous * qd + coulomb);
  }
  return tau;
}

}  // namespace dhgen
