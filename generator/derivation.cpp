#include "algorithms.hpp"

namespace dhgen {

Vec3 Derivation::offset(int k) {
  const Body& b = body(k);
  if (b.joint == JointType::revolute) return b.pre.p;
  const GiNaC::ex q = in().q[k];
  return alg.reduce(Vec3{b.pre.p[0] + b.pre.R[0][2] * q, b.pre.p[1] + b.pre.R[1][2] * q,
                         b.pre.p[2] + b.pre.R[2][2] * q});
}

Vec3 Derivation::to_child(int k, const Vec3& v) {
  return alg.rot_z_transposed(body(k).c, body(k).s, alg.mul_transposed(body(k).pre.R, v));
}

Vec3 Derivation::to_parent(int k, const Vec3& v) {
  return alg.mul(body(k).pre.R, alg.rot_z(body(k).c, body(k).s, v));
}

}  // namespace dhgen
