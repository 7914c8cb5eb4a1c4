// Closed-form inverse kinematics of a six-joint arm with a spherical wrist, by geometric
// subproblems (docs/methods.md §3, "Closed-form inverse kinematics"). The generator finds the
// structure and the arm's geometry at q = 0 (generator/inverse_kinematics.cpp) and emits a
// `dhgen::ik::Geometry` and an `inverse_kinematics` kernel that calls solve() below with the
// arm's own fk and jacobian_geometric kernels (for the Newton polish). Every generated source
// of such an arm holds a copy of this file, so that it compiles with nothing but the standard
// library. Every angle is an atan2 of a sine and cosine found by dot and cross products, every
// root a guarded sqrt: no acos, no NaN.
#ifndef DHGEN_KERNEL_IK_H
#define DHGEN_KERNEL_IK_H

#include <cmath>
#include <algorithm>
#include <utility>

// The DHGEN_IK_* flags are kernel_abi.h's, which comes first wherever this file is used.

namespace dhgen::ik {

/// How the first three joints are solved once the wrist centre is known.
enum Structure {
  parallel_23 = 1,     // axes 2 and 3 parallel (PUMA, KUKA, ABB, Staubli, Fanuc)
  intersecting_12 = 2  // axes 1 and 2 meet in a point o (Stanford, prismatic joint 3 too)
};

/// The arm at q = 0 in product-of-exponentials form: fk(q) = e^{xi_1 q_1} ... e^{xi_6 q_6} M.
struct Geometry {
  int structure;
  bool prismatic3;    // joint 3 prismatic (intersecting_12 only)
  double w[6][3];     // unit joint axes
  double p[6][3];     // a point on each axis
  double c[3];        // wrist centre: where axes 4, 5 and 6 meet
  double o[3];        // where axes 1 and 2 meet (intersecting_12)
  double MR[9];       // end frame's rotation at q = 0, row-major
  double Mp[3];       // and its origin
  double v6[3];       // a unit vector perpendicular to axis 6
  bool revolute[6];   // joint types
  double lower[6], upper[6];  // joint limits (rad or m; +-inf where none)
  double tolerance;   // a length (m): roots this close to the workspace's boundary are kept
};

using Vec = double[3];

inline double dot(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline void cross(const double* a, const double* b, double* out) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
inline void sub(const double* a, const double* b, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = a[i] - b[i];
}

/// R(w, angle) v with sin and cos of the angle (Rodrigues).
inline void rotate(const double* w, double s, double c, const double* v, double* out) {
  Vec wxv;
  cross(w, v, wxv);
  const double k = (1 - c) * dot(w, v);
  for (int i = 0; i < 3; ++i) out[i] = c * v[i] + s * wxv[i] + k * w[i];
}

/// The rotation matrix R(w, angle), row-major.
inline void rotation(const double* w, double s, double c, double* R) {
  const double t = 1 - c;
  R[0] = c + t * w[0] * w[0], R[1] = t * w[0] * w[1] - s * w[2], R[2] = t * w[0] * w[2] + s * w[1];
  R[3] = t * w[1] * w[0] + s * w[2], R[4] = c + t * w[1] * w[1], R[5] = t * w[1] * w[2] - s * w[0];
  R[6] = t * w[2] * w[0] - s * w[1], R[7] = t * w[2] * w[1] + s * w[0], R[8] = c + t * w[2] * w[2];
}

/// A B, or Aᵀ B (transpose_a), row-major 3x3.
inline void multiply(const double* A, const double* B, double* out, bool transpose_a = false) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += (transpose_a ? A[3 * k + i] : A[3 * i + k]) * B[3 * k + j];
      out[3 * i + j] = sum;
    }
}
/// R v, or Rᵀ v (transpose).
inline void apply(const double* R, const double* v, double* out, bool transpose = false) {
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
/// The components are formed first, not as v · u − (w · v)(w · u), which cancels where they
/// are short (near the wrist singularity, where q4 turns a nearly axial vector).
inline bool turn(const double* w, const double* v, const double* u, double tiny, SinCos& out) {
  const double wv = dot(w, v), wu = dot(w, u);
  Vec vp, up, vxu;
  for (int i = 0; i < 3; ++i) vp[i] = v[i] - wv * w[i], up[i] = u[i] - wu * w[i];
  cross(vp, up, vxu);
  const double s = dot(w, vxu), c = dot(vp, up);
  if (dot(vp, vp) <= tiny * tiny || dot(up, up) <= tiny * tiny) return out = SinCos{}, false;
  const double r = std::sqrt(s * s + c * c);
  if (!(r > 0)) return out = SinCos{}, false;
  out = {s / r, c / r};
  return true;
}

/// The roots of A cos t + B sin t = K (at most two, as sines and cosines). `slack` is how far
/// |K| may exceed hypot(A, B) to count as on the boundary (one double root); `excess` gets
/// |K| - hypot(A, B) when there is no root. Returns the number of roots.
inline int trig_roots(double A, double B, double K, double slack, SinCos* roots, double& excess) {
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
inline int two_axes(const double* w1, const double* w2, const double* v, const double* u,
                    double slack, double tiny, SinCos (*out)[2], bool* degenerate, double& excess) {
  const double k = dot(w1, w2), n2 = 1 - k * k;
  const double a = dot(w1, u), b = dot(w2, v);
  const double alpha = (a - k * b) / n2, beta = (b - k * a) / n2;
  // gamma² (1 - k²) = |z|² - |alpha w1 + beta w2|² = |u x w1|² - beta² (1 - k²): accurate where
  // the cones nearly touch (u near axis 1: the wrist singular), unlike |v|² - alpha² - ...
  Vec uw;
  cross(u, w1, uw);
  const double length2 = dot(u, u);
  const double g2n2 = dot(uw, uw) - beta * beta * n2;
  excess = g2n2 < 0 ? std::sqrt(-g2n2) : 0;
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

/// Subproblem 3: the angles t with |R(w, t)(x - p) + p - o| = d, w through p; at most two.
/// `excess` gets how far d lies outside the distances reachable when there is none.
inline int to_distance(const double* w, const double* p, const double* x, const double* o, double d,
                       double slack, SinCos* roots, double& excess) {
  Vec r, q;
  sub(x, p, r);
  sub(o, p, q);
  const double wr = dot(w, r), wq = dot(w, q);
  Vec wxr;
  cross(w, r, wxr);
  const double A = dot(r, q) - wr * wq, B = dot(wxr, q);
  const double E = dot(r, r) + dot(q, q) - 2 * wr * wq;  // |R r - q|² = E - 2 (A c + B s)
  const double K = 0.5 * (E - d * d);
  double ignored;
  const double rho = std::sqrt(A * A + B * B);
  const double near = std::sqrt(std::fmax(E - 2 * rho, 0)), far = std::sqrt(E + 2 * rho);
  excess = d > far ? d - far : d < near ? near - d : 0;
  if (excess > slack) return 0;
  return trig_roots(A, B, K, rho + 1, roots, ignored);  // within slack: clamp to one root
}


/// One solution as it is assembled: sines and cosines of the angles, q, and its flags.
struct Arm {
  SinCos sc[6];
  double q[6] = {0, 0, 0, 0, 0, 0};
  int flags = 0;
};

/// The wrist centre's target and G = T_target M^-1 (rotation RG row-major, translation pG).
inline void wrist_target(const Geometry& g, const double* pose, double* RG, double* pG, double* wc) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      RG[3 * i + j] = pose[3 * i] * g.MR[3 * j] + pose[3 * i + 1] * g.MR[3 * j + 1] +
                      pose[3 * i + 2] * g.MR[3 * j + 2];
  Vec Rm;
  apply(RG, g.Mp, Rm);
  for (int i = 0; i < 3; ++i) pG[i] = pose[9 + i] - Rm[i];
  apply(RG, g.c, wc);
  for (int i = 0; i < 3; ++i) wc[i] += pG[i];
}

/// Joints 1-3 when axes 2 and 3 are parallel: axis 2's component of the wrist centre, seen from
/// joint 1's frame, is fixed (subproblem 4: q1), then its distance from axis 2 (subproblem 3:
/// q3), then the turn about axis 2 (subproblem 1: q2). At most 4 arms; `distance` gets how far
/// outside the workspace the wrist centre lies when there are none.
inline int position_parallel_23(const Geometry& g, const double* wc, Arm* arms, double& distance) {
  const double *w1 = g.w[0], *w2 = g.w[1], *w3 = g.w[2], *p1 = g.p[0], *p2 = g.p[1], *p3 = g.p[2];
  const double tiny = 1e-12;
  Vec r, n, cp;
  sub(wc, p1, r);
  cross(w1, w2, n);
  sub(g.c, p1, cp);
  const double k = dot(w1, w2), w1r = dot(w1, r);
  const double A = dot(r, w2) - k * w1r, B = dot(r, n), K = dot(w2, cp) - k * w1r;
  SinCos t1[2];
  double excess;
  int n1 = trig_roots(A, B, K, g.tolerance, t1, excess), shoulder_flag = 0;
  if (A * A + B * B <= tiny * tiny) {  // the wrist centre on axis 1: q1 is free
    if (std::fabs(K) > g.tolerance) return distance = std::fabs(K), 0;
    n1 = 1, t1[0] = SinCos{}, shoulder_flag = DHGEN_IK_SHOULDER_SINGULAR;
  }
  if (n1 == 0) return distance = excess, 0;
  int count = 0;
  distance = 1e300;
  for (int i = 0; i < n1; ++i) {
    Vec Y, y, u;
    rotate(w1, -t1[i].s, t1[i].c, r, y);
    for (int j = 0; j < 3; ++j) Y[j] = p1[j] + y[j];
    sub(Y, p2, u);
    SinCos t3[2];
    const int n3 = to_distance(w3, p3, g.c, p2, std::sqrt(dot(u, u)), g.tolerance, t3, excess);
    if (n3 == 0) distance = std::fmin(distance, excess);
    for (int j = 0; j < n3; ++j) {
      Vec x, v;
      sub(g.c, p3, x);
      rotate(w3, t3[j].s, t3[j].c, x, v);
      for (int m = 0; m < 3; ++m) v[m] += p3[m] - p2[m];
      Arm& a = arms[count++];
      a.sc[0] = t1[i], a.sc[2] = t3[j];
      a.flags = shoulder_flag | (i ? DHGEN_IK_SHOULDER_RIGHT : 0) | (j ? DHGEN_IK_ELBOW_DOWN : 0);
      if (!turn(w2, v, u, tiny, a.sc[1])) a.flags |= DHGEN_IK_SHOULDER_SINGULAR;
    }
  }
  return count;
}

/// Joints 1-3 when axes 1 and 2 meet in o: the wrist centre's distance from o fixes joint 3
/// (subproblem 3, or a quadratic for a prismatic joint 3), then the two intersecting axes
/// turn it into place (subproblem 2: q1, q2). At most 4 arms.
inline int position_intersecting_12(const Geometry& g, const double* wc, Arm* arms,
                                    double& distance) {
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
      a.q[2] = g.prismatic3 ? q3[j] : 0;
      a.flags = (i ? DHGEN_IK_SHOULDER_RIGHT : 0) | (j ? DHGEN_IK_ELBOW_DOWN : 0) |
                (free1[i] ? DHGEN_IK_SHOULDER_SINGULAR : 0);
    }
  }
  return count;
}

/// Joints 4-6 of one arm: R36 = (R1 R2 R3)ᵀ RG = R4 R5 R6; axes 4 and 5 take axis 6 to
/// R36 w6 (subproblem 2: q4, q5, the wrist flipped or not), then axis 6 turns v6 into place
/// (subproblem 1: q6). At most 2 solutions; a free q4 (axes 4 and 6 in line, the wrist
/// singular) is 0 and flagged.
inline int orientation(const Geometry& g, const double* RG, const Arm& arm, Arm* out) {
  double R1[9], R2[9], R3[9], R12[9], R123[9], R36[9];
  rotation(g.w[0], arm.sc[0].s, arm.sc[0].c, R1);
  rotation(g.w[1], arm.sc[1].s, arm.sc[1].c, R2);
  multiply(R1, R2, R12);
  if (g.revolute[2]) {
    rotation(g.w[2], arm.sc[2].s, arm.sc[2].c, R3);
    multiply(R12, R3, R123);
  } else {
    for (int i = 0; i < 9; ++i) R123[i] = R12[i];
  }
  multiply(R123, RG, R36, true);
  Vec u;
  apply(R36, g.w[5], u);
  SinCos pairs[2][2];
  bool free4[2];
  double excess;
  const int n45 = two_axes(g.w[3], g.w[4], g.w[5], u, 1e-9, 1e-12, pairs, free4, excess);
  for (int i = 0; i < n45; ++i) {
    double R4[9], R5[9], R45[9];
    rotation(g.w[3], pairs[i][0].s, pairs[i][0].c, R4);
    rotation(g.w[4], pairs[i][1].s, pairs[i][1].c, R5);
    multiply(R4, R5, R45);
    Vec x, u6;
    apply(R36, g.v6, x);
    apply(R45, x, u6, true);
    out[i] = arm;
    out[i].sc[3] = pairs[i][0], out[i].sc[4] = pairs[i][1];
    turn(g.w[5], g.v6, u6, 1e-12, out[i].sc[5]);
    out[i].flags |= (i ? DHGEN_IK_WRIST_FLIP : 0) | (free4[i] ? DHGEN_IK_WRIST_SINGULAR : 0);
  }
  return n45;
}

/// q from the sines and cosines, revolute joints shifted by a whole turn where that brings them
/// within their limits; false when a joint stays outside.
inline bool within_limits(const Geometry& g, Arm& a) {
  const double turn = 6.283185307179586, slack = 1e-12;
  for (int k = 0; k < 6; ++k) {
    double& q = a.q[k];
    if (g.revolute[k]) {
      q = std::atan2(a.sc[k].s, a.sc[k].c);
      if (q < g.lower[k] - slack && q + turn <= g.upper[k] + slack) q += turn;
      if (q > g.upper[k] + slack && q - turn >= g.lower[k] - slack) q -= turn;
    }
    if (!(q >= g.lower[k] - slack && q <= g.upper[k] + slack)) return false;
  }
  return true;
}

/// x = A⁻¹ b for the 6x6 column-major A (overwritten), Gaussian elimination with partial
/// pivoting; a pivot below 1e-10 of A's largest entry leaves its unknown at 0 (a singular
/// direction of the Jacobian: a step along it would be noise).
inline void solve6(double* A, double* b, double* x) {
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

/// One Newton step on the pose error [p_target - p(q); rotation vector of R_target R(q)ᵀ]
/// with the arm's fk and geometric Jacobian kernels (given sin q and cos q).
template <class Fk, class Jacobian>
inline void polish(const double* pose, Arm& a, Fk fk, Jacobian jacobian) {
  double s[6], c[6], F[12], J[36], e[6], dq[6];
  for (int k = 0; k < 6; ++k) s[k] = a.sc[k].s, c[k] = a.sc[k].c;
  fk(a.q, s, c, F);
  jacobian(a.q, s, c, J);
  for (int i = 0; i < 3; ++i) e[i] = pose[9 + i] - F[i];
  double E[9];  // R_target R(q)ᵀ; fk's R is column-major, the target's row-major
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      E[3 * i + j] = pose[3 * i] * F[3 + j] + pose[3 * i + 1] * F[6 + j] + pose[3 * i + 2] * F[9 + j];
  e[3] = 0.5 * (E[7] - E[5]), e[4] = 0.5 * (E[2] - E[6]), e[5] = 0.5 * (E[3] - E[1]);
  solve6(J, e, dq);
  for (int k = 0; k < 6; ++k) a.q[k] += dq[k];
}

/// Every solution of `pose` (R row-major, then p): solutions[6 i ..] and flags[i] for
/// i < *count (kernel_abi.h, DHGEN_IK_*). None: *count = 0, flags[0] says why and
/// solutions[0] holds how far (m) the wrist centre lies outside the workspace.
template <class Fk, class Jacobian>
inline void solve(const Geometry& g, const double* pose, double* solutions, int* count, int* flags,
                  Fk fk, Jacobian jacobian) {
  double RG[9], pG[3], wc[3], distance = 0;
  wrist_target(g, pose, RG, pG, wc);
  Arm arms[4], wrists[2];
  const int n_arms = g.structure == parallel_23 ? position_parallel_23(g, wc, arms, distance)
                                                : position_intersecting_12(g, wc, arms, distance);
  int n = 0, outside = 0;
  for (int i = 0; i < n_arms; ++i) {
    const int n_wrists = orientation(g, RG, arms[i], wrists);
    for (int j = 0; j < n_wrists; ++j) {
      Arm& a = wrists[j];
      if (!within_limits(g, a)) {
        ++outside;
        continue;
      }
      polish(pose, a, fk, jacobian);
      bool finite = true;
      for (int k = 0; k < 6; ++k) finite = finite && std::isfinite(a.q[k]);
      if (!finite) continue;
      for (int k = 0; k < 6; ++k) solutions[6 * n + k] = a.q[k];
      flags[n++] = a.flags;
    }
  }
  *count = n;
  if (n == 0) {
    flags[0] = n_arms > 0 && outside > 0 ? DHGEN_IK_OUTSIDE_LIMITS : DHGEN_IK_UNREACHABLE;
    solutions[0] = n_arms == 0 ? distance : 0;
  }
}

}  // namespace dhgen::ik

#endif
