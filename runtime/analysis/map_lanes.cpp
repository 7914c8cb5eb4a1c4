// A map's points on the planar 2R, lane_chunk of a circle at a time (map_steps.hpp,
// MapPoints::evaluate_lanes): the closed-form IK and the 2 x 2 report in vector lanes (2 or,
// where the processor has AVX2, 4 at once; map_lanes_body.inc), the kernels J, M and g point
// by point between them. The same operations as the scalar path's, lane by lane, so the same
// bits: a row equals MapPoints::evaluate's (tests/test_map_lanes.cpp).
#include <cmath>
#include <cstdint>
#include <cstring>

#ifdef __x86_64__
#include <immintrin.h>
#endif

#include "analysis/fast_atan2.hpp"
#include "analysis/map_steps.hpp"

namespace dhgen::map_steps {

namespace {

constexpr int lane_report_columns = 16;  // vel_major .. tau_static_2 of a 2-row, 2-joint map

/// lane_chunk points' IK targets, solutions, kernels' values and report columns, component by
/// component (structure of arrays, so that lanes load contiguously). Masks are -1 or 0.
struct LaneChunk {
  double x[lane_chunk], y[lane_chunk];
  double q[2][lane_chunk], sin_q[2][lane_chunk], cos_q[2][lane_chunk];
  std::int64_t reached[lane_chunk];
  double J[4][lane_chunk], M[4][lane_chunk], g[2][lane_chunk];  // J, M column-major
  double report[lane_report_columns][lane_chunk];
  std::int64_t singular[lane_chunk], near_singular[lane_chunk], negative_det_J[lane_chunk],
      redo[lane_chunk];
};

}  // namespace

#ifdef __GNUC__
#define DHGEN_LANES 2
#define DHGEN_LANES_NAMESPACE lanes2
#include "analysis/map_lanes_body.inc"
#undef DHGEN_LANES
#undef DHGEN_LANES_NAMESPACE
#if __x86_64__ && !__clang__
#define DHGEN_LANES_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2")
#define DHGEN_LANES 4
#define DHGEN_LANES_NAMESPACE lanes4
#include "analysis/map_lanes_body.inc"
#undef DHGEN_LANES
#undef DHGEN_LANES_NAMESPACE
#pragma GCC pop_options
#endif
#endif

namespace {

bool lanes_available() {
#ifdef __GNUC__
  return true;
#else
  return false;
#endif
}

/// The lane code's IK, then kernels(c), then the report: 4 lanes at a time where the processor
/// has AVX2.
template <class KernelValues>
void solve_and_report(const MapPoints& points, LaneChunk& c, const KernelValues& kernels) {
#ifdef __GNUC__
#ifdef DHGEN_LANES_AVX2
  if (points.lane_width == 4 && MapPoints::widest_lanes() == 4) {  // never without AVX2
    lanes4::solve_chunk(*points.lanes, c);
    kernels(c);
    lanes4::report_chunk(points.report_options.near_singular_kappa_r, c);
    return;
  }
#endif
  lanes2::solve_chunk(*points.lanes, c);
  kernels(c);
  lanes2::report_chunk(points.report_options.near_singular_kappa_r, c);
#else
  (void)points, (void)c, (void)kernels;
#endif
}

}  // namespace

int MapPoints::widest_lanes() {
#ifdef DHGEN_LANES_AVX2
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) return 4;
#endif
  return 2;
}

bool MapPoints::lanes_fit() const {
  return lanes_available() && solver.planar_2r() && n == 2 && model.task.size() == 2 &&
         selection.rows.size() == 2 && selection.joints.size() == 2 &&
         report_options.dci_weights.size() == 0 &&
         layout.names.size() == column::q + 2 + lane_report_columns;
}

void MapPoints::evaluate_lanes(double r, int j0, int count, double* rows, signed char* sides,
                               bool* redo) const {
  LaneChunk c;
  Eigen::Vector3d p[lane_chunk];
  for (int k = 0; k < lane_chunk; ++k) {  // past count: the last point again
    const int j = j0 + (k < count ? k : count - 1);
    double target[3];
    place(r, cos_phi[j], sin_phi[j], p[k], target);
    c.x[k] = target[0], c.y[k] = target[1];
  }
  const int m = kernels.task_rows();
  const auto kernel_values = [&](LaneChunk& c) {
    double j_full[max_task_rows * 2], m_full[4], g_full[2];
    for (int k = 0; k < lane_chunk; ++k) {
      const double q[2] = {c.q[0][k], c.q[1][k]}, s[2] = {c.sin_q[0][k], c.sin_q[1][k]},
                   co[2] = {c.cos_q[0][k], c.cos_q[1][k]};
      if (c.reached[k] && k < count) {
        kernels.jacobian_sincos(q, s, co, j_full);
        kernels.mass_matrix_sincos(q, s, co, m_full);
        kernels.gravity_sincos(q, s, co, g_full);
      } else {
        std::fill(j_full, j_full + 2 * m, 0.0), std::fill(m_full, m_full + 4, 0.0);
        std::fill(g_full, g_full + 2, 0.0);
      }
      for (int b = 0; b < 2; ++b) {  // as reduced_model (manipulability.cpp) cuts them
        const int jb = selection.joints[b];
        c.g[b][k] = g_full[jb];
        for (int a = 0; a < 2; ++a) c.J[2 * b + a][k] = j_full[jb * m + selection.rows[a]];
        for (int a = 0; a < 2; ++a) c.M[2 * b + a][k] = m_full[jb * 2 + selection.joints[a]];
      }
    }
  };
  solve_and_report(*this, c, kernel_values);
  const std::size_t ncol = layout.names.size();
  for (int k = 0; k < count; ++k) {
    double* row = rows + k * ncol;
    redo[k] = c.reached[k] && c.redo[k];
    if (redo[k]) continue;
    if (!c.reached[k]) std::fill(row, row + ncol, 0.0);  // a reached row is written whole
    row[column::r] = r;
    row[column::phi] = angles[j0 + k];
    for (int e = 0; e < 3; ++e) row[column::position + e] = p[k][e] + 0.0;
    sides[k] = 0;
    if (!c.reached[k]) continue;
    row[column::reachable] = 1;
    row[column::singular] = c.singular[k] ? 1 : 0;
    row[column::near_singular] = c.near_singular[k] ? 1 : 0;
    for (int e = 0; e < 2; ++e) row[column::q + e] = c.q[e][k] + 0.0;
    for (int e = 0; e < lane_report_columns; ++e) row[layout.first_report + e] = c.report[e][k];
    sides[k] = c.singular[k] ? 2 : c.negative_det_J[k] ? -1 : 1;
  }
}

}  // namespace dhgen::map_steps
