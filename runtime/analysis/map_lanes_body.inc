// The lane code of map_lanes.cpp, included there once per vector width: DHGEN_LANES lanes
// (2: SSE2's registers; 4: AVX2's, under `#pragma GCC target("avx2")`, which brings no FMA)
// in namespace DHGEN_LANES_NAMESPACE. Every lane computes the operations of the scalar code
// it mirrors, in its order (IkSolver::solve and ik::planar_2r_angles, trig::atan2, the 2 x 2
// report<2, 2> with plane_ellipse in manipulability.cpp), hence the same bits.
namespace DHGEN_LANES_NAMESPACE {

constexpr int L = DHGEN_LANES;
typedef double D __attribute__((vector_size(8 * L)));
typedef std::int64_t B __attribute__((vector_size(8 * L)));  // lane masks: -1 true, 0 false

inline D splat(double x) { return D{} + x; }
inline D load(const double* p) {
  D v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(double* p, D v) { std::memcpy(p, &v, sizeof v); }
inline void store(std::int64_t* p, B v) { std::memcpy(p, &v, sizeof v); }

/// Square roots, correctly rounded as std::sqrt's.
inline D root(D x) {
#if defined(__x86_64__) && DHGEN_LANES == 2
  return (D)_mm_sqrt_pd((__m128d)x);
#elif defined(__x86_64__) && DHGEN_LANES == 4
  return (D)_mm256_sqrt_pd((__m256d)x);
#else
  for (int i = 0; i < L; ++i) x[i] = std::sqrt(x[i]);
  return x;
#endif
}

inline B any(B m) {
  std::int64_t a = 0;
  for (int i = 0; i < L; ++i) a |= m[i];
  return B{} + a;
}

/// trig::atan2 lane by lane; the lanes it passes to libm (infinite, NaN, both zero) are
/// computed by it afterwards.
[[gnu::always_inline]] inline D atan2(D y, D x) {
  const std::int64_t magnitude = 0x7fffffffffffffff, sign = ~magnitude;
  const D ax = (D)((B)x & magnitude), ay = (D)((B)y & magnitude);
  constexpr double huge = 1.7976931348623157e308;
  const B special = ~((ax <= huge) & (ay <= huge)) | ((ax == 0) & (ay == 0));
  const B steep = ay > ax;
  const D small = ay < ax ? ay : ax, large = ax < ay ? ay : ax;  // std::min, std::max
  const B reduced_by_pi_4 = small > 0.41421356237309503 * large;
  // The one division of whichever quotient the lane takes.
  const D u = (reduced_by_pi_4 ? small - large : small) / (reduced_by_pi_4 ? small + large : large);
  const D z = u * u, z2 = z * z, z4 = z2 * z2;
  constexpr double c[] = {-0.33333333333333187, 0.19999999999951815,  -0.14285714280044026,
                          0.11111110776759447,  -0.09090897585414695, 0.07692057439988456,
                          -0.06663075229586649, 0.05847696323165607,  -0.05038499894536994,
                          0.03804554892856584,  -0.017887779925664465};
  const D p = (c[0] + c[1] * z) + (c[2] + c[3] * z) * z2 +
              ((c[4] + c[5] * z) + (c[6] + c[7] * z) * z2) * z4 +
              ((c[8] + c[9] * z) + c[10] * z2) * (z4 * z4);
  const D atan_u = u + u * z * p;
  constexpr double hi[] = {0.0, 0.7853981633974483, 1.5707963267948966, 2.356194490192345,
                           3.141592653589793};
  constexpr double lo[] = {0.0, 3.061616997868383e-17, 6.123233995736766e-17,
                           9.184850993605148e-17, 1.2246467991473532e-16};
  const B negative_x = (B)x < 0, b = reduced_by_pi_4 & 1;
  const B k = steep ? (negative_x ? 2 + b : 2 - b) : (negative_x ? 4 - b : b);
  const D turned = steep == negative_x ? atan_u : -atan_u;
  D high = splat(hi[0]), low = splat(lo[0]);
  for (int i = 1; i < 5; ++i) high = k == i ? splat(hi[i]) : high, low = k == i ? splat(lo[i]) : low;
  D out = (D)(((B)(high + (low + turned)) & magnitude) | ((B)y & sign));  // std::copysign
  if (any(special)[0])
    for (int i = 0; i < L; ++i)
      if (special[i]) out[i] = trig::atan2(y[i], x[i]);
  return out;
}

/// IkSolver::solve on the planar 2R for the targets of lanes [i, i + L) of `c`.
[[gnu::always_inline]] inline void solve(const IkSolver::Planar2R& s, LaneChunk& c, int i) {
  constexpr double pi = 3.14159265358979323846;
  const double a1 = s.a1, a2 = s.a2;
  const D x = load(&c.x[i]), y = load(&c.y[i]);
  const D r = root(x * x + y * y);  // Eigen's norm of (x, y)
  B reached = ~((r - (a1 + a2) > s.tolerance) | (std::abs(a1 - a2) - r > s.tolerance));
  const double sign = s.elbow_down ? 1 : -1;
  const D t = (x * x + y * y - a1 * a1 - a2 * a2) / (2 * a1 * a2);
  const D c2 = t < -1.0 ? splat(-1.0) : (1.0 < t ? splat(1.0) : t);  // std::clamp
  const D s2 = sign * root((1.0 - c2) * (1.0 + c2));
  const D u = a1 + a2 * c2, v = a2 * s2;
  const D Y = y * u - x * v, X = x * u + y * v;
  const D q1 = atan2(Y, X), q0 = q1 <= -pi ? q1 + 2 * pi : q1, q2 = atan2(s2, c2);
  const D length = root(X * X + Y * Y), inverse = 1.0 / length;
  const B positive = length > 0;
  store(&c.q[0][i], q0);
  store(&c.q[1][i], q2);
  store(&c.sin_q[0][i], positive ? Y * inverse : splat(0.0));
  store(&c.cos_q[0][i], positive ? X * inverse : splat(1.0));
  store(&c.sin_q[1][i], s2);
  store(&c.cos_q[1][i], c2);
  reached &= ~((q0 < s.lower[0]) | (q0 > s.upper[0]) | (q2 < s.lower[1]) | (q2 > s.upper[1]));
  store(&c.reached[i], reached);
}

/// plane_ellipse of the 2 x 2 map (g00, g10; g01, g11) (column-major): semi-axes, ψ and κ_r
/// into out[0..3]; ok false where plane_ellipse would return false.
[[gnu::always_inline]] inline void ellipse(D g00, D g10, D g01, D g11, D* out, B& ok) {
  constexpr double pi = 3.14159265358979323846;
  const D a = g00 * g00 + g01 * g01, b = g00 * g10 + g01 * g11, c = g10 * g10 + g11 * g11;
  const D d = (a - c) / 2.0, h = root(d * d + b * b), major = (a + c) / 2.0 + h;
  const D minor = (a * c - b * b) / major;
  ok &= (major > 0) & (minor > 1e-8 * major) & (2.0 * h >= 1e-6 * major);
  const B right = d >= 0;
  D x = right ? d + h : b, y = right ? b : h - d;
  const B flip = (y < 0) | ((y == 0) & (x < 0));
  x = flip ? -x : x;
  y = flip ? -y : y;
  const D inverse_length = 1.0 / root(x * x + y * y);
  x = x * inverse_length + 0.0;
  y = y * inverse_length + 0.0;
  out[0] = root(major);
  out[1] = root(minor);
  const D psi = atan2(y, x);
  out[2] = (psi >= pi ? psi - pi : psi) + 0.0;
  out[3] = out[1] / out[0];
}

/// report<2, 2> on lanes [i, i + L) of `c` (J, M, g from the kernels): the report columns;
/// c.redo set where the scalar path must decide (M not positive, an ellipse not in closed form).
[[gnu::always_inline]] inline void report(double near_singular_kappa_r, LaneChunk& c, int i) {
  D J[4], M[4], g[2];
  for (int e = 0; e < 4; ++e) J[e] = load(&c.J[e][i]), M[e] = load(&c.M[e][i]);
  for (int e = 0; e < 2; ++e) g[e] = load(&c.g[e][i]);
  // M = (M[0], M[2]; M[1], M[3]): determinant(), Sylvester's test, Eigen's 2 x 2 inverse.
  const D det_M = M[0] * M[3] - M[1] * M[2];
  B ok = (M[0] > 0) & (M[0] * M[3] - M[2] * M[1] > 0) & (det_M > 0);
  const D invdet = 1.0 / det_M;
  const D Mi[4] = {M[3] * invdet, -M[1] * invdet, -M[2] * invdet, M[0] * invdet};
  D G[4];  // J M^-1
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 2; ++col)
      G[2 * col + row] = J[row] * Mi[2 * col] + J[2 + row] * Mi[2 * col + 1];
  D vel[4], acc[4];
  ellipse(J[0], J[1], J[2], J[3], vel, ok);
  ellipse(G[0], G[1], G[2], G[3], acc, ok);
  const B singular = (vel[0] == 0) | (vel[1] <= singular_ratio * vel[0]);
  const D sigma = (M[0] + M[3]) / 2.0, e0 = M[0] - sigma, e1 = M[3] - sigma;
  const D columns[lane_report_columns] = {
      vel[0], vel[1], vel[2], acc[0], acc[1], acc[2], vel[3], acc[3], vel[0] * vel[1], vel[1],
      0.5 * (e0 * e0 + e1 * e1 + M[2] * M[2]), det_M, -G[0] * g[0] + -G[2] * g[1] + 0.0,
      -G[1] * g[0] + -G[3] * g[1] + 0.0, g[0] + 0.0, g[1] + 0.0};
  for (int k = 0; k < lane_report_columns; ++k) store(&c.report[k][i], columns[k]);
  const D det_J = J[0] * J[3] - J[1] * J[2];
  store(&c.singular[i], singular);
  store(&c.near_singular[i], singular | (vel[3] < near_singular_kappa_r));
  store(&c.negative_det_J[i], det_J < 0);
  store(&c.redo[i], ~ok);
}

void solve_chunk(const IkSolver::Planar2R& s, LaneChunk& c) {
  for (int i = 0; i < lane_chunk; i += L) solve(s, c, i);
}
void report_chunk(double near_singular_kappa_r, LaneChunk& c) {
  for (int i = 0; i < lane_chunk; i += L) report(near_singular_kappa_r, c, i);
}

}  // namespace DHGEN_LANES_NAMESPACE
