// Recursive Newton-Euler inverse dynamics (Craig, eqs. 6.45-6.53) in joint frames, moments
// about each joint-frame origin; gravity enters as the base acceleration -g.
#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

/// [wd x] + [w x]^2, whose entries are w_i w_j - |w|^2 delta_ij +- wd_k.
Mat3 spatial_rate(Algebra& alg, const Vec3& w, const Vec3& wd) {
  const auto R = [&](const ex& e) { return alg.reduce(e); };
  const ex xx = R(w[0] * w[0]), yy = R(w[1] * w[1]), zz = R(w[2] * w[2]);
  const ex xy = R(w[0] * w[1]), yz = R(w[1] * w[2]), xz = R(w[0] * w[2]);
  return {Vec3{R(-yy - zz), R(xy - wd[2]), R(xz + wd[1])},
          Vec3{R(xy + wd[2]), R(-xx - zz), R(yz - wd[0])},
          Vec3{R(xz - wd[1]), R(yz + wd[0]), R(-xx - yy)}};
}

/// w x (I w) as constant combinations of the products w_i w_j, which spatial_rate has
/// already formed: for a diagonal inertia, one multiplication per component (for a full
/// one, I w and a cross product are cheaper).
Vec3 gyroscopic(Algebra& alg, const Vec3& w, const Mat3& In) {
  const auto p = [&](int i, int j) { return alg.reduce(w[i] * w[j]); };
  Vec3 out;
  for (int r = 0; r < 3; ++r) {
    const int y = (r + 1) % 3, z = (r + 2) % 3;  // (w x v)_r = w_y v_z - w_z v_y
    ex sum = 0;
    for (int c = 0; c < 3; ++c) sum += In[z][c] * p(y, c) - In[y][c] * p(z, c);
    out[r] = alg.reduce(sum);
  }
  return out;
}

/// sum_i m_i r_i x (U r_i) = vee(U J - J U^T) with J = sum_i m_i r_i r_i^T = tr(I)/2 1 - I:
/// I wd + w x (I w) from the entries of U, which the body's motion has already formed.
Vec3 inertia_moment(Algebra& alg, const Mat3& U, const Mat3& I) {
  const ex half_trace = (I[0][0] + I[1][1] + I[2][2]) / 2;
  Mat3 J;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) J[i][j] = alg.reduce((i == j ? half_trace : ex(0)) - I[i][j]);
  Vec3 out;
  for (int r = 0; r < 3; ++r) {
    const int y = (r + 1) % 3, z = (r + 2) % 3;  // out_r = (U J)_zy - (U J)_yz
    ex sum = 0;
    for (int k = 0; k < 3; ++k) sum += U[z][k] * J[k][y] - U[y][k] * J[k][z];
    out[r] = alg.reduce(sum);
  }
  return out;
}

}  // namespace

std::vector<BodyMotion> body_motions(Derivation& d, const NewtonEulerTerms& terms) {
  Algebra& alg = d.alg;
  const Vec3 zero{0, 0, 0};
  std::vector<BodyMotion> out;
  Vec3 w = zero, wd = zero;
  Vec3 a = terms.gravity ? d.minus_gravity() : zero;
  // U = [wd x] + [w x]^2 (Khalil's customised Newton-Euler): U r = wd x r + w x (w x r),
  // formed once per body and used for its own COM and for its child's origin.
  Mat3 U = spatial_rate(alg, w, wd);
  for (int k = 0; k < d.n(); ++k) {
    const ex qd = terms.velocity ? ex(d.in().qd[k]) : ex(0);
    const ex qdd = terms.acceleration ? ex(d.in().qdd[k]) : ex(0);
    // Acceleration of the new origin as a point of the parent body.
    const Vec3 a_point = alg.add(alg.mul(U, d.offset(k)), a);
    const Vec3 wc = d.to_child(k, w), wdc = d.to_child(k, wd);
    a = d.to_child(k, a_point);
    if (d.revolute(k)) {
      w = alg.reduce(Vec3{wc[0], wc[1], wc[2] + qd});
      wd = alg.reduce(Vec3{wdc[0] + wc[1] * qd, wdc[1] - wc[0] * qd, wdc[2] + qdd});
    } else {
      w = wc;
      wd = wdc;
      a = alg.reduce(Vec3{a[0] + 2 * w[1] * qd, a[1] - 2 * w[0] * qd, a[2] + qdd});
    }
    U = spatial_rate(alg, w, wd);
    out.push_back({w, wd, a, U});
  }
  return out;
}

std::pair<Vec3, Vec3> wrench_to_parent(Derivation& d, int k, const Vec3& f, const Vec3& m) {
  const Vec3 fp = d.to_parent(k, f);
  return {fp, d.alg.add(d.to_parent(k, m), d.alg.cross(d.offset(k), fp))};
}

std::vector<ex> newton_euler(Derivation& d, const NewtonEulerTerms& terms) {
  Algebra& alg = d.alg;
  const int n = d.n();
  const std::vector<BodyMotion> motion = body_motions(d, terms);
  std::vector<Vec3> F(n), N(n);
  for (int k = 0; k < n; ++k) {
    const auto& [w, wd, a, U] = motion[k];
    const BodyInertia& b = d.body(k).inertia;
    // F = m a + wd x h + w x (w x h) = m a + U h;  N = I wd + w x (I w) + h x a.
    F[k] = alg.add(alg.scale(b.mass, a), alg.mul(U, b.h));
    const int off_diagonal = !b.I[0][1].is_zero() + !b.I[0][2].is_zero() + !b.I[1][2].is_zero();
    const Vec3 inertial = off_diagonal <= 1
                              ? alg.add(alg.mul(b.I, wd), gyroscopic(alg, w, b.I))
                              : inertia_moment(alg, U, b.I);
    N[k] = alg.add(inertial, alg.cross(b.h, a));
  }
  std::vector<ex> tau(n);
  Vec3 f{0, 0, 0}, m{0, 0, 0};
  for (int k = n - 1; k >= 0; --k) {
    if (k + 1 < n) {
      const auto [fp, mp] = wrench_to_parent(d, k + 1, f, m);
      m = alg.add(mp, N[k]);
      f = alg.add(fp, F[k]);
    } else {
      f = F[k];
      m = N[k];
    }
    tau[k] = d.revolute(k) ? m[2] : f[2];
  }
  return tau;
}

}  // namespace dhgen
