// The composite-rigid-body algorithm (Featherstone, RBDA 6.2) in joint frames: the mass
// matrix M(q).
#include <tuple>

#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

/// Rot_z I Rot_z^T through the double angle: with A = (Ixx + Iyy)/2, D = (Ixx - Iyy)/2,
/// Ixx' = A + cos2 D - sin2 Ixy, Iyy' = A - (cos2 D - sin2 Ixy), Ixy' = sin2 D + cos2 Ixy.
BodyInertia rotate_about_z(Algebra& alg, const ex& c, const ex& s, const BodyInertia& b) {
  if (s.is_zero() && c.is_equal(1)) return b;
  const auto R = [&](const ex& e) { return alg.reduce(e); };
  BodyInertia out = b;
  out.h = alg.rot_z(c, s, b.h);
  const ex c2 = R(c * c - s * s), s2 = R(2 * c * s);
  const ex A = R((b.I[0][0] + b.I[1][1]) / 2), D = R((b.I[0][0] - b.I[1][1]) / 2);
  const ex X = R(c2 * D - s2 * b.I[0][1]);
  out.I[0][0] = R(A + X);
  out.I[1][1] = R(A - X);
  out.I[0][1] = out.I[1][0] = R(s2 * D + c2 * b.I[0][1]);
  const Vec3 xz = alg.rot_z(c, s, Vec3{b.I[0][2], b.I[1][2], 0});
  out.I[0][2] = out.I[2][0] = xz[0];
  out.I[1][2] = out.I[2][1] = xz[1];
  return out;
}

}  // namespace

BodyInertia inertia_to_parent(Derivation& d, int k, const BodyInertia& b) {
  Algebra& alg = d.alg;
  const BodyInertia z = rotate_about_z(alg, d.body(k).c, d.body(k).s, b);
  const Mat3& R = d.body(k).pre.R;
  BodyInertia out;
  out.mass = b.mass;
  const Vec3 h = alg.mul(R, z.h);
  Mat3 RI;
  for (int j = 0; j < 3; ++j) {
    const Vec3 col = alg.mul(R, column(z.I, j));
    for (int i = 0; i < 3; ++i) RI[i][j] = col[i];
  }
  for (int i = 0; i < 3; ++i) {
    const Vec3 row = alg.mul(R, RI[i]);
    for (int j = 0; j < 3; ++j) out.I[i][j] = row[j];
  }
  const Vec3 r = d.offset(k);
  out.h = alg.add(h, alg.scale(b.mass, r));
  const Mat3 hx = skew(h), rx = skew(r);
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) {
      ex shift = 0;
      for (int l = 0; l < 3; ++l)
        shift += hx[i][l] * rx[l][j] + rx[i][l] * hx[l][j] + b.mass * rx[i][l] * rx[l][j];
      out.I[i][j] = alg.reduce(out.I[i][j] - shift);
      out.I[j][i] = out.I[i][j];
    }
  return out;
}

std::vector<BodyInertia> composite_inertias(Derivation& d, std::vector<BodyInertia> own) {
  Algebra& alg = d.alg;
  for (int k = d.n() - 1; k > 0; --k) {
    const BodyInertia moved = inertia_to_parent(d, k, own[k]);
    BodyInertia& p = own[k - 1];
    p.mass = alg.reduce(p.mass + moved.mass);
    p.h = alg.add(p.h, moved.h);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) p.I[i][j] = alg.reduce(p.I[i][j] + moved.I[i][j]);
  }
  return own;
}

std::vector<BodyInertia> own_inertias(const Derivation& d) {
  std::vector<BodyInertia> out;
  for (int k = 0; k < d.n(); ++k) out.push_back(d.body(k).inertia);
  return out;
}

Motion joint_axis(const Derivation& d, int k) {
  const Vec3 zero{0, 0, 0}, z{0, 0, 1};
  return d.revolute(k) ? Motion{z, zero} : Motion{zero, z};
}

Wrench inertia_times(Algebra& alg, const BodyInertia& b, const Motion& s) {
  return {alg.add(alg.scale(b.mass, s.v), alg.cross(s.w, b.h)),
          alg.add(alg.mul(b.I, s.w), alg.cross(b.h, s.v))};
}

std::vector<ex> mass_matrix(Derivation& d) {
  Algebra& alg = d.alg;
  const int n = d.n();
  const std::vector<BodyInertia> Ic = composite_inertias(d, own_inertias(d));
  std::vector<ex> M(n * n);
  for (int k = 0; k < n; ++k) {
    const BodyInertia& c = Ic[k];
    // Force and moment (about the origin) that unit motion of joint k needs: inertia_times
    // of joint_axis, whose products with 0 and 1 are written out here.
    Vec3 f, m;
    if (d.revolute(k)) {
      f = {-c.h[1], c.h[0], 0};
      m = column(c.I, 2);
    } else {
      f = {0, 0, c.mass};
      m = {c.h[1], -c.h[0], 0};
    }
    const ex own = d.revolute(k) ? m[2] : f[2];
    M[k * n + k] = d.body(k).rotor.is_zero() ? own : alg.reduce(own + d.body(k).rotor);
    for (int j = k; j > 0; --j) {
      std::tie(f, m) = wrench_to_parent(d, j, f, m);
      const ex value = d.revolute(j - 1) ? m[2] : f[2];
      M[k * n + (j - 1)] = value;
      M[(j - 1) * n + k] = value;
    }
  }
  return M;
}

}  // namespace dhgen
