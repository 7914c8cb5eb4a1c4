// The Coriolis matrix in Christoffel form (docs/methods.md §4), two ways.
//
// Recursive (Echeandia & Wensing, "Numerical methods to compute the Coriolis matrix and
// Christoffel symbols for rigid-body systems", J. Comput. Nonlinear Dynam. 16(9), 2021):
// with v_i the twist of body i, J_i its Jacobian (v_i = J_i qd) and I_i its spatial inertia,
//   C = sum_i J_i^T (I_i Jdot_i + B_i J_i),   B_i y = 1/2 (Idot_i y + y x* (I_i v_i)),
// Idot_i = v_i x* I_i - I_i v_i x being the rate of I_i in fixed axes. C + C^T = Mdot, and
// C's symbols (the coefficients of qd) are symmetric in their two rate indices, which makes
// it the Christoffel matrix itself. For a chain, J_i's columns are the axes s_j of the joints
// j <= i, with sdot_j = v_j x s_j; summing over the bodies i >= k gives the composite inertia
// I^c_k, its rate D_k = sum Idot_i and the composite momentum h_k = sum I_i v_i, and
//   C_jk = s_j^T F_k      (j <= k),   F_k = I^c_k sdot_k + 1/2 D_k s_k + 1/2 s_k x* h_k,
//   C_kj = sdot_j^T (I^c_k s_k) + s_j^T G_k   (j < k),   G_k = 1/2 D_k s_k - 1/2 s_k x* h_k.
// F_k, G_k and I^c_k s_k are carried from joint frame k to each j < k as wrenches, a constant
// cost per entry: O(n^2) operations (O(n) for the composites), against O(n^3) for
// differentiating M. Each joint frame's own axes throughout; D_k has the form of an inertia
// (mass 0), so it moves between frames as one (composite_rigid_body.cpp).
//
// From M: with P = d(M qd)/dq, P_kj = sum_i dM_ki/dq_j qd_i,
//   C_kj = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) qd_i = 1/2 Mdot_kj + W_kj,
//   W = 1/2 (P - P^T).
// 1/2 Mdot_kj and W_kj are formed once, for k <= j, and serve both C_kj and C_jk =
// 1/2 Mdot_kj - W_kj; the 1/2 multiplies qd once. Mdot - 2 C = -2 W is skew-symmetric.
#include <tuple>

#include "algorithms.hpp"
#include "printer.hpp"

namespace dhgen {

using GiNaC::ex;

/// a x b of two motions (the rate of b carried by a).
Motion cross(Algebra& alg, const Motion& a, const Motion& b) {
  return {alg.cross(a.w, b.w), alg.add(alg.cross(a.w, b.v), alg.cross(a.v, b.w))};
}

/// s x* h, a motion crossed with a wrench.
Wrench cross(Algebra& alg, const Motion& s, const Wrench& h) {
  return {alg.cross(s.w, h.f), alg.add(alg.cross(s.w, h.m), alg.cross(s.v, h.f))};
}

Wrench add(Algebra& alg, const Wrench& a, const Wrench& b) {
  return {alg.add(a.f, b.f), alg.add(a.m, b.m)};
}

Wrench scale(Algebra& alg, const ex& k, const Wrench& a) {
  return {alg.scale(k, a.f), alg.scale(k, a.m)};
}

/// s^T f, the power of a wrench on a motion.
ex power(Algebra& alg, const Motion& s, const Wrench& f) {
  return alg.reduce(alg.dot(s.w, f.m) + alg.dot(s.v, f.f));
}

Wrench to_parent(Derivation& d, int k, const Wrench& f) {
  const auto [fp, mp] = wrench_to_parent(d, k, f.f, f.m);
  return {fp, mp};
}

/// Idot = v x* I - I v x of a body of inertia b moving with twist t, in the same form as an
/// inertia: mass 0, first moment w x h + m v, rotational part
/// [w x] I - I [w x] - [v x][h x] - [h x][v x] = A + A^T - h v^T - v h^T + 2 (v.h) 1,
/// A = [w x] I.
BodyInertia inertia_rate(Algebra& alg, const BodyInertia& b, const Motion& t) {
  BodyInertia out;
  out.h = alg.add(alg.cross(t.w, b.h), alg.scale(b.mass, t.v));
  // Each entry formed whole before it becomes a temporary: its products of w with I (and of
  // v with h) share coefficients, e.g. w_z (Ixx - Iyy) in entry xy, which terms of A formed
  // one by one would hide.
  const Mat3 w = skew(t.w);
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      ex e = i == j ? 2 * (t.v[0] * b.h[0] + t.v[1] * b.h[1] + t.v[2] * b.h[2] - t.v[i] * b.h[i])
                    : -b.h[i] * t.v[j] - t.v[i] * b.h[j];
      for (int l = 0; l < 3; ++l) e += w[i][l] * b.I[l][j] + w[j][l] * b.I[l][i];
      out.I[i][j] = out.I[j][i] = alg.reduce(e.expand());
    }
  return out;
}

std::vector<ex> coriolis_recursive(Derivation& d) {
  Algebra& alg = d.alg;
  const int n = d.n();
  const std::vector<Motion> twist = body_velocities(d);
  const std::vector<BodyInertia> Ic = composite_inertias(d, own_inertias(d));
  std::vector<BodyInertia> rates;
  for (int k = 0; k < n; ++k) rates.push_back(inertia_rate(alg, d.body(k).inertia, twist[k]));
  const std::vector<BodyInertia> D = composite_inertias(d, rates);
  std::vector<Wrench> h(n);
  for (int k = n - 1; k >= 0; --k) {
    h[k] = inertia_times(alg, d.body(k).inertia, twist[k]);
    if (k + 1 < n) h[k] = add(alg, h[k], to_parent(d, k + 1, h[k + 1]));
  }
  std::vector<Motion> s, sdot;
  for (int k = 0; k < n; ++k) {
    s.push_back(joint_axis(d, k));
    sdot.push_back(cross(alg, twist[k], s[k]));
  }
  const ex half = GiNaC::numeric(1, 2);
  std::vector<ex> C(n * n);
  for (int k = 0; k < n; ++k) {
    const Wrench b = scale(alg, half, inertia_times(alg, D[k], s[k]));
    const Wrench c = scale(alg, half, cross(alg, s[k], h[k]));
    Wrench a = inertia_times(alg, Ic[k], s[k]);
    Wrench F = add(alg, add(alg, inertia_times(alg, Ic[k], sdot[k]), b), c);
    Wrench G = add(alg, b, scale(alg, -1, c));
    C[k * n + k] = power(alg, s[k], F);
    for (int j = k - 1; j >= 0; --j) {
      a = to_parent(d, j + 1, a);
      F = to_parent(d, j + 1, F);
      G = to_parent(d, j + 1, G);
      C[k * n + j] = power(alg, s[j], F);
      C[j * n + k] = alg.reduce(power(alg, sdot[j], a) + power(alg, s[j], G));
    }
  }
  return C;
}

std::vector<ex> coriolis_from_mass_matrix(Derivation& d, const Program& M) {
  const int n = d.n();
  const Inputs& in = d.in();
  std::vector<std::vector<ex>> D(n);
  for (int i = 0; i < n; ++i) D[i] = differentiate(M, {{in.q[i], 1}}, d.alg.policy());
  const auto dM = [&](int i, int row, int col) { return D[i][col * n + row]; };  // dM_rc/dq_i
  std::vector<ex> half_qd(n);
  for (int i = 0; i < n; ++i) half_qd[i] = d.alg.reduce(in.qd[i] / 2);
  std::vector<ex> C(n * n);
  for (int k = 0; k < n; ++k)
    for (int j = k; j < n; ++j) {
      ex half_mdot = 0, W = 0;
      for (int i = 0; i < n; ++i) {
        half_mdot += dM(i, k, j) * half_qd[i];
        if (j != k) W += d.alg.reduce(dM(j, k, i) - dM(k, j, i)) * half_qd[i];
      }
      half_mdot = d.alg.reduce(half_mdot);
      W = d.alg.reduce(W);
      C[j * n + k] = d.alg.reduce(half_mdot + W);
      C[k * n + j] = d.alg.reduce(half_mdot - W);
    }
  return C;
}

namespace {

/// Beyond this many joints the recursive formulation is the smaller on every chain measured
/// (docs/benchmarks.md, Scaling: 1.5 times smaller at 12 joints, and the gap grows as n),
/// so the O(n^3) one is not derived to find out.
constexpr int always_recursive_above = 12;

/// Whether the recursive formulation gives the smaller generated C for this chain.
bool recursive_is_smaller(const Chain& chain) {
  if (static_cast<int>(chain.bodies.size()) > always_recursive_above) return true;
  const auto flops = [&](bool recursive) {
    Policy policy = Policy::cse_trig();
    Derivation d(chain, policy);
    const std::vector<ex> C = recursive
                                  ? coriolis_recursive(d)
                                  : coriolis_from_mass_matrix(d, policy.program(mass_matrix(d)));
    return operation_count(policy.program(C), chain.in.q).flops();
  };
  return flops(true) < flops(false);
}

}  // namespace

std::vector<ex> coriolis_matrix(Derivation& d) {
  if (recursive_is_smaller(d.chain)) return coriolis_recursive(d);
  return coriolis_from_mass_matrix(d, d.alg.policy().program(mass_matrix(d)));
}

}  // namespace dhgen
