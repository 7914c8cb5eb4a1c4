// Recursive Newton-Euler inverse dynamics (Craig, eqs. 6.45-6.53) in joint frames, moments
// about each joint-frame origin; gravity enters as the base acceleration -g.
#include <tuple>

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
  bool only_zz = true;  // a rotor about z: (Izz w_z) (w_y, -w_x, 0), one product fewer
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) only_zz = only_zz && (In[i][j].is_zero() || (i == 2 && j == 2));
  if (only_zz) {
    const ex spin = alg.reduce(In[2][2] * w[2]);
    return {alg.reduce(spin * w[1]), alg.reduce(-spin * w[0]), 0};
  }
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
/// Component r (with y, z the next axes) is U_zr J_ry - U_yr J_rz + (U_zz - U_yy) J_yz
/// + U_zy J_yy - U_yz J_zz, where U_zz - U_yy = w_z^2 - w_y^2, and the last pair is
/// 2 J_yy w_y w_z when I_rr = J_yy + J_zz = 0 (as grouping leaves Iyy) or 2 J_yy wd_r when
/// J_yy = J_zz.
Vec3 inertia_moment(Algebra& alg, const Vec3& w, const Vec3& wd, const Mat3& U, const Mat3& I) {
  const ex half_trace = (I[0][0] + I[1][1] + I[2][2]) / 2;
  Mat3 J;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) J[i][j] = alg.reduce((i == j ? half_trace : ex(0)) - I[i][j]);
  const auto p = [&](int i, int j) { return alg.reduce(w[i] * w[j]); };
  Vec3 out;
  for (int r = 0; r < 3; ++r) {
    const int y = (r + 1) % 3, z = (r + 2) % 3;
    ex sum = U[z][r] * J[r][y] - U[y][r] * J[r][z];
    if (!J[y][z].is_zero()) sum += alg.reduce(p(z, z) - p(y, y)) * J[y][z];
    if (I[r][r].is_zero())  // J_yy + J_zz
      sum += 2 * J[y][y] * p(y, z);
    else if ((I[z][z] - I[y][y]).expand().is_zero())  // J_yy - J_zz
      sum += 2 * J[y][y] * wd[r];
    else
      sum += U[z][y] * J[y][y] - U[y][z] * J[z][z];
    out[r] = alg.reduce(sum);
  }
  return out;
}

/// The constant coefficient most terms c t of the bodies' forces m a + U h share (1 if fewer
/// than three do). Forces enter the torques only linearly, through sums, turns and products with
/// constant offsets, and as the force of a prismatic joint: the backward pass can carry
/// f / sigma, in which those terms lose their multiplication and the offsets take sigma on.
ex force_scale(const Derivation& d, const std::vector<BodyMotion>& motion) {
  struct Candidate {
    GiNaC::numeric value;
    int count, body;  // how many terms; the last body with one
  };
  std::vector<Candidate> candidates;
  // A term c t, t one temporary or input, loses its multiplication when c = sigma.
  const auto note = [&](const ex& term, int body) {
    if (!GiNaC::is_a<GiNaC::mul>(term) || term.nops() != 2 ||
        !GiNaC::is_a<GiNaC::symbol>(term.op(0)) || !GiNaC::is_a<GiNaC::numeric>(term.op(1)))
      return;
    const GiNaC::numeric c = GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(term.op(1)));
    if (c == 1 || !c.is_rational()) return;
    for (Candidate& candidate : candidates)
      if (candidate.value == c) {
        ++candidate.count;
        return;
      }
    candidates.push_back({c, 1, body});
  };
  for (int k = d.n() - 1; k >= 0; --k)
    for (int i = 0; i < 3; ++i) {
      const BodyInertia& b = d.body(k).inertia;
      const Mat3& U = motion[k].U;
      const ex e =
          (b.mass * motion[k].a[i] + U[i][0] * b.h[0] + U[i][1] * b.h[1] + U[i][2] * b.h[2])
              .expand();
      if (GiNaC::is_a<GiNaC::add>(e))
        for (std::size_t t = 0; t < e.nops(); ++t) note(e.op(t), k);
      else
        note(e, k);
    }
  // The most terms, from three on (a whole force's worth); on ties the later body (the forces
  // of the first ones are often not needed), then the larger value: a choice that does not
  // depend on the order GiNaC keeps the terms in.
  Candidate best{1, 2, -1};
  for (const Candidate& c : candidates)
    if (std::tie(c.count, c.body) > std::tie(best.count, best.body) ||
        (c.count == best.count && c.body == best.body && c.value > best.value))
      best = c;
  return best.value;
}

}  // namespace

/// wrench_to_parent with the offset split as p = l z + r, z the joint axis in the parent's
/// axes (pre.R e_z) and r normal to it (a x for DH rows): p x (R f) = R (l e_z x f) + r x (R f).
/// The moment about the axis point is formed before turning, and r x (R f) needs only the two
/// components of R f normal to r, so where the parent's force is not needed (the first
/// joints) the third is not formed either. Newton-Euler's torques are smaller so; the other
/// algorithms, whose forces are all needed, keep wrench_to_parent. `f` is the force over
/// the constant `sigma` (force_scale).
std::pair<Vec3, Vec3> wrench_to_parent_split(Derivation& d, int k, const Vec3& f, const Vec3& m,
                                             const ex& sigma) {
  const Vec3 fp = d.to_parent(k, f), p = d.offset(k);
  const Mat3& R = d.body(k).pre.R;
  const Vec3 z{R[0][2], R[1][2], R[2][2]};
  const ex l = (z[0] * p[0] + z[1] * p[1] + z[2] * p[2]).expand();
  const Vec3 r{(sigma * (p[0] - l * z[0])).expand(), (sigma * (p[1] - l * z[1])).expand(),
               (sigma * (p[2] - l * z[2])).expand()};
  const ex sl = (sigma * l).expand();
  const Vec3 about_axis = d.alg.reduce(Vec3{m[0] - sl * f[1], m[1] + sl * f[0], m[2]});
  return {fp, d.alg.add(d.to_parent(k, about_axis), d.alg.cross(r, fp))};
}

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
      // wd = wdc + wc x (qd z). When the parent turns about an axis normal to this joint's
      // (wc_z = 0), the products wc_x qd and wc_y qd are U's w_x w_z and w_y w_z, and
      // U_xz = w_x w_z + wd_y = wdc_y, U_yz = w_y w_z - wd_x = -wdc_x: the joint rate
      // cancels, which the temporaries would hide.
      const bool normal = wc[2].is_zero();
      const auto product = [&](const ex& e) { return normal ? alg.reduce(e) : e; };
      const ex x = product(wc[0] * qd), y = product(wc[1] * qd);
      wd = alg.reduce(Vec3{wdc[0] + y, wdc[1] - x, wdc[2] + qdd});
      U = spatial_rate(alg, w, wd);
      if (normal) {
        U[0][2] = wdc[1];
        U[1][2] = alg.reduce(-wdc[0]);
      }
    } else {
      w = wc;
      wd = wdc;
      a = alg.reduce(Vec3{a[0] + 2 * w[1] * qd, a[1] - 2 * w[0] * qd, a[2] + qdd});
      U = spatial_rate(alg, w, wd);
    }
    out.push_back({w, wd, a, U});
  }
  return out;
}

std::pair<Vec3, Vec3> body_wrench(Derivation& d, int k, const BodyMotion& motion, const ex& sigma) {
  Algebra& alg = d.alg;
  const auto& [w, wd, a, U] = motion;
  const BodyInertia& b = d.body(k).inertia;
  // F = m a + wd x h + w x (w x h) = m a + U h;  N = I wd + w x (I w) + h x a.
  const Vec3 h{b.h[0] / sigma, b.h[1] / sigma, b.h[2] / sigma};
  const Vec3 F = alg.add(alg.scale(b.mass / sigma, a), alg.mul(U, h));
  const int off_diagonal = !b.I[0][1].is_zero() + !b.I[0][2].is_zero() + !b.I[1][2].is_zero();
  const Vec3 inertial = off_diagonal <= 1 ? alg.add(alg.mul(b.I, wd), gyroscopic(alg, w, b.I))
                                          : inertia_moment(alg, w, wd, U, b.I);
  return {F, alg.add(inertial, alg.cross(b.h, a))};
}

std::pair<Vec3, Vec3> wrench_to_parent(Derivation& d, int k, const Vec3& f, const Vec3& m) {
  const Vec3 fp = d.to_parent(k, f);
  return {fp, d.alg.add(d.to_parent(k, m), d.alg.cross(d.offset(k), fp))};
}

std::vector<ex> newton_euler(Derivation& d, const NewtonEulerTerms& terms) {
  Algebra& alg = d.alg;
  const int n = d.n();
  const std::vector<BodyMotion> motion = body_motions(d, terms);
  // A prismatic joint would pay for sigma in its torque and in its offset (l grows with q).
  bool revolute = true;
  for (int k = 0; k < n; ++k) revolute = revolute && d.revolute(k);
  const ex sigma = revolute ? force_scale(d, motion) : ex(1);
  std::vector<Vec3> F(n), N(n);  // F over sigma
  for (int k = 0; k < n; ++k) std::tie(F[k], N[k]) = body_wrench(d, k, motion[k], sigma);
  std::vector<ex> tau(n);
  Vec3 f{0, 0, 0}, m{0, 0, 0};  // f: the force over sigma
  for (int k = n - 1; k >= 0; --k) {
    if (k + 1 < n) {
      const auto [fp, mp] = wrench_to_parent_split(d, k + 1, f, m, sigma);
      m = alg.add(mp, N[k]);
      f = alg.add(fp, F[k]);
    } else {
      f = F[k];
      m = N[k];
    }
    tau[k] = d.revolute(k) ? m[2] : alg.reduce(sigma * f[2]);
  }
  return tau;
}

}  // namespace dhgen
