// Closed-form inverse kinematics of a six-joint arm with a spherical wrist or with three
// parallel axes, by geometric subproblems (docs/methods.md section 3, "Closed-form inverse
// kinematics"), and of the task-reduced planar 2R and PUMA-3 (at the end of this file; "Planar
// and positional sub-chains"). The generator finds the structure and the arm's geometry at
// q = 0 (generator/inverse_kinematics.cpp) and emits a
// `dhgen::ik::Geometry` and an `inverse_kinematics` kernel that calls solve() below with the
// arm's own fk and jacobian_geometric kernels (for the Newton polish). Every generated source
// of such an arm holds a copy of this file, so that it compiles with nothing but the standard
// library. Every joint angle is an atan2 of a sine and cosine found by dot and cross products,
// every root a guarded sqrt, every acos argument clamped: no NaN. The subproblems are inlined
// into solve(), whose one instance per arm reads the arm's constant geometry.
#ifndef DHGEN_KERNEL_IK_H
#define DHGEN_KERNEL_IK_H

#include <algorithm>
#include <cmath>
#include <utility>

// The DHGEN_IK_* flags are kernel_abi.h's and atan2 is kernel_sincos.h's; both come first
// wherever this file is used.

namespace dhgen::ik {

/// How the first three joints are solved once the wrist centre is known.
enum Structure {
  parallel_23 = 1,      // spherical wrist; axes 2 and 3 parallel (PUMA, KUKA, ABB, Staubli, Fanuc)
  intersecting_12 = 2,  // spherical wrist; axes 1 and 2 meet in a point o (Stanford, prismatic 3)
  parallel_234 = 3      // axes 2, 3 and 4 parallel, axes 5 and 6 meeting (Universal Robots)
};

/// The arm at q = 0 in product-of-exponentials form: fk(q) = e^{xi_1 q_1} ... e^{xi_6 q_6} M.
struct Geometry {
  int structure;
  bool prismatic3;   // joint 3 prismatic (intersecting_12 only)
  double w[6][3];    // unit joint axes
  double p[6][3];    // a point on each axis
  double c[3];       // wrist centre: where axes 4, 5 and 6 meet (parallel_234: axes 5 and 6)
  double o[3];       // where axes 1 and 2 meet (intersecting_12)
  double MR[9];      // end frame's rotation at q = 0, row-major
  double Mp[3];      // and its origin
  double v[3];       // a unit vector perpendicular to axis 6 (parallel_234: to axis 2)
  bool revolute[6];  // joint types
  double lower[6], upper[6];  // joint limits (rad or m; +-inf where none)
  double tolerance;           // a length (m): roots this close to the workspace's boundary are kept
};

using Vec = double[3];

[[gnu::always_inline]] inline double dot(const double* a, const double* b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
[[gnu::always_inline]] inline void cross(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
[[gnu::always_inline]] inline void sub(const double* a, const double* b, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = a[i] - b[i];
}

/// R(w, angle) v with sin and cos of the angle (Rodrigues).
[[gnu::always_inline]] inline void rotate(const double* w, double s, double c, const double* v,
                                          double* out) {
  Vec wxv;
  cross(w, v, wxv);
  const double k = (1 - c) * dot(w, v);
  for (int i = 0; i < 3; ++i) out[i] = c * v[i] + s * wxv[i] + k * w[i];
}

/// The rotation matrix R(w, angle), row-major.
[[gnu::always_inline]] inline void rotation(const double* w, double s, double c, double* R) {
  const double t = 1 - c;
  R[0] = c + t * w[0] * w[0], R[1] = t * w[0] * w[1] - s * w[2], R[2] = t * w[0] * w[2] + s * w[1];
  R[3] = t * w[1] * w[0] + s * w[2], R[4] = c + t * w[1] * w[1], R[5] = t * w[1] * w[2] - s * w[0];
  R[6] = t * w[2] * w[0] - s * w[1], R[7] = t * w[2] * w[1] + s * w[0], R[8] = c + t * w[2] * w[2];
}

/// A B, or A^T B (transpose_a), row-major 3x3.
[[gnu::always_inline]] inline void multiply(const double* A, const double* B, double* out,
                                            bool transpose_a = false) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += (transpose_a ? A[3 * k + i] : A[3 * i + k]) * B[3 * k + j];
      out[3 * i + j] = sum;
    }
}
/// R v, or R^T v (transpose).
[[gnu::always_inline]] inline void apply(const double* R, const double* v, double* out,
                                         bool transpose = false) {
  for (int i = 0; i < 3; ++i)
    out[i] = transpose ? R[i] * v[0] + R[3 + i] * v[1] + R[6 + i] * v[2]
                       : R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
}

/// An angle as its sine and cosine.
struct SinCos {
  double s = 0, c = 1;
};

/// Subproblem 1: the angle that turns v about the unit axis w onto u (their components
/// perpendicular to w). False (and the angle 0) when either component is below `tiny`: then
/// every angle is a solution.
/// The components are formed first, not as v . u - (w . v)(w . u), which cancels where they
/// are short (near the wrist singularity, where q4 turns a nearly axial vector).
[[gnu::always_inline]] inline bool turn(const double* w, const double* v, const double* u,
                                        double tiny, SinCos& out) {
  const double wv = dot(w, v), wu = dot(w, u);
  Vec vp, up, vxu;
  for (int i = 0; i < 3; ++i) vp[i] = v[i] - wv * w[i], up[i] = u[i] - wu * w[i];
  cross(vp, up, vxu);
  const double s = dot(w, vxu), c = dot(vp, up);
  if (dot(vp, vp) <= tiny * tiny || dot(up, up) <= tiny * tiny) return out = SinCos{}, false;
  const double r = std::sqrt(s * s + c * c);
  if (!(r > 0)) return out = SinCos{}, false;
  const double inverse = 1 / r;
  out = {s * inverse, c * inverse};
  return true;
}

/// The roots of A cos t + B sin t = K (at most two, as sines and cosines). `slack` is how far
/// |K| may exceed hypot(A, B) to count as on the boundary (one double root); `excess` gets
/// |K| - hypot(A, B) when there is no root. Returns the number of roots.
[[gnu::always_inline]] inline int trig_roots(double A, double B, double K, double slack,
                                             SinCos* roots, double& excess) {
  const double rho2 = A * A + B * B, rho = std::sqrt(rho2);
  excess = std::fabs(K) - rho;
  if (excess > slack || !(rho2 > 0)) return 0;
  const double D = rho2 - K * K;
  const double S = D > 0 ? std::sqrt(D) : 0;
  if (excess >= 0) K = K > 0 ? rho : -rho;
  roots[0] = {(B * K + A * S) / rho2, (A * K - B * S) / rho2};
  roots[1] = {(B * K - A * S) / rho2, (A * K + B * S) / rho2};
  return S > 0 ? 2 : 1;
}

/// Subproblem 2: the angles (t1, t2) with R(w1, t1) R(w2, t2) v = u, axes through one point and
/// not parallel; at most two pairs. `excess` gets how far (in the units of v) the cones about
/// the two axes miss each other when there is none; `degenerate[i]` is set where t1 is free
/// (R(w2, t2) v on axis 1: then t1 = 0 is returned).
[[gnu::always_inline]] inline int two_axes(const double* w1, const double* w2, const double* v,
                                           const double* u, double slack, double tiny,
                                           SinCos (*out)[2], bool* degenerate, double& excess) {
  const double k = dot(w1, w2), n2 = 1 - k * k;
  const double a = dot(w1, u), b = dot(w2, v);
  const double alpha = (a - k * b) / n2, beta = (b - k * a) / n2;
  // gamma^2 (1 - k^2) = |z|^2 - |alpha w1 + beta w2|^2 = |u x w1|^2 - beta^2 (1 - k^2): accurate
  // where the cones nearly touch (u near axis 1: the wrist singular), unlike |v|^2 - alpha^2 - ...
  Vec uw;
  cross(u, w1, uw);
  const double length2 = dot(u, u);
  const double g2n2 = dot(uw, uw) - beta * beta * n2;
  // Its rounding is a few ulps of |u|^2, whose square root (1e-8 |u|) would exceed any slack
  // where the cones touch: only what lies beyond it counts as a miss.
  const double rounding = 8 * 2.220446049250313e-16 * length2;
  excess = g2n2 < -rounding ? std::sqrt(-g2n2 - rounding) : 0;
  if (excess > slack) return 0;
  // Cones that touch (within rounding) meet in one line: one root, not two a rounding apart.
  const double gamma = g2n2 > tiny * tiny * length2 ? std::sqrt(g2n2 / n2) : 0;
  Vec n;
  cross(w1, w2, n);
  const int count = gamma > 0 ? 2 : 1;
  for (int i = 0; i < count; ++i) {
    const double g = i == 0 ? gamma : -gamma;
    Vec z;
    for (int j = 0; j < 3; ++j) z[j] = alpha * w1[j] + beta * w2[j] + g * n[j];
    turn(w2, v, z, tiny, out[i][1]);
    degenerate[i] = !turn(w1, z, u, tiny, out[i][0]);
  }
  return count;
}

/// The distance from o of a point x turned about the axis (w through p):
/// |R(w, t)(x - p) + p - o|^2 = E - 2 (A cos t + B sin t), between `near` and `far`.
struct Circle {
  double A, B, E, near, far;
};
[[gnu::always_inline]] inline Circle circle(const double* w, const double* p, const double* x,
                                            const double* o) {
  Vec r, q, wxr;
  sub(x, p, r);
  sub(o, p, q);
  const double wr = dot(w, r), wq = dot(w, q);
  cross(w, r, wxr);
  Circle c;
  c.A = dot(r, q) - wr * wq, c.B = dot(wxr, q);
  c.E = dot(r, r) + dot(q, q) - 2 * wr * wq;
  const double rho = std::sqrt(c.A * c.A + c.B * c.B);
  c.near = std::sqrt(std::fmax(c.E - 2 * rho, 0)), c.far = std::sqrt(c.E + 2 * rho);
  return c;
}

/// Subproblem 3: the angles t at which the circle's point lies at distance d from o; at most
/// two. `excess` gets how far d lies outside [near, far] when there is none.
[[gnu::always_inline]] inline int to_distance(const Circle& c, double d, double slack,
                                              SinCos* roots, double& excess) {
  excess = d > c.far ? d - c.far : d < c.near ? c.near - d : 0;
  if (excess > slack) return 0;
  double ignored;
  const double rho = std::sqrt(c.A * c.A + c.B * c.B);
  return trig_roots(c.A, c.B, 0.5 * (c.E - d * d), rho + 1, roots, ignored);  // clamp in slack
}
[[gnu::always_inline]] inline int to_distance(const double* w, const double* p, const double* x,
                                              const double* o, double d, double slack,
                                              SinCos* roots, double& excess) {
  return to_distance(circle(w, p, x, o), d, slack, roots, excess);
}

/// One solution as it is assembled: sines and cosines of the angles, q, and its flags. Each
/// stage takes its angles from their sines and cosines once (angle()), before the arms that
/// share them are copied.
struct Arm {
  SinCos sc[6];
  double q[6] = {0, 0, 0, 0, 0, 0};
  int flags = 0;
  void angle(int k) { q[k] = trig::atan2(sc[k].s, sc[k].c); }
};

/// G = T_target M^-1 (rotation RG row-major, translation pG) and the target of the point c.
[[gnu::always_inline]] inline void end_target(const Geometry& g, const double* pose, double* RG,
                                              double* pG, double* cG) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      RG[3 * i + j] = pose[3 * i] * g.MR[3 * j] + pose[3 * i + 1] * g.MR[3 * j + 1] +
                      pose[3 * i + 2] * g.MR[3 * j + 2];
  Vec Rm;
  apply(RG, g.Mp, Rm);
  for (int i = 0; i < 3; ++i) pG[i] = pose[9 + i] - Rm[i];
  apply(RG, g.c, cG);
  for (int i = 0; i < 3; ++i) cG[i] += pG[i];
}

/// e^{-xi t} x for a revolute joint: R(w, t)^T (x - p) + p.
[[gnu::always_inline]] inline void unturn_point(const double* w, const double* p, SinCos t,
                                                const double* x, double* out) {
  Vec r;
  sub(x, p, r);
  rotate(w, -t.s, t.c, r, out);
  for (int i = 0; i < 3; ++i) out[i] += p[i];
}

/// Joint 1 when axes 2 and 3 are parallel: rotations about axes parallel to axis 2 keep a
/// point's component along it, so w2 . e^{-xi1 q1} cG = w2 . c (subproblem 4). At most two
/// roots; none when cG lies inside the cylinder the shoulder offset leaves about axis 1
/// (`distance`: how far); cG on axis 1 leaves q1 free (q1 = 0, DHGEN_IK_SHOULDER_SINGULAR).
[[gnu::always_inline]] inline int shoulder(const Geometry& g, const double* cG, SinCos* t1,
                                           int& flag, double& distance) {
  const double *w1 = g.w[0], *w2 = g.w[1], *p1 = g.p[0];
  Vec r, n, cp;
  sub(cG, p1, r);
  cross(w1, w2, n);
  sub(g.c, p1, cp);
  const double k = dot(w1, w2), w1r = dot(w1, r);
  const double A = dot(r, w2) - k * w1r, B = dot(r, n), K = dot(w2, cp) - k * w1r;
  double excess;
  int n1 = trig_roots(A, B, K, g.tolerance, t1, excess);
  flag = 0;
  if (A * A + B * B <= 1e-24) {  // cG on axis 1: q1 is free
    if (std::fabs(K) > g.tolerance) return distance = std::fabs(K), 0;
    n1 = 1, t1[0] = SinCos{}, flag = DHGEN_IK_SHOULDER_SINGULAR;
  }
  if (n1 == 0) distance = excess;
  return n1;
}

/// Joints 3 and 2 when axes 2 and 3 are parallel: the point x beyond joint 3 (at q = 0) is to
/// reach Y (seen from joint 1's frame); rotation about axis 2 keeps the distance to p2, so
/// |e^{xi3 q3} x - p2| = |Y - p2| (subproblem 3: q3, two roots, the elbow), then the turn
/// about axis 2 (subproblem 1: q2). Fills sc[1], sc[2] and the flags of up to two arms from
/// `base`; none: `distance` gets how far Y lies outside the annulus the elbow sweeps.
[[gnu::always_inline]] inline int elbow(const Geometry& g, const double* x, const double* Y,
                                        const Arm& base, Arm* arms, double& distance) {
  const double *w2 = g.w[1], *w3 = g.w[2], *p2 = g.p[1], *p3 = g.p[2];
  Vec u, r;
  sub(Y, p2, u);
  sub(x, p3, r);
  SinCos t3[2];
  double excess;
  const int n3 = to_distance(w3, p3, x, p2, std::sqrt(dot(u, u)), g.tolerance, t3, excess);
  if (n3 == 0) distance = std::fmin(distance, excess);
  for (int j = 0; j < n3; ++j) {
    Vec v;
    rotate(w3, t3[j].s, t3[j].c, r, v);
    for (int m = 0; m < 3; ++m) v[m] += p3[m] - p2[m];
    Arm& a = arms[j];
    a = base;
    a.sc[2] = t3[j];
    a.flags |= j ? DHGEN_IK_ELBOW_DOWN : 0;
    if (!turn(w2, v, u, 1e-12, a.sc[1])) a.flags |= DHGEN_IK_SHOULDER_SINGULAR;
    a.angle(1), a.angle(2);
  }
  return n3;
}

/// Joints 1-3 when axes 2 and 3 are parallel: shoulder() then elbow() for the wrist centre.
/// At most 4 arms; `distance` gets how far outside the workspace the wrist centre lies when
/// there are none.
[[gnu::always_inline]] inline int position_parallel_23(const Geometry& g, const double* wc,
                                                       Arm* arms, double& distance) {
  SinCos t1[2];
  int flag;
  const int n1 = shoulder(g, wc, t1, flag, distance);
  if (n1 == 0) return 0;
  int count = 0;
  distance = 1e300;
  for (int i = 0; i < n1; ++i) {
    Vec Y;
    unturn_point(g.w[0], g.p[0], t1[i], wc, Y);
    Arm base;
    base.sc[0] = t1[i];
    base.angle(0);
    base.flags = flag | (i ? DHGEN_IK_SHOULDER_RIGHT : 0);
    count += elbow(g, g.c, Y, base, arms + count, distance);
  }
  return count;
}

/// Joints 1-3 when axes 1 and 2 meet in o: the wrist centre's distance from o fixes joint 3
/// (subproblem 3, or a quadratic for a prismatic joint 3), then the two intersecting axes
/// turn it into place (subproblem 2: q1, q2). At most 4 arms.
[[gnu::always_inline]] inline int position_intersecting_12(const Geometry& g, const double* wc,
                                                           Arm* arms, double& distance) {
  const double *w3 = g.w[2], *p3 = g.p[2];
  const double tiny = 1e-12;
  Vec u, r;
  sub(wc, g.o, u);
  const double d = std::sqrt(dot(u, u));
  double excess, q3[2];
  SinCos t3[2];
  int n3;
  if (g.prismatic3) {  // |c - o + q3 w3| = d
    sub(g.c, g.o, r);
    const double b = dot(w3, r), D = d * d - (dot(r, r) - b * b);
    excess = D < 0 ? std::sqrt(dot(r, r) - b * b) - d : 0;
    n3 = excess > g.tolerance ? 0 : D > 0 ? 2 : 1;
    const double S = D > 0 ? std::sqrt(D) : 0;
    q3[0] = -b + S, q3[1] = -b - S;
  } else {
    n3 = to_distance(w3, p3, g.c, g.o, d, g.tolerance, t3, excess);
  }
  if (n3 == 0) return distance = excess, 0;
  int count = 0;
  distance = 1e300;
  for (int j = 0; j < n3; ++j) {
    Vec v;
    if (g.prismatic3) {
      for (int m = 0; m < 3; ++m) v[m] = g.c[m] + q3[j] * w3[m] - g.o[m];
    } else {
      Vec x;
      sub(g.c, p3, x);
      rotate(w3, t3[j].s, t3[j].c, x, v);
      for (int m = 0; m < 3; ++m) v[m] += p3[m] - g.o[m];
    }
    SinCos pairs[2][2];
    bool free1[2];
    const int n12 = two_axes(g.w[0], g.w[1], v, u, g.tolerance, tiny, pairs, free1, excess);
    if (n12 == 0) distance = std::fmin(distance, excess);
    for (int i = 0; i < n12; ++i) {
      Arm& a = arms[count++];
      a.sc[0] = pairs[i][0], a.sc[1] = pairs[i][1], a.sc[2] = t3[j];
      a.angle(0), a.angle(1);
      if (g.prismatic3)
        a.q[2] = q3[j];
      else
        a.angle(2);
      a.flags = (i ? DHGEN_IK_SHOULDER_RIGHT : 0) | (j ? DHGEN_IK_ELBOW_DOWN : 0) |
                (free1[i] ? DHGEN_IK_SHOULDER_SINGULAR : 0);
    }
  }
  return count;
}

/// (R1 R2 R3)^T x: a vector of the base frame seen from beyond joint 3.
[[gnu::always_inline]] inline void unturn_123(const Geometry& g, const Arm& a, const double* x,
                                              double* out) {
  Vec y, z;
  rotate(g.w[0], -a.sc[0].s, a.sc[0].c, x, y);
  rotate(g.w[1], -a.sc[1].s, a.sc[1].c, y, g.revolute[2] ? z : out);
  if (g.revolute[2]) rotate(g.w[2], -a.sc[2].s, a.sc[2].c, z, out);
}

/// Joints 4-6 of one arm with a spherical wrist: R36 = (R1 R2 R3)^T RG = R4 R5 R6; axes 4 and
/// 5 take axis 6 to R36 w6 (subproblem 2: q4, q5, the wrist flipped or not), then axis 6 turns
/// v into R5^T R4^T R36 v (subproblem 1: q6). `Gw6`, `Gv`: RG w6 and RG v. At most 2
/// solutions; a free q4 (axes 4 and 6 in line, the wrist singular) is 0 and flagged.
[[gnu::always_inline]] inline int orientation(const Geometry& g, const double* Gw6,
                                              const double* Gv, const Arm& arm, Arm* out) {
  Vec u, x;
  unturn_123(g, arm, Gw6, u);
  unturn_123(g, arm, Gv, x);
  SinCos pairs[2][2];
  bool free4[2];
  double excess;
  const int n45 = two_axes(g.w[3], g.w[4], g.w[5], u, 1e-9, 1e-12, pairs, free4, excess);
  for (int i = 0; i < n45; ++i) {
    Vec y, u6;
    rotate(g.w[3], -pairs[i][0].s, pairs[i][0].c, x, y);
    rotate(g.w[4], -pairs[i][1].s, pairs[i][1].c, y, u6);
    out[i] = arm;
    out[i].sc[3] = pairs[i][0], out[i].sc[4] = pairs[i][1];
    turn(g.w[5], g.v, u6, 1e-12, out[i].sc[5]);
    out[i].angle(3), out[i].angle(4), out[i].angle(5);
    out[i].flags |= (i ? DHGEN_IK_WRIST_FLIP : 0) | (free4[i] ? DHGEN_IK_WRIST_SINGULAR : 0);
  }
  return n45;
}

/// Every candidate of an arm with a spherical wrist: the wrist centre's position (joints 1-3),
/// then the orientation (joints 4-6). At most 8.
[[gnu::always_inline]] inline int spherical_wrist(const Geometry& g, const double* RG,
                                                  const double* wc, Arm* out, double& distance) {
  Arm arms[4];
  const int n_arms = g.structure == parallel_23 ? position_parallel_23(g, wc, arms, distance)
                                                : position_intersecting_12(g, wc, arms, distance);
  Vec Gw6, Gv;
  apply(RG, g.w[5], Gw6);
  apply(RG, g.v, Gv);
  int n = 0;
  for (int i = 0; i < n_arms; ++i) n += orientation(g, Gw6, Gv, arms[i], out + n);
  return n;
}

/// The angle sum of the parallel joints 2-4, t234 = q2 + s3 q3 + s4 q4 (s_k = w2 . w_k = +-1),
/// gives q4 = s4 (t234 - q2 - s3 q3).
[[gnu::always_inline]] inline SinCos fourth_of_parallel(const Geometry& g, SinCos t234, SinCos t2,
                                                        SinCos t3) {
  const double s3 = dot(g.w[1], g.w[2]) > 0 ? 1 : -1, s4 = dot(g.w[1], g.w[3]) > 0 ? 1 : -1;
  // t234 - q2, then - s3 q3
  const double s = t234.s * t2.c - t234.c * t2.s, c = t234.c * t2.c + t234.s * t2.s;
  const double s23 = s * t3.c - s3 * c * t3.s, c23 = c * t3.c + s3 * s * t3.s;
  return {s4 * s23, c23};
}

/// q5 of an arm with axes 2-4 parallel: w2 . R5 w6 = v . w6, v = RG^T R1 w2 (subproblem 4).
/// With axis 5 perpendicular to axes 2 and 6, w2 = cos b w6 + sin b (w5 x w6) and the equation
/// is cos(q5 - b) = v . w6, so q5 = b +- atan2(|v x w6|, v . w6): the sine from the cross
/// product, exact where the root is double (the wrist singular), unlike sqrt(1 - (v . w6)^2).
[[gnu::always_inline]] inline int wrist_roots(const Geometry& g, const double* v, SinCos* t5) {
  const double *w2 = g.w[1], *w5 = g.w[4], *w6 = g.w[5];
  Vec n56, vxw;
  cross(w5, w6, n56);
  cross(v, w6, vxw);
  const double cb = dot(w2, w6), sb = dot(w2, n56);
  const double c = dot(v, w6), s = std::sqrt(dot(vxw, vxw)), r = std::sqrt(c * c + s * s);
  if (!(r > 0)) return 0;
  for (int i = 0; i < 2; ++i) {
    const double sp = (i ? -s : s) / r, cp = c / r;
    t5[i] = {sp * cb + cp * sb, cp * cb - sp * sb};
  }
  return s > 0 ? 2 : 1;
}

/// e^{-xi1 q1} G e^{-xi6 q6} e^{-xi5 q5} x for the arm's q1, q5, q6.
[[gnu::always_inline]] inline void planar_point(const Geometry& g, const double* RG,
                                                const double* pG, const Arm& a, const double* x,
                                                double* Y) {
  Vec y1, y2, y3;
  unturn_point(g.w[4], g.p[4], a.sc[4], x, y1);
  unturn_point(g.w[5], g.p[5], a.sc[5], y1, y2);
  apply(RG, y2, y3);
  for (int m = 0; m < 3; ++m) y3[m] += pG[m];
  unturn_point(g.w[0], g.p[0], a.sc[0], y3, Y);
}

/// Joints 2-4 once q1, q5 and q6 are known: H = e^{-xi1 q1} G e^{-xi6 q6} e^{-xi5 q5} =
/// e^{xi2 q2} e^{xi3 q3} e^{xi4 q4}, a planar 3R: the point p4 of axis 4 to H p4 by elbow()
/// (q3, q2), then q4 from H's angle about axis 2. At most 2 arms.
[[gnu::always_inline]] inline int planar_234(const Geometry& g, const double* RG, const double* pG,
                                             const Arm& base, Arm* out, double& distance) {
  Vec x1, x2, x3, Hv;  // H's rotation applied to v (perpendicular to axis 2)
  rotate(g.w[4], -base.sc[4].s, base.sc[4].c, g.v, x1);
  rotate(g.w[5], -base.sc[5].s, base.sc[5].c, x1, x2);
  apply(RG, x2, x3);
  rotate(g.w[0], -base.sc[0].s, base.sc[0].c, x3, Hv);
  SinCos t234;
  turn(g.w[1], g.v, Hv, 1e-12, t234);
  Vec Y;
  planar_point(g, RG, pG, base, g.p[3], Y);
  const int n3 = elbow(g, g.p[3], Y, base, out, distance);
  for (int m = 0; m < n3; ++m) {
    out[m].sc[3] = fourth_of_parallel(g, t234, out[m].sc[1], out[m].sc[2]);
    out[m].angle(3);
  }
  return n3;
}

/// The wrist singular (axis 6 parallel to axes 2-4 within rounding): q6 is free, and the
/// elbow may not reach H p4 with the q6 found. Then q6 is chosen on that family so that it
/// does: turning about axis 6 moves e^{-xi5 q5} p4 on a circle, whose distance from
/// o = G^-1 e^{xi1 q1} p2 is |H p4 - p2|; subproblem 3 puts it as near the middle of the
/// elbow's annulus as the circle allows (an elbow well away from its own singularity), the
/// root nearest the q6 found. False when the circle and the annulus do not meet.
[[gnu::always_inline]] inline bool reach_q6(const Geometry& g, const double* RG, const double* pG,
                                            Arm& a) {
  Vec z, y, o, minus_w6;
  unturn_point(g.w[4], g.p[4], a.sc[4], g.p[3], z);
  Vec r;  // e^{xi1 q1} p2 - pG, then o
  sub(g.p[1], g.p[0], r);
  rotate(g.w[0], a.sc[0].s, a.sc[0].c, r, y);
  for (int m = 0; m < 3; ++m) y[m] += g.p[0][m] - pG[m], minus_w6[m] = -g.w[5][m];
  apply(RG, y, o, true);
  const Circle annulus = circle(g.w[2], g.p[2], g.p[3], g.p[1]);
  const Circle turned = circle(minus_w6, g.p[5], z, o);  // R(-w6, t) = R(w6, -t): t = q6
  const double lo = std::fmax(annulus.near, turned.near), hi = std::fmin(annulus.far, turned.far);
  if (lo > hi + g.tolerance) return false;
  const double d = std::fmin(std::fmax(0.5 * (annulus.near + annulus.far), lo), hi);
  SinCos t6[2];
  double excess;
  const int n = to_distance(turned, d, g.tolerance, t6, excess);
  if (n == 0) return false;
  const SinCos found = a.sc[5];
  const auto closeness = [&](SinCos t) { return t.c * found.c + t.s * found.s; };
  a.sc[5] = n == 2 && closeness(t6[1]) > closeness(t6[0]) ? t6[1] : t6[0];
  a.flags |= DHGEN_IK_WRIST_SINGULAR;
  return true;
}

/// Every candidate of an arm whose axes 2, 3 and 4 are parallel and whose axes 5 and 6 meet in
/// c, axis 5 perpendicular to both (the UR family, docs/methods.md section 3): q1 by shoulder() for
/// c; q5 by wrist_roots() (two roots: the wrist); q6 turns v = RG^T R1 w2 onto R5^T w2
/// (subproblem 1; free where axis 6 is parallel to axis 2, the wrist singular: q6 = 0,
/// flagged); then joints 2-4 by planar_234(), q6 moved by reach_q6() where the wrist is
/// (nearly) singular and the elbow cannot reach. At most 8.
[[gnu::always_inline]] inline int three_parallel(const Geometry& g, const double* RG,
                                                 const double* pG, const double* cG, Arm* out,
                                                 double& distance) {
  SinCos t1[2];
  int flag;
  const int n1 = shoulder(g, cG, t1, flag, distance);
  if (n1 == 0) return 0;
  distance = 1e300;
  int count = 0;
  for (int i = 0; i < n1; ++i) {
    Vec a1, v, vxw;
    rotate(g.w[0], t1[i].s, t1[i].c, g.w[1], a1);
    apply(RG, a1, v, true);
    cross(v, g.w[5], vxw);
    // |v x w6| < 1e-12: any q6 turns the orientation by less than pi 1e-12, a member of the
    // family within rounding; above it q6 is determined, and a branch the elbow cannot reach
    // is not a solution.
    const bool family = dot(vxw, vxw) < 1e-24;
    SinCos t5[2];
    const int n5 = wrist_roots(g, v, t5);
    const double q1 = trig::atan2(t1[i].s, t1[i].c);
    for (int j = 0; j < n5; ++j) {
      Arm base;
      base.sc[0] = t1[i], base.sc[4] = t5[j], base.q[0] = q1;
      base.flags = flag | (i ? DHGEN_IK_SHOULDER_RIGHT : 0) | (j ? DHGEN_IK_WRIST_FLIP : 0);
      Vec u;
      rotate(g.w[4], -t5[j].s, t5[j].c, g.w[1], u);
      const bool free = !turn(g.w[5], v, u, 1e-12, base.sc[5]);
      if (free) base.flags |= DHGEN_IK_WRIST_SINGULAR;
      base.angle(4), base.angle(5);
      int n3 = planar_234(g, RG, pG, base, out + count, distance);
      if (n3 == 0 && family && reach_q6(g, RG, pG, base))
        base.angle(5), n3 = planar_234(g, RG, pG, base, out + count, distance);
      count += n3;
    }
  }
  if (count == 0 && distance == 1e300) distance = 0;  // no q5: the orientation, not a distance
  return count;
}

/// A revolute angle shifted by a whole turn where that brings it within [lower, upper] (a
/// slack of 1e-12 rad either side, or `slack`); false when it stays outside. The one such
/// shift of dhgen (the runtime's analyses include this file).
inline bool shift_into(double& q, double lower, double upper, double slack = 1e-12) {
  const double turn = 6.283185307179586;
  if (q < lower - slack && q + turn <= upper + slack) q += turn;
  if (q > upper + slack && q - turn >= lower - slack) q -= turn;
  return q >= lower - slack && q <= upper + slack;
}

/// Revolute joints shifted by a whole turn where that brings them within their limits (to
/// `slack`); false when a joint stays outside.
[[gnu::always_inline]] inline bool within_limits(const Geometry& g, Arm& a, double slack = 1e-12) {
  for (int k = 0; k < 6; ++k) {
    if (g.revolute[k] ? !shift_into(a.q[k], g.lower[k], g.upper[k], slack)
                      : !(a.q[k] >= g.lower[k] - slack && a.q[k] <= g.upper[k] + slack))
      return false;
  }
  return true;
}

/// A spherical wrist's singular solution (axes 4 and 6 in line: q4 = 0 returned) moved along
/// its family (q4 + d, q6 - s d, s = w4 . R5 w6 = +-1) by the d in the middle of the shifts
/// that keep both within their limits (q6 modulo a turn); false when there is none.
[[gnu::always_inline]] inline bool family_within_limits(const Geometry& g, Arm& a) {
  Vec r5w6;
  rotate(g.w[4], a.sc[4].s, a.sc[4].c, g.w[5], r5w6);
  const double sign = dot(r5w6, g.w[3]) > 0 ? 1 : -1, turn = 6.283185307179586;
  for (int k = -1; k <= 1; ++k) {
    // q4 + d in [lower4, upper4]; sign d in [q6 - upper6, q6 - lower6] (+ k turns)
    const double a6 = a.q[5] - g.upper[5] + k * turn, b6 = a.q[5] - g.lower[5] + k * turn;
    const double lo = std::fmax(std::fmax(g.lower[3] - a.q[3], sign > 0 ? a6 : -b6), -turn);
    const double hi = std::fmin(std::fmin(g.upper[3] - a.q[3], sign > 0 ? b6 : -a6), turn);
    if (!(lo <= hi)) continue;
    const double d = 0.5 * (lo + hi);
    Arm b = a;
    b.q[3] += d, b.q[5] -= sign * d;
    b.sc[3] = {std::sin(b.q[3]), std::cos(b.q[3])}, b.sc[5] = {std::sin(b.q[5]), std::cos(b.q[5])};
    if (within_limits(g, b)) return a = b, true;
  }
  return false;
}

/// x = A^-1 b for the 6x6 column-major A (overwritten), Gaussian elimination with partial
/// pivoting; a pivot below 1e-10 of A's largest entry leaves its unknown at 0 (a singular
/// direction of the Jacobian: a step along it would be noise).
[[gnu::always_inline]] inline void solve6(double* A, double* b, double* x) {
  double largest = 0;
  for (int i = 0; i < 36; ++i) largest = std::max(largest, std::fabs(A[i]));
  int column_of_row[6];
  bool skipped[6] = {false, false, false, false, false, false};
  for (int k = 0; k < 6; ++k) {
    int pivot = k;
    for (int i = k + 1; i < 6; ++i)
      if (std::fabs(A[i + 6 * k]) > std::fabs(A[pivot + 6 * k])) pivot = i;
    column_of_row[k] = k;
    if (std::fabs(A[pivot + 6 * k]) <= 1e-10 * largest) {
      skipped[k] = true;
      continue;
    }
    if (pivot != k) {
      for (int j = 0; j < 6; ++j) std::swap(A[k + 6 * j], A[pivot + 6 * j]);
      std::swap(b[k], b[pivot]);
    }
    for (int i = k + 1; i < 6; ++i) {
      const double f = A[i + 6 * k] / A[k + 6 * k];
      for (int j = k; j < 6; ++j) A[i + 6 * j] -= f * A[k + 6 * j];
      b[i] -= f * b[k];
    }
  }
  for (int k = 5; k >= 0; --k) {
    if (skipped[k]) {
      x[column_of_row[k]] = 0;
      continue;
    }
    double sum = b[k];
    for (int j = k + 1; j < 6; ++j) sum -= A[k + 6 * j] * x[j];
    x[k] = sum / A[k + 6 * k];
  }
}

/// One Newton step on the pose error [p_target - p(q); rotation vector of R_target R(q)^T]
/// with the arm's fk and geometric Jacobian kernels (given sin q and cos q), taken only where
/// the error exceeds `rounding` (m or rad): below it a step moves q by its last bits alone.
template <class Fk, class Jacobian>
[[gnu::always_inline]] inline void polish(const double* pose, double rounding, Arm& a, Fk fk,
                                          Jacobian jacobian) {
  double s[6], c[6], F[12], J[36], e[6], dq[6];
  for (int k = 0; k < 6; ++k) s[k] = a.sc[k].s, c[k] = a.sc[k].c;
  fk(a.q, s, c, F);
  for (int i = 0; i < 3; ++i) e[i] = pose[9 + i] - F[i];
  double E[9];  // R_target R(q)^T; fk's R is column-major, the target's row-major
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      E[3 * i + j] =
          pose[3 * i] * F[3 + j] + pose[3 * i + 1] * F[6 + j] + pose[3 * i + 2] * F[9 + j];
  e[3] = 0.5 * (E[7] - E[5]), e[4] = 0.5 * (E[2] - E[6]), e[5] = 0.5 * (E[3] - E[1]);
  double error = 0;
  for (int k = 0; k < 6; ++k) error = std::fabs(e[k]) > error ? std::fabs(e[k]) : error;
  if (error <= rounding) return;
  jacobian(a.q, s, c, J);
  solve6(J, e, dq);
  double largest = 0;
  for (int k = 0; k < 6; ++k) largest = std::fabs(dq[k]) > largest ? std::fabs(dq[k]) : largest;
  if (!(largest <= 1e-6)) return;  // not a correction of rounding: a step off a singularity
  for (int k = 0; k < 6; ++k) a.q[k] += dq[k];
}

/// Every solution of `pose` (R row-major, then p): solutions[6 i ..] and flags[i] for
/// i < *count (kernel_abi.h, DHGEN_IK_*). None: *count = 0, flags[0] says why and
/// solutions[0] holds how far (m) the wrist centre lies outside the workspace.
template <class Fk, class Jacobian>
inline void solve(const Geometry& g, const double* pose, double* solutions, int* count, int* flags,
                  Fk fk, Jacobian jacobian) {
  double RG[9], pG[3], cG[3], distance = 0;
  end_target(g, pose, RG, pG, cG);
  Arm candidates[8];
  const int n_candidates = g.structure == parallel_234
                               ? three_parallel(g, RG, pG, cG, candidates, distance)
                               : spherical_wrist(g, RG, cG, candidates, distance);
  int n = 0, outside = 0;
  for (int i = 0; i < n_candidates; ++i) {
    Arm& a = candidates[i];
    const bool wrist_family = (a.flags & DHGEN_IK_WRIST_SINGULAR) && g.structure != parallel_234;
    const bool inside = within_limits(g, a) || (wrist_family && family_within_limits(g, a));
    // The polish moves each joint by at most 1e-6 (rad or m), onto or past a limit: the limits
    // are checked after it, and a solution further outside than it can move is not polished.
    if (!inside && !within_limits(g, a, 2e-6)) {
      ++outside;
      continue;
    }
    polish(pose, 1e-5 * g.tolerance, a, fk, jacobian);  // 1e-14 of the arm's size
    if (!within_limits(g, a)) {
      ++outside;
      continue;
    }
    bool finite = true;
    for (int k = 0; k < 6; ++k) finite = finite && std::isfinite(a.q[k]);
    if (!finite) continue;
    for (int k = 0; k < 6; ++k) solutions[6 * n + k] = a.q[k];
    flags[n++] = a.flags;
  }
  *count = n;
  if (n == 0) {
    flags[0] = n_candidates > 0 && outside > 0 ? DHGEN_IK_OUTSIDE_LIMITS : DHGEN_IK_UNREACHABLE;
    solutions[0] = n_candidates == 0 ? distance : 0;
  }
}

// Task-reduced arms (docs/methods.md section 3, "Planar and positional sub-chains"): the
// planar 2R on task rows x, y and the PUMA's first three joints to the wrist centre on rows
// x, y, z, solved for a point, not a pose. Their constants come from the DH rows
// (generator/model/ik_subchain.hpp), and the runtime's ik_planar2r, ik_puma3 and IkSolver call
// the same functions, so the generated kernel and the runtime agree bit for bit.

/// A task-reduced arm's closed form.
struct SubChain {
  int structure;                     // planar_2r or positional_3r
  double a1, a2;                     // planar 2R: the links (m)
  double h, g, k, L, beta;           // PUMA-3: d1, d2, a2, hypot(a3, d4), atan2(d4, a3)
  double offset[3];                  // PUMA-3: the theta offsets
  double lower[3], upper[3];         // joint limits (rad; +-inf where none)
  double tolerance;                  // m: a target this far outside the workspace is on it
};
enum SubChainStructure { planar_2r = 4, positional_3r = 5 };

constexpr double pi = 3.14159265358979323846;

/// An angle in (-pi, pi].
inline double wrap(double angle) {
  const double w = std::remainder(angle, 2 * pi);
  return w <= -pi ? w + 2 * pi : w;
}

/// The planar 2R for the target (x, y) within reach (c2 is clamped): q2 = +-acos(c2) by its
/// sine sqrt((1 - c2)(1 + c2)) (+ elbow-down), q1 one atan2 of the target rotated by
/// -atan2(a2 sin q2, a1 + a2 cos q2), in (-pi, pi]. With sin_q and cos_q, their sines and
/// cosines too: (s2, c2) as computed, (s1, c1) the rotated target over its length ((0, 1) at
/// the origin, where atan2 gives q1 = 0).
inline void planar_2r_angles(double a1, double a2, double x, double y, bool elbow_down, double* q,
                             double* sin_q = nullptr, double* cos_q = nullptr) {
  const double sign = elbow_down ? 1 : -1;
  const double c2 = std::clamp((x * x + y * y - a1 * a1 - a2 * a2) / (2 * a1 * a2), -1.0, 1.0);
  const double s2 = sign * std::sqrt((1 - c2) * (1 + c2));
  const double u = a1 + a2 * c2, v = a2 * s2;
  const double Y = y * u - x * v, X = x * u + y * v;
  const double q1 = trig::atan2(Y, X);
  q[0] = q1 <= -pi ? q1 + 2 * pi : q1;
  q[1] = trig::atan2(s2, c2);
  if (sin_q) {
    const double length = std::sqrt(X * X + Y * Y), inverse = 1 / length;
    sin_q[0] = length > 0 ? Y * inverse : 0.0;
    cos_q[0] = length > 0 ? X * inverse : 1.0;
    sin_q[1] = s2;
    cos_q[1] = c2;
  }
}

/// Distance from (r, w), r >= 0, to the arc of radius `radius` about the origin where r >= c
/// (0 <= c <= radius).
inline double arc_distance(double r, double w, double radius, double c) {
  const double half_angle = std::acos(std::fmin(1.0, c / radius));
  if (std::fabs(std::atan2(w, r)) <= half_angle) return std::fabs(std::hypot(r, w) - radius);
  return std::hypot(r - c, std::fabs(w) - std::sqrt(std::fmax(0.0, radius * radius - c * c)));
}

/// Where a wrist-centre target lies relative to the PUMA-3 workspace: in the meridian
/// half-plane (r, w) = (|p_xy|, z - h), the shell inner <= |(r, w)| <= outer with r >= |g|.
struct Place {
  bool inside = false;
  double to_outer = 0, to_inner = 0, boundary = 0;  // distances (m); boundary: the least
};
inline Place positional_3r_place(const SubChain& s, const double* target) {
  const double r = std::hypot(target[0], target[1]), w = target[2] - s.h, c = std::fabs(s.g);
  const double outer = std::hypot(s.g, s.k + s.L), inner = std::hypot(s.g, s.k - s.L);
  Place p;
  p.to_outer = arc_distance(r, w, outer, c);
  p.to_inner = arc_distance(r, w, inner, c);
  const double aw = std::fabs(w);
  const double to_cylinder = std::hypot(r - c, aw - std::clamp(aw, std::fabs(s.k - s.L), s.k + s.L));
  p.boundary = std::fmin(std::fmin(p.to_outer, p.to_inner), to_cylinder);
  const double radius = std::hypot(r, w);
  p.inside = r >= c && radius >= inner && radius <= outer;
  return p;
}

/// The PUMA's first three joints for the wrist centre `target`: rho = +-sqrt(x^2 + y^2 - g^2)
/// (+ right arm), th1 = atan2(g x + rho y, rho x - g y), then the 2R (k, L) in the arm's
/// vertical plane, elbow-up where rho sin(phi) < 0; q = th - offset in (-pi, pi].
inline void positional_3r_angles(const SubChain& s, const double* target, bool right, bool up,
                                 double* q) {
  const double arm = right ? 1.0 : -1.0, h = s.h, g = s.g, k = s.k, L = s.L;
  const double r = std::hypot(target[0], target[1]), w = target[2] - h;
  const double rho2 = std::fmax(0.0, r * r - g * g), rho = arm * std::sqrt(rho2);
  const double th1 = std::atan2(g * target[0] + rho * target[1], rho * target[0] - g * target[1]);
  const double cos_phi = std::clamp((rho2 + w * w - k * k - L * L) / (2 * k * L), -1.0, 1.0);
  const double sin_phi = (up ? -arm : arm) * std::sqrt((1 - cos_phi) * (1 + cos_phi));
  const double th2 = std::atan2(w, rho) - std::atan2(L * sin_phi, k + L * cos_phi);
  const double th3 = std::atan2(sin_phi, cos_phi) - s.beta;
  q[0] = wrap(th1 - s.offset[0]), q[1] = wrap(th2 - s.offset[1]), q[2] = wrap(th3 - s.offset[2]);
}

/// Every branch of a task-reduced arm for the point pose[9..] (the rotation is not read): the
/// planar 2R's elbow-down (DHGEN_IK_ELBOW_DOWN) and elbow-up, the PUMA-3's left/right arm
/// (DHGEN_IK_SHOULDER_RIGHT) x elbow up/down (DHGEN_IK_ELBOW_DOWN); revolute angles taken into
/// the limits by a whole turn where that fits (shift_into), the others dropped. As solve().
inline void solve_subchain(const SubChain& s, const double* pose, double* solutions, int* count,
                           int* flags) {
  const double* t = pose + 9;
  const int dof = s.structure == planar_2r ? 2 : 3;
  double distance;
  if (s.structure == planar_2r) {
    const double r = std::hypot(t[0], t[1]);
    distance = std::fmax(r - (s.a1 + s.a2), std::fabs(s.a1 - s.a2) - r);
  } else {
    const Place p = positional_3r_place(s, t);
    distance = p.inside ? 0 : p.boundary;
  }
  *count = 0;
  if (distance > s.tolerance) {
    flags[0] = DHGEN_IK_UNREACHABLE, solutions[0] = distance;
    return;
  }
  const int branches = dof == 2 ? 2 : 4;
  for (int b = 0; b < branches; ++b) {
    double q[3];
    const bool down = b & 1, right = (b & 2) != 0;
    if (dof == 2) planar_2r_angles(s.a1, s.a2, t[0], t[1], down, q);
    else positional_3r_angles(s, t, right, !down, q);
    bool inside = true;
    for (int k = 0; k < dof; ++k) inside = shift_into(q[k], s.lower[k], s.upper[k]) && inside;
    if (!inside) continue;
    for (int k = 0; k < dof; ++k) solutions[dof * *count + k] = q[k];
    flags[(*count)++] = (down ? DHGEN_IK_ELBOW_DOWN : 0) | (right ? DHGEN_IK_SHOULDER_RIGHT : 0);
  }
  if (*count == 0) flags[0] = DHGEN_IK_OUTSIDE_LIMITS, solutions[0] = 0;
}

}  // namespace dhgen::ik

#endif
