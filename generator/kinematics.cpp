// Base-frame kinematics: poses of the joint frames and DH frames, the geometric Jacobian.
#include "algorithms.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

/// B Rot_z(theta).
Mat3 rotation(Algebra& alg, const Mat3& B, const ex& theta) {
  if (theta.is_zero()) return B;
  const auto [c, s] = cos_sin(theta);
  Mat3 R;
  for (int i = 0; i < 3; ++i) {
    R[i][0] = alg.reduce(B[i][0] * c + B[i][1] * s);
    R[i][1] = alg.reduce(-B[i][0] * s + B[i][1] * c);
    R[i][2] = B[i][2];
  }
  return R;
}

}  // namespace

/// R_k = B Rot_z(Theta): B is materialised only where a joint's `pre` rotation is not the
/// identity, so consecutive parallel revolute joints share one angle sum Theta.
Poses joint_poses(Derivation& d) {
  Algebra& alg = d.alg;
  Poses out;
  Mat3 B = identity3();
  ex theta = 0;
  Vec3 p{0, 0, 0};
  for (int k = 0; k < d.n(); ++k) {
    const Body& b = d.body(k);
    const Mat3 current = rotation(alg, B, theta);
    Vec3 step = alg.mul(current, b.pre.p);
    if (!is_identity(b.pre.R)) {
      B = alg.mul(current, b.pre.R);
      theta = 0;
    }
    const Vec3 z = column(B, 2);
    if (d.revolute(k))
      theta = (theta + b.angle).expand();
    else
      step = alg.add(step, alg.scale(d.in().q[k], z));
    p = alg.add(p, step);
    out.step.push_back(step);
    out.origin.push_back(p);
    out.axis.push_back(z);
    out.rotation.push_back(rotation(alg, B, theta));
  }
  return out;
}

std::pair<Vec3, Mat3> frame_pose(Derivation& d, const Poses& poses, int f) {
  const FrameRef& ref = d.chain.frames[f];
  if (ref.owner < 0) return {ref.offset.p, ref.offset.R};
  const Mat3& R = poses.rotation[ref.owner];
  return {d.alg.add(poses.origin[ref.owner], d.alg.mul(R, ref.offset.p)),
          d.alg.mul(R, ref.offset.R)};
}

/// Columns [z_k x (p_e - o_k); z_k] (revolute) or [z_k; 0] (prismatic). p_e - o_k is summed
/// from the end, step by step, so that nothing cancels at run time.
std::vector<std::array<ex, 6>> geometric_jacobian(Derivation& d, const Poses& poses) {
  const FrameRef& tip = d.chain.frames.back();
  Vec3 r = d.alg.mul(poses.rotation[tip.owner], tip.offset.p);
  std::vector<std::array<ex, 6>> cols(d.n());
  for (int k = d.n() - 1; k >= 0; --k) {
    const Vec3& z = poses.axis[k];
    if (d.revolute(k)) {
      const Vec3 v = d.alg.cross(z, r);
      cols[k] = {v[0], v[1], v[2], z[0], z[1], z[2]};
    } else {
      cols[k] = {z[0], z[1], z[2], 0, 0, 0};
    }
    r = d.alg.add(r, poses.step[k]);
  }
  return cols;
}

std::vector<ex> task_jacobian(Derivation& d, const Poses& poses) {
  std::vector<ex> out;
  for (const auto& col : geometric_jacobian(d, poses))
    for (int row : d.chain.task) out.push_back(col[row]);
  return out;
}

}  // namespace dhgen
