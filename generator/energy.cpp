// Energies and the gravity torque g = dV/dq.
#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

std::vector<Motion> body_velocities(Derivation& d) {
  Algebra& alg = d.alg;
  std::vector<Motion> out;
  Vec3 w{0, 0, 0}, v{0, 0, 0};
  for (int k = 0; k < d.n(); ++k) {
    const ex qd = d.in().qd[k];
    const Vec3 vp = alg.add(v, alg.cross(w, d.offset(k)));
    const Vec3 wc = d.to_child(k, w);
    v = d.to_child(k, vp);
    if (d.revolute(k)) {
      w = alg.reduce(Vec3{wc[0], wc[1], wc[2] + qd});
    } else {
      w = wc;
      v = alg.reduce(Vec3{v[0], v[1], v[2] + qd});
    }
    out.push_back({w, v});
  }
  return out;
}

/// T = sum 1/2 m v.v + v.(w x h) + 1/2 w.I w + 1/2 G^2 Jm qd^2, with v the velocity of each
/// joint-frame origin.
ex kinetic_energy(Derivation& d) {
  Algebra& alg = d.alg;
  const std::vector<Motion> twist = body_velocities(d);
  ex T = 0;
  for (int k = 0; k < d.n(); ++k) {
    const auto& [w, v] = twist[k];
    const ex qd = d.in().qd[k];
    const BodyInertia& b = d.body(k).inertia;
    T += alg.reduce(b.mass * alg.dot(v, v) / 2 + alg.dot(v, alg.cross(w, b.h)) +
                    alg.dot(w, alg.mul(b.I, w)) / 2 + d.body(k).rotor * qd * qd / 2);
  }
  return alg.reduce(T);
}

/// V = -g . (sum m_k o_k + R_k h_k + h_base).
ex potential_energy(Derivation& d, const Poses& poses) {
  Algebra& alg = d.alg;
  Vec3 moment = d.chain.base_inertia.h;
  for (int k = 0; k < d.n(); ++k) {
    const BodyInertia& b = d.body(k).inertia;
    moment = alg.add(moment,
                     alg.add(alg.scale(b.mass, poses.origin[k]), alg.mul(poses.rotation[k], b.h)));
  }
  return alg.reduce(-alg.dot(d.chain.gravity, moment));
}

/// No velocities, so no Newton-Euler: with a_k = -g in joint frame k and h^c_k, m^c_k the
/// first moment and mass of bodies k..n about origin k, g_k = (h^c_k x a_k)_z for a revolute
/// joint, m^c_k (a_k)_z for a prismatic one.
std::vector<ex> gravity_torque(Derivation& d) {
  Algebra& alg = d.alg;
  const int n = d.n();
  std::vector<Vec3> a(n);
  Vec3 acc = d.minus_gravity();
  for (int k = 0; k < n; ++k) a[k] = acc = d.to_child(k, acc);
  std::vector<ex> tau(n);
  ex mass = 0;
  Vec3 h{0, 0, 0};
  for (int k = n - 1; k >= 0; --k) {
    if (k + 1 < n) {
      // h^c_k = h_k + pre.R Rot_z h^c_{k+1} + m^c_{k+1} r_{k+1}.
      const Vec3 moved = alg.add(d.to_parent(k + 1, h), alg.scale(mass, d.offset(k + 1)));
      h = alg.add(moved, d.body(k).inertia.h);
    } else {
      h = d.body(k).inertia.h;
    }
    mass = alg.reduce(mass + d.body(k).inertia.mass);
    tau[k] =
        d.revolute(k) ? alg.reduce(h[0] * a[k][1] - h[1] * a[k][0]) : alg.reduce(mass * a[k][2]);
  }
  return tau;
}

}  // namespace dhgen
