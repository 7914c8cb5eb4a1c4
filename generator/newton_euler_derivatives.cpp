// Inverse dynamics and its derivatives [dtau/dq, dtau/dqd] (docs/methods.md §4), the latter
// three ways, each on the grouped parameters, the kernel being whichever gives the smallest
// generated code:
//   forward      forward differentiation of tau's program, one input direction at a time;
//   christoffel  dtau/dq so, dtau/dqd = 2 C + dtau_f/dqd (C qd = Gamma(qd, qd) with Gamma
//                symmetric in its rate indices, so d(C qd)/dqd = 2 C);
//   recursive    the recursion of the derivatives (Carpentier & Mansard 2018's structure in
//                joint frames): per joint, four wrenches from the composite inertia, its
//                rate, the composite momentum and the Newton-Euler wrench (Newton-Euler's
//                own body wrenches), carried towards the base as Newton-Euler's torques
//                carry forces (the moment about the joint axis formed before turning), one
//                entry per frame they reach.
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

/// A wrench of joint frame k in its parent joint frame, the moment formed about the joint
/// axis before turning (wrench_to_parent_split, fewer operations than to_parent).
Wrench carried(Derivation& d, int k, const Wrench& w) {
  const auto [f, m] = wrench_to_parent_split(d, k, w.f, w.m, 1);
  return {f, m};
}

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

/// dtau_f,k/dqd_k added to the diagonal of the last n x n block of `out` (dtau/dqd).
void add_friction_slopes(Derivation& d, std::vector<ex>& out) {
  const int n = d.n();
  const std::size_t offset = out.size() - static_cast<std::size_t>(n * n);
  const Program friction = d.alg.policy().program(joint_friction(d));
  for (int k = 0; k < n; ++k) {
    const ex slope = differentiate(friction, {{d.in().qd[k], 1}}, d.alg.policy())[k];
    ex& diagonal = out[offset + static_cast<std::size_t>(k * n + k)];
    if (!slope.is_zero()) diagonal = d.alg.reduce(diagonal + slope);
  }
}

/// dtau/dqd = 2 C + diag(dtau_f/dqd), column-major n x n. C of the grouped chain (the same
/// M, hence the same Christoffel matrix, in fewer operations).
std::vector<ex> rate_columns(Derivation& d) {
  const Chain doubled = doubled_inertias(grouped_chain(d.chain));
  Derivation g(doubled, d.alg.policy());
  std::vector<ex> out = coriolis_matrix(g);
  add_friction_slopes(d, out);
  return out;
}

/// The quantities of the recursion of docs/methods.md §4 for one chain, each joint frame's
/// own axes: twists v, axes s and their rates sdot = v x s, alpha = a x s + v x sdot (a the
/// spatial acceleration, -g at the base), composite inertias Ic, their rates D (mass 0),
/// momenta K and Newton-Euler wrenches F.
struct Recursion {
  std::vector<Motion> v, s, sdot, alpha;
  std::vector<BodyInertia> Ic, D;
  std::vector<Wrench> K, F;
};

Recursion recursion(Derivation& d) {
  Algebra& alg = d.alg;
  const int n = d.n();
  Recursion r;
  r.v = body_velocities(d);
  const std::vector<BodyMotion> motion = body_motions(d, NewtonEulerTerms{});
  std::vector<BodyInertia> rates;
  std::vector<Wrench> own(n), force(n);
  for (int k = 0; k < n; ++k) {
    const BodyInertia& b = d.body(k).inertia;
    // The spatial acceleration: wd and the origin's acceleration less w x v.
    const Motion a{motion[k].wd,
                   alg.add(motion[k].a, alg.scale(-1, alg.cross(r.v[k].w, r.v[k].v)))};
    r.s.push_back(joint_axis(d, k));
    r.sdot.push_back(cross(alg, r.v[k], r.s[k]));
    const Motion as = cross(alg, a, r.s[k]), vsdot = cross(alg, r.v[k], r.sdot[k]);
    r.alpha.push_back({alg.add(as.w, vsdot.w), alg.add(as.v, vsdot.v)});
    rates.push_back(inertia_rate(alg, b, r.v[k]));
    own[k] = inertia_times(alg, b, r.v[k]);
    const auto [f, m] = body_wrench(d, k, motion[k]);
    force[k] = {f, m};
  }
  r.Ic = composite_inertias(d, own_inertias(d));
  r.D = composite_inertias(d, rates);
  r.K = own;
  r.F = force;
  for (int k = n - 2; k >= 0; --k) {
    r.K[k] = add(alg, own[k], carried(d, k + 1, r.K[k + 1]));
    r.F[k] = add(alg, force[k], carried(d, k + 1, r.F[k + 1]));
  }
  return r;
}

/// [dtau/dq, dtau/dqd] of the rigid bodies by the recursion of docs/methods.md §4: for row k
/// and column j, with the wrenches of column j carried to joint frame k < j and those of row
/// k to joint frame j < k as Newton-Euler carries forces.
std::vector<ex> recursive_derivatives(Derivation& d) {
  Algebra& alg = d.alg;
  const int n = d.n();
  const Recursion r = recursion(d);
  std::vector<ex> out(2 * n * n);
  std::vector<Motion> twice;  // 2 sdot
  for (const Motion& m : r.sdot) twice.push_back({alg.scale(2, m.w), alg.scale(2, m.v)});
  const auto entry = [&](int row, int col, bool rate) -> ex& {
    return out[(rate ? n + col : col) * n + row];
  };
  // The wrenches of each joint formed whole before they become temporaries, so that terms
  // of their parts that share a temporary combine (raw: expanded, not recorded).
  Policy expanded = Policy::identity();
  Algebra raw(expanded);
  const auto whole = [&](const Wrench& w) { return Wrench{alg.reduce(w.f), alg.reduce(w.m)}; };
  for (int k = 0; k < n; ++k) {
    const Motion& s = r.s[k];
    const Wrench a = inertia_times(alg, r.Ic[k], s);  // Ic s
    const Wrench b = inertia_times(raw, r.D[k], s), c = cross(raw, s, r.K[k]);
    Wrench G = whole(add(raw, b, scale(raw, -1, c)));  // D s - s x* K
    // Column k's wrenches: 2 Ic sdot + D s + s x* K (qd), and s x* F + Ic alpha + D sdot +
    // sdot x* K (q).
    Wrench Fv = whole(add(raw, add(raw, inertia_times(raw, r.Ic[k], twice[k]), b), c));
    Wrench Fq =
        whole(add(raw, add(raw, cross(raw, s, r.F[k]), inertia_times(raw, r.Ic[k], r.alpha[k])),
                  add(raw, inertia_times(raw, r.D[k], r.sdot[k]), cross(raw, r.sdot[k], r.K[k]))));
    Wrench A = a;
    entry(k, k, true) = power(alg, s, Fv);
    entry(k, k, false) = power(alg, s, Fq);
    for (int j = k - 1; j >= 0; --j) {
      A = carried(d, j + 1, A);
      G = carried(d, j + 1, G);
      Fv = carried(d, j + 1, Fv);
      Fq = carried(d, j + 1, Fq);
      entry(j, k, true) = power(alg, r.s[j], Fv);
      entry(j, k, false) = power(alg, r.s[j], Fq);
      entry(k, j, true) = alg.reduce(power(alg, twice[j], A) + power(alg, r.s[j], G));
      entry(k, j, false) = alg.reduce(power(alg, r.alpha[j], A) + power(alg, r.sdot[j], G));
    }
  }
  return out;
}

}  // namespace

std::vector<ex> inverse_dynamics_derivatives(Derivation& d, TauDerivatives form) {
  if (form == TauDerivatives::recursive) {
    const Chain grouped = grouped_chain(d.chain);
    Derivation g(grouped, d.alg.policy());
    std::vector<ex> out = recursive_derivatives(g);
    add_friction_slopes(d, out);
    return out;
  }
  const Program tau = d.alg.policy().program(inverse_dynamics(d));
  std::vector<ex> out;
  forward_columns(d, tau, d.in().q, out);
  if (form == TauDerivatives::forward) {
    forward_columns(d, tau, d.in().qd, out);
  } else {
    const std::vector<ex> columns = rate_columns(d);
    out.insert(out.end(), columns.begin(), columns.end());
  }
  return out;
}

namespace {

/// The generated operations of one derivation, in a policy of its own.
int flops(const Chain& chain, TauDerivatives rates) {
  Policy policy = Policy::cse_trig();
  Derivation d(chain, policy);
  return operation_count(policy.program(inverse_dynamics_derivatives(d, rates)), chain.in.q)
      .flops();
}

}  // namespace

std::vector<ex> inverse_dynamics_derivatives(Derivation& d) {
  TauDerivatives best = TauDerivatives::forward;
  int fewest = flops(d.chain, best);
  for (TauDerivatives r : {TauDerivatives::christoffel, TauDerivatives::recursive})
    if (const int f = flops(d.chain, r); f < fewest) {
      best = r;
      fewest = f;
    }
  return inverse_dynamics_derivatives(d, best);
}

}  // namespace dhgen
