// The algorithms, written once over exact symbolic values. Every vector component that is
// not trivial becomes a temporary as soon as it is formed (program.hpp), which is what keeps
// the PUMA 560's mass matrix at a few hundred operations instead of ~17,000 expanded terms.
//
// Dynamics run link by link in the joint frames of chain.hpp (Craig's Newton-Euler, the
// composite-rigid-body algorithm); base-frame kinematics accumulate the angles of
// consecutive parallel joints, so that cos(q2 + q3) appears instead of products of sines.
#include "derive.hpp"

#include "simplify.hpp"

namespace dhgen {

using GiNaC::ex;

namespace {

bool is_identity(const Mat3& R) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!R[i][j].is_equal(i == j ? 1 : 0)) return false;
  return true;
}

class Deriver {
 public:
  Deriver(const Chain& chain, Recorder& rec) : ch_(chain), rec_(rec) {}

  ex I(const ex& e) { return rec_.intern(simplify_trig(e.expand())); }
  Vec3 I(const Vec3& v) { return {I(v[0]), I(v[1]), I(v[2])}; }

  Vec3 add(const Vec3& a, const Vec3& b) { return I(Vec3{a[0] + b[0], a[1] + b[1], a[2] + b[2]}); }
  Vec3 scale(const ex& k, const Vec3& a) { return I(Vec3{k * a[0], k * a[1], k * a[2]}); }
  Vec3 cross(const Vec3& a, const Vec3& b) {
    return I(Vec3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]});
  }
  ex dot(const Vec3& a, const Vec3& b) { return I(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]); }
  Vec3 mul(const Mat3& m, const Vec3& v) {
    return I(Vec3{m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
                  m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
                  m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2]});
  }
  Vec3 mul_transposed(const Mat3& m, const Vec3& v) {
    return I(Vec3{m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
                  m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
                  m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2]});
  }
  Vec3 rot_z(const ex& c, const ex& s, const Vec3& v) {
    return I(Vec3{c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]});
  }
  Vec3 rot_z_transposed(const ex& c, const ex& s, const Vec3& v) {
    return I(Vec3{c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]});
  }

  const Body& body(int k) const { return ch_.bodies[k]; }
  int n() const { return static_cast<int>(ch_.bodies.size()); }
  const Inputs& in() const { return ch_.in; }

  /// Origin of joint frame k in its parent joint frame (pre.p, plus q_k along the axis for a
  /// prismatic joint).
  Vec3 offset(int k) {
    const Body& b = body(k);
    if (b.joint == JointType::revolute) return b.pre.p;
    const ex q = in().q[k];
    return I(Vec3{b.pre.p[0] + b.pre.R[0][2] * q, b.pre.p[1] + b.pre.R[1][2] * q,
                  b.pre.p[2] + b.pre.R[2][2] * q});
  }
  /// Parent joint-frame coordinates -> joint frame k: Rot_z(angle)^T pre.R^T v.
  Vec3 to_child(int k, const Vec3& v) {
    return rot_z_transposed(body(k).c, body(k).s, mul_transposed(body(k).pre.R, v));
  }
  /// Joint frame k -> parent joint-frame coordinates: pre.R Rot_z(angle) v.
  Vec3 to_parent(int k, const Vec3& v) {
    return mul(body(k).pre.R, rot_z(body(k).c, body(k).s, v));
  }

  // ---- base-frame kinematics ------------------------------------------------------------

  /// Pose of every joint frame in the base: origin o_k, axis z_k, rotation R_k.
  struct Poses {
    std::vector<Vec3> origin, axis;
    std::vector<Vec3> step;  // origin[k] - origin[k-1] (origin[-1] = base origin)
    std::vector<Mat3> rotation;
  };

  /// R_k = B Rot_z(Theta): B is materialised only where a joint's `pre` rotation is not the
  /// identity, so consecutive parallel revolute joints share one angle sum Theta.
  Poses poses() {
    Poses out;
    Mat3 B = identity_transform().R;
    ex theta = 0;
    Vec3 p{0, 0, 0};
    for (int k = 0; k < n(); ++k) {
      const Body& b = body(k);
      const Mat3 current = rotation(B, theta);
      Vec3 step = mul(current, b.pre.p);
      if (!is_identity(b.pre.R)) {
        B = rotate(current, b.pre.R);
        theta = 0;
      }
      const Vec3 z{B[0][2], B[1][2], B[2][2]};
      if (b.joint == JointType::revolute) theta = (theta + b.angle).expand();
      else step = add(step, scale(in().q[k], z));
      p = add(p, step);
      out.step.push_back(step);
      out.origin.push_back(p);
      out.axis.push_back(z);
      out.rotation.push_back(rotation(B, theta));
    }
    return out;
  }
  Mat3 rotation(const Mat3& B, const ex& theta) {
    if (theta.is_zero()) return B;
    const auto [c, s] = cos_sin(theta);
    Mat3 R;
    for (int i = 0; i < 3; ++i) {
      R[i][0] = I(B[i][0] * c + B[i][1] * s);
      R[i][1] = I(-B[i][0] * s + B[i][1] * c);
      R[i][2] = B[i][2];
    }
    return R;
  }
  Mat3 rotate(const Mat3& A, const Mat3& Bm) {
    Mat3 R;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) R[i][j] = I(A[i][0] * Bm[0][j] + A[i][1] * Bm[1][j] + A[i][2] * Bm[2][j]);
    return R;
  }
  /// Pose (position, rotation) of DH frame `f` in the base.
  std::pair<Vec3, Mat3> frame_pose(const Poses& poses, int f) {
    const FrameRef& ref = ch_.frames[f];
    if (ref.owner < 0) return {ref.offset.p, ref.offset.R};
    const Mat3& R = poses.rotation[ref.owner];
    return {add(poses.origin[ref.owner], mul(R, ref.offset.p)), rotate(R, ref.offset.R)};
  }
  /// Geometric Jacobian of the end point: columns [z_k x (p_e - o_k); z_k] or [z_k; 0].
  /// p_e - o_k is summed from the end, step by step, so that nothing cancels at run time.
  std::vector<std::array<ex, 6>> geometric_jacobian(const Poses& poses) {
    const FrameRef& tip = ch_.frames.back();
    Vec3 r = mul(poses.rotation[tip.owner], tip.offset.p);
    std::vector<std::array<ex, 6>> cols(n());
    for (int k = n() - 1; k >= 0; --k) {
      const Vec3& z = poses.axis[k];
      if (body(k).joint == JointType::prismatic) {
        cols[k] = {z[0], z[1], z[2], 0, 0, 0};
      } else {
        const Vec3 v = cross(z, r);
        cols[k] = {v[0], v[1], v[2], z[0], z[1], z[2]};
      }
      r = add(r, poses.step[k]);
    }
    return cols;
  }
  std::vector<ex> task_jacobian(const Poses& poses) {
    std::vector<ex> out;
    for (const auto& col : geometric_jacobian(poses))
      for (int row : ch_.task) out.push_back(col[row]);
    return out;
  }

  // ---- dynamics in joint frames ---------------------------------------------------------

  /// Recursive Newton-Euler (Craig, eqs. 6.45-6.53, in joint frames; moments about each
  /// joint-frame origin). Gravity enters as the base acceleration -g.
  std::vector<ex> newton_euler(bool with_qd, bool with_qdd, bool with_gravity) {
    const Vec3 zero{0, 0, 0};
    std::vector<Vec3> F(n()), N(n());
    Vec3 w = zero, wd = zero;
    Vec3 a = with_gravity ? Vec3{-ch_.gravity[0], -ch_.gravity[1], -ch_.gravity[2]} : zero;
    // U = [wd x] + [w x]^2 (Khalil's customised Newton-Euler): U r = wd x r + w x (w x r),
    // formed once per body and used for its own COM and for its child's origin.
    Mat3 U = spatial_rate(w, wd);
    for (int k = 0; k < n(); ++k) {
      const ex qd = with_qd ? ex(in().qd[k]) : ex(0);
      const ex qdd = with_qdd ? ex(in().qdd[k]) : ex(0);
      // Acceleration of the new origin as a point of the parent body.
      const Vec3 a_point = add(mul(U, offset(k)), a);
      const Vec3 wc = to_child(k, w), wdc = to_child(k, wd);
      a = to_child(k, a_point);
      if (body(k).joint == JointType::revolute) {
        w = I(Vec3{wc[0], wc[1], wc[2] + qd});
        wd = I(Vec3{wdc[0] + wc[1] * qd, wdc[1] - wc[0] * qd, wdc[2] + qdd});
      } else {
        w = wc;
        wd = wdc;
        a = I(Vec3{a[0] + 2 * w[1] * qd, a[1] - 2 * w[0] * qd, a[2] + qdd});
      }
      U = spatial_rate(w, wd);
      const BodyInertia& b = body(k).inertia;
      // F = m a + wd x h + w x (w x h) = m a + U h;  N = I wd + w x (I w) + h x a.
      F[k] = add(scale(b.mass, a), mul(U, b.h));
      const int off_diagonal = !b.I[0][1].is_zero() + !b.I[0][2].is_zero() + !b.I[1][2].is_zero();
      const bool sparse = off_diagonal <= 1;
      const Vec3 gyro = sparse ? gyroscopic(w, b.I) : cross(w, mul(b.I, w));
      N[k] = add(add(mul(b.I, wd), gyro), cross(b.h, a));
    }
    std::vector<ex> tau(n());
    Vec3 f = zero, m = zero;
    for (int k = n() - 1; k >= 0; --k) {
      if (k + 1 < n()) {
        const Vec3 fp = to_parent(k + 1, f);
        m = add(add(to_parent(k + 1, m), cross(offset(k + 1), fp)), N[k]);
        f = add(fp, F[k]);
      } else {
        f = F[k];
        m = N[k];
      }
      tau[k] = body(k).joint == JointType::revolute ? m[2] : f[2];
    }
    return tau;
  }

  /// Gravity torque from composite first moments (no velocities, so no Newton-Euler): with
  /// a_k = -g in joint frame k and h^c_k, m^c_k the first moment and mass of bodies k..n about
  /// origin k, g_k = (h^c_k x a_k)_z for a revolute joint, m^c_k (a_k)_z for a prismatic one.
  std::vector<ex> gravity_torque() {
    std::vector<Vec3> a(n());
    Vec3 acc{-ch_.gravity[0], -ch_.gravity[1], -ch_.gravity[2]};
    for (int k = 0; k < n(); ++k) a[k] = acc = to_child(k, acc);
    std::vector<ex> tau(n());
    ex mass = 0;
    Vec3 h{0, 0, 0};
    for (int k = n() - 1; k >= 0; --k) {
      if (k + 1 < n()) {
        // h^c_k = h_k + pre.R Rot_z h^c_{k+1} + m^c_{k+1} r_{k+1}.
        const Vec3 moved = add(mul(body(k + 1).pre.R, rot_z(body(k + 1).c, body(k + 1).s, h)),
                               scale(mass, offset(k + 1)));
        h = add(moved, body(k).inertia.h);
      } else {
        h = body(k).inertia.h;
      }
      mass = I(mass + body(k).inertia.mass);
      tau[k] = body(k).joint == JointType::revolute ? I(h[0] * a[k][1] - h[1] * a[k][0])
                                                    : I(mass * a[k][2]);
    }
    return tau;
  }

  /// Inertia of a body moved from joint frame k into its parent joint frame:
  /// rotate by Rot_z(angle) then pre.R, shift the origin by r:
  /// h' = R h + m r,  I' = R I R^T - [h'' x][r x] - [r x][h'' x] - m [r x]^2 with h'' = R h.
  BodyInertia to_parent(int k, const BodyInertia& b) {
    BodyInertia z = rotate_about_z(body(k).c, body(k).s, b);
    const Mat3& R = body(k).pre.R;
    BodyInertia out;
    out.mass = b.mass;
    const Vec3 h = mul(R, z.h);
    Mat3 RI;
    for (int j = 0; j < 3; ++j) {
      const Vec3 col = mul(R, Vec3{z.I[0][j], z.I[1][j], z.I[2][j]});
      for (int i = 0; i < 3; ++i) RI[i][j] = col[i];
    }
    for (int i = 0; i < 3; ++i) {
      const Vec3 row = mul(R, RI[i]);
      for (int j = 0; j < 3; ++j) out.I[i][j] = row[j];
    }
    const Vec3 r = offset(k);
    out.h = add(h, scale(b.mass, r));
    const Mat3 hx = skew(h), rx = skew(r);
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        ex shift = 0;
        for (int l = 0; l < 3; ++l)
          shift += hx[i][l] * rx[l][j] + rx[i][l] * hx[l][j] + b.mass * rx[i][l] * rx[l][j];
        out.I[i][j] = I(out.I[i][j] - shift);
        out.I[j][i] = out.I[i][j];
      }
    return out;
  }
  /// w x (I w) as constant combinations of the products w_i w_j, which spatial_rate has
  /// already formed: for a diagonal inertia, one multiplication per component (for a full
  /// one, I w and a cross product are cheaper).
  Vec3 gyroscopic(const Vec3& w, const Mat3& In) {
    const auto p = [&](int i, int j) { return I(w[i] * w[j]); };
    Vec3 out;
    for (int r = 0; r < 3; ++r) {
      const int y = (r + 1) % 3, z = (r + 2) % 3;  // (w x v)_r = w_y v_z - w_z v_y
      ex sum = 0;
      for (int c = 0; c < 3; ++c) sum += In[z][c] * p(y, c) - In[y][c] * p(z, c);
      out[r] = I(sum);
    }
    return out;
  }
  /// [wd x] + [w x]^2, whose entries are w_i w_j - |w|^2 delta_ij +- wd_k.
  Mat3 spatial_rate(const Vec3& w, const Vec3& wd) {
    const ex xx = I(w[0] * w[0]), yy = I(w[1] * w[1]), zz = I(w[2] * w[2]);
    const ex xy = I(w[0] * w[1]), yz = I(w[1] * w[2]), xz = I(w[0] * w[2]);
    return {Vec3{I(-yy - zz), I(xy - wd[2]), I(xz + wd[1])},
            Vec3{I(xy + wd[2]), I(-xx - zz), I(yz - wd[0])},
            Vec3{I(xz - wd[1]), I(yz + wd[0]), I(-xx - yy)}};
  }
  static Mat3 skew(const Vec3& v) {
    return {Vec3{0, -v[2], v[1]}, Vec3{v[2], 0, -v[0]}, Vec3{-v[1], v[0], 0}};
  }
  /// Rot_z I Rot_z^T through the double angle: with A = (Ixx + Iyy)/2, D = (Ixx - Iyy)/2,
  /// Ixx' = A + cos2 D - sin2 Ixy, Iyy' = A - (cos2 D - sin2 Ixy), Ixy' = sin2 D + cos2 Ixy.
  BodyInertia rotate_about_z(const ex& c, const ex& s, const BodyInertia& b) {
    if (s.is_zero() && c.is_equal(1)) return b;
    BodyInertia out = b;
    out.h = rot_z(c, s, b.h);
    const ex c2 = I(c * c - s * s), s2 = I(2 * c * s);
    const ex A = I((b.I[0][0] + b.I[1][1]) / 2), D = I((b.I[0][0] - b.I[1][1]) / 2);
    const ex X = I(c2 * D - s2 * b.I[0][1]);
    out.I[0][0] = I(A + X);
    out.I[1][1] = I(A - X);
    out.I[0][1] = out.I[1][0] = I(s2 * D + c2 * b.I[0][1]);
    const Vec3 xz = rot_z(c, s, Vec3{b.I[0][2], b.I[1][2], 0});
    out.I[0][2] = out.I[2][0] = xz[0];
    out.I[1][2] = out.I[2][1] = xz[1];
    return out;
  }

  /// Composite-rigid-body algorithm (Featherstone, RBDA 6.2) in joint frames.
  std::vector<ex> mass_matrix() {
    std::vector<BodyInertia> Ic;
    for (int k = 0; k < n(); ++k) Ic.push_back(body(k).inertia);
    for (int k = n() - 1; k > 0; --k) {
      const BodyInertia moved = to_parent(k, Ic[k]);
      BodyInertia& p = Ic[k - 1];
      p.mass = I(p.mass + moved.mass);
      p.h = add(p.h, moved.h);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) p.I[i][j] = I(p.I[i][j] + moved.I[i][j]);
    }
    std::vector<ex> M(n() * n());
    for (int k = 0; k < n(); ++k) {
      const BodyInertia& c = Ic[k];
      // Force and moment (about the origin) that unit motion of joint k needs.
      Vec3 f, m;
      if (body(k).joint == JointType::revolute) {
        f = {-c.h[1], c.h[0], 0};
        m = {c.I[0][2], c.I[1][2], c.I[2][2]};
      } else {
        f = {0, 0, c.mass};
        m = {c.h[1], -c.h[0], 0};
      }
      M[k * n() + k] = body(k).joint == JointType::revolute ? m[2] : f[2];
      for (int j = k; j > 0; --j) {
        f = to_parent(j, f);
        m = add(to_parent(j, m), cross(offset(j), f));
        const ex value = body(j - 1).joint == JointType::revolute ? m[2] : f[2];
        M[k * n() + (j - 1)] = value;
        M[(j - 1) * n() + k] = value;
      }
    }
    return M;
  }

  /// T = sum 1/2 m v.v + v.(w x h) + 1/2 w.I w, with v the velocity of each joint-frame origin.
  ex kinetic_energy() {
    Vec3 w{0, 0, 0}, v{0, 0, 0};
    ex T = 0;
    for (int k = 0; k < n(); ++k) {
      const ex qd = in().qd[k];
      const Vec3 vp = add(v, cross(w, offset(k)));
      const Vec3 wc = to_child(k, w);
      v = to_child(k, vp);
      if (body(k).joint == JointType::revolute) w = I(Vec3{wc[0], wc[1], wc[2] + qd});
      else {
        w = wc;
        v = I(Vec3{v[0], v[1], v[2] + qd});
      }
      const BodyInertia& b = body(k).inertia;
      T += I(b.mass * dot(v, v) / 2 + dot(v, cross(w, b.h)) + dot(w, mul(b.I, w)) / 2);
    }
    return I(T);
  }

  /// V = -g . (sum m_k o_k + R_k h_k + h_base).
  ex potential_energy(const Poses& poses) {
    Vec3 moment = ch_.base_inertia.h;
    for (int k = 0; k < n(); ++k) {
      const BodyInertia& b = body(k).inertia;
      moment = add(moment, add(scale(b.mass, poses.origin[k]), mul(poses.rotation[k], b.h)));
    }
    return I(-dot(ch_.gravity, moment));
  }

 private:
  const Chain& ch_;
  Recorder& rec_;
};

std::vector<ex> flatten(const Vec3& p, const Mat3& R) {
  std::vector<ex> out(p.begin(), p.end());
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) out.push_back(R[i][j]);
  return out;
}

KernelProgram kernel(const std::string& name, const std::string& summary, int rows, int cols,
                     bool qd, bool qdd, const Recorder& rec, const std::vector<ex>& outputs) {
  return {name, summary, qd, qdd, rows, cols, rec.program(outputs)};
}

}  // namespace

std::vector<KernelProgram> derive_kernels(const Chain& chain) {
  const int n = static_cast<int>(chain.bodies.size());
  const int m = static_cast<int>(chain.task.size());
  const int frames = static_cast<int>(chain.frames.size());
  std::vector<KernelProgram> out;

  {
    Recorder rec;
    Deriver d(chain, rec);
    const auto poses = d.poses();
    const auto [p, R] = d.frame_pose(poses, frames - 1);
    out.push_back(kernel("fk", "end point position (3) and orientation (3x3)", 12, 1, false,
                         false, rec, flatten(p, R)));
  }
  {
    Recorder rec;
    Deriver d(chain, rec);
    const auto poses = d.poses();
    std::vector<ex> all;
    for (int f = 0; f < frames; ++f) {
      const auto [p, R] = d.frame_pose(poses, f);
      const auto flat = flatten(p, R);
      all.insert(all.end(), flat.begin(), flat.end());
    }
    out.push_back(kernel("frames", "every DH frame: position (3) and rotation (3x3)", 12, frames,
                         false, false, rec, all));
  }
  {
    Recorder rec;
    Deriver d(chain, rec);
    out.push_back(kernel("jacobian", "task-row position Jacobian du/dq", m, n, false, false, rec,
                         d.task_jacobian(d.poses())));
  }
  {
    Recorder rec;
    Deriver d(chain, rec);
    std::vector<ex> all;
    for (const auto& col : d.geometric_jacobian(d.poses())) all.insert(all.end(), col.begin(), col.end());
    out.push_back(kernel("jacobian_geometric", "geometric Jacobian [v; w] of the end point", 6,
                         n, false, false, rec, all));
  }
  {
    Recorder rec;
    Deriver d(chain, rec);
    const Program J = rec.program(d.task_jacobian(d.poses()));
    GiNaC::exmap seeds;
    for (int k = 0; k < n; ++k) seeds[chain.in.q[k]] = chain.in.qd[k];
    out.push_back(kernel("jacobian_dot", "time derivative of the task-row Jacobian", m, n, true,
                         false, rec, differentiate(J, seeds, rec)));
  }
  {
    Recorder rec;
    Deriver d(chain, rec);
    out.push_back(kernel("mass_matrix", "joint-space inertia matrix M(q)", n, n, false, false,
                         rec, d.mass_matrix()));
  }
  {
    // Christoffel form: with D_j = dM/dq_j and u_j = D_j qd,
    // C_kj = 1/2 (Mdot_kj + (u_j)_k - (u_k)_j), Mdot = sum_j D_j qd_j (docs/methods.md §4).
    Recorder rec;
    Deriver d(chain, rec);
    const Program M = rec.program(d.mass_matrix());
    std::vector<std::vector<ex>> D(n);
    for (int j = 0; j < n; ++j) D[j] = differentiate(M, {{chain.in.q[j], 1}}, rec);
    std::vector<std::vector<ex>> u(n, std::vector<ex>(n));
    std::vector<ex> Mdot(n * n, 0);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        ex sum = 0;
        for (int i = 0; i < n; ++i) {
          sum += D[j][i * n + k] * chain.in.qd[i];
          Mdot[i * n + k] += D[j][i * n + k] * chain.in.qd[j];
        }
        u[j][k] = d.I(sum);
      }
    std::vector<ex> C(n * n);
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) C[j * n + k] = d.I((Mdot[j * n + k] + u[j][k] - u[k][j]) / 2);
    out.push_back(kernel("coriolis", "Coriolis matrix C(q, qd), Christoffel form", n, n, true,
                         false, rec, C));
  }
  {
    Recorder rec;
    Deriver d(chain, rec);
    out.push_back(kernel("gravity", "gravity torque g(q) = dV/dq", n, 1, false, false, rec,
                         d.gravity_torque()));
  }
  {
    Recorder rec;
    Deriver d(chain, rec);
    out.push_back(kernel("inverse_dynamics", "tau = M qdd + C qd + g (Newton-Euler)", n, 1, true,
                         true, rec, d.newton_euler(true, true, true)));
  }
  {
    Recorder rec;
    Deriver d(chain, rec);
    out.push_back(kernel("kinetic_energy", "kinetic energy T", 1, 1, true, false, rec,
                         {d.kinetic_energy()}));
  }
  {
    Recorder rec;
    Deriver d(chain, rec);
    out.push_back(kernel("potential_energy", "potential energy V", 1, 1, false, false, rec,
                         {d.potential_energy(d.poses())}));
  }
  return out;
}

}  // namespace dhgen
