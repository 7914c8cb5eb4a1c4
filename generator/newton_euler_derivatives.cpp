// Inverse dynamics and its derivatives [dtau/dq, dtau/dqd] (docs/methods.md §4).
//
// tau = M qdd + C qd + g + tau_f. With C in Christoffel form, C qd = Gamma(qd, qd) for the
// Christoffel symbols Gamma_ijk = Gamma_ikj, so d(C qd)/dqd_l = 2 sum_k Gamma_ilk qd_k =
// 2 C_il: dtau/dqd = 2 C(q, qd) + diag(dtau_f,k/dqd_k), and C comes from its own recursion
// (christoffel.cpp, Echeandia & Wensing's Newton-Euler-like one for the Panda). dtau/dq is
// forward differentiation of the Newton-Euler program, one joint angle at a time, whose
// derivatives of the turns Rot_z(q_j) are the turned vectors' other components (the
// temporaries they already are). The derivative kernel is whichever of the two derivations
// gives the smaller generated code: that one, or forward differentiation in qd as well.
#include "algorithms.hpp"
#include "printer.hpp"

namespace dhgen {

using GiNaC::ex;

std::vector<ex> inverse_dynamics(Derivation& d) {
  const Chain grouped = grouped_chain(d.chain);
  Derivation g(grouped, d.alg.policy());
  std::vector<ex> tau = newton_euler(g, NewtonEulerTerms{});
  const std::vector<ex> friction = joint_friction(d);
  for (int k = 0; k < d.n(); ++k) {
    const ex actuation = g.body(k).rotor * d.in().qdd[k] + friction[k];
    if (!actuation.is_zero()) tau[k] = d.alg.reduce(tau[k] + actuation);
  }
  return tau;
}

namespace {

/// The columns dtau/dx for x in `inputs`, by forward differentiation of tau's program.
void forward_columns(Derivation& d, const Program& tau, const std::vector<GiNaC::symbol>& inputs,
                     std::vector<ex>& out) {
  for (const GiNaC::symbol& x : inputs) {
    const std::vector<ex> column = differentiate(tau, {{x, 1}}, d.alg.policy());
    out.insert(out.end(), column.begin(), column.end());
  }
}

/// The chain with every link's inertial parameters doubled: its Christoffel matrix is 2 C,
/// the factor 2 folded into the constants instead of multiplying each entry.
Chain doubled_inertias(const Chain& chain) {
  Chain out = chain;
  for (Body& b : out.bodies) {
    BodyInertia& I = b.inertia;
    I.mass = (2 * I.mass).expand();
    for (int i = 0; i < 3; ++i) {
      I.h[i] = (2 * I.h[i]).expand();
      for (int j = 0; j < 3; ++j) I.I[i][j] = (2 * I.I[i][j]).expand();
    }
  }
  return out;
}

/// dtau/dqd = 2 C + diag(dtau_f/dqd), column-major n x n. C of the grouped chain (the same
/// M, hence the same Christoffel matrix, in fewer operations).
std::vector<ex> rate_columns(Derivation& d) {
  const int n = d.n();
  const Chain doubled = doubled_inertias(grouped_chain(d.chain));
  Derivation g(doubled, d.alg.policy());
  std::vector<ex> out = coriolis_matrix(g);
  const Program friction = d.alg.policy().program(joint_friction(d));
  for (int k = 0; k < n; ++k) {
    const ex slope = differentiate(friction, {{d.in().qd[k], 1}}, d.alg.policy())[k];
    if (!slope.is_zero()) out[k * n + k] = d.alg.reduce(out[k * n + k] + slope);
  }
  return out;
}

enum class Rates { forward, christoffel };

std::vector<ex> derivatives(Derivation& d, Rates rates) {
  const Program tau = d.alg.policy().program(inverse_dynamics(d));
  std::vector<ex> out;
  forward_columns(d, tau, d.in().q, out);
  if (rates == Rates::forward) {
    forward_columns(d, tau, d.in().qd, out);
  } else {
    const std::vector<ex> columns = rate_columns(d);
    out.insert(out.end(), columns.begin(), columns.end());
  }
  return out;
}

/// The generated operations of one derivation, in a policy of its own.
int flops(const Chain& chain, Rates rates) {
  Policy policy = Policy::cse_trig();
  Derivation d(chain, policy);
  return operation_count(policy.program(derivatives(d, rates)), chain.in.q).flops();
}

}  // namespace

std::vector<ex> inverse_dynamics_derivatives(Derivation& d) {
  const bool christoffel = flops(d.chain, Rates::christoffel) < flops(d.chain, Rates::forward);
  return derivatives(d, christoffel ? Rates::christoffel : Rates::forward);
}

}  // namespace dhgen
