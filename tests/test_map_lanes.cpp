// The planar 2R's map points in vector lanes (runtime/analysis/map_lanes.cpp) against the
// scalar path they mirror (MapPoints::evaluate: IkSolver::solve, manipulability_values): every
// row and side bit for bit, over grids with unreachable points, the singular centre, the
// near-circle points the lanes leave to the scalar path, both branches and a chunk's tail.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "analysis/ik.hpp"
#include "analysis/map_steps.hpp"
#include "backends.hpp"
#include "support.hpp"

namespace dhgen {
namespace {

using map_steps::lane_chunk;

struct Counts {
  long points = 0, redone = 0, reached = 0;
};

/// Every chunk of every circle of `grid` both ways, in `width` lanes (0: the widest); rows and
/// sides compared with memcmp.
Counts compare_lanes(const std::string& branch, const MapGrid& grid, int width = 0) {
  const Model model = load_model(test::robot_path("planar2r"));
  const auto kernels = make_kernels(model, "generated");
  const Selection selection = make_selection(model);
  const IkSolver solver(model, *kernels, branch);
  const map_steps::Layout layout = map_steps::make_layout(model, selection);
  map_steps::MapPoints points(model, *kernels, grid, selection, solver, layout);
  if (width) points.lane_width = width;
  if (!points.lanes) {  // the lanes would dereference it
    ADD_FAILURE() << "the planar 2R's map does not take the lanes";
    return {};
  }
  const std::size_t ncol = layout.names.size();
  std::vector<double> lanes(lane_chunk * ncol), scalar(ncol);
  Counts n;
  for (int i = 0; i < grid.radii; ++i)
    for (int j0 = 0; j0 < grid.angles; j0 += lane_chunk) {
      const int count = std::min(lane_chunk, grid.angles - j0);
      signed char sides[lane_chunk];
      bool redo[lane_chunk];
      points.evaluate_lanes(grid.radius(i), j0, count, lanes.data(), sides, redo);
      for (int k = 0; k < count; ++k) {
        ++n.points;
        const signed char side = points.evaluate(grid.radius(i), j0 + k, scalar.data());
        n.reached += side != 0;
        if (redo[k]) {
          ++n.redone;
          continue;
        }
        EXPECT_EQ(sides[k], side) << "r " << grid.radius(i) << ", angle " << j0 + k;
        EXPECT_EQ(std::memcmp(&lanes[k * ncol], scalar.data(), ncol * sizeof(double)), 0)
            << "r " << grid.radius(i) << ", angle " << j0 + k;
      }
    }
  return n;
}

MapGrid grid(const std::string& radii, const std::string& angles) {
  MapGrid g;
  parse_radii(radii, g);
  parse_angles(angles, g);
  return g;
}

TEST(MapLanes, RowsAreTheScalarPathsBitForBit) {
  // Radii from the singular centre (r = 0) to beyond the reach (0.5 m); 53 angles: three full
  // chunks and a tail of 5.
  const Counts down = compare_lanes("elbow-down", grid("0:0.6:61", "53"));
  EXPECT_EQ(down.points, 61 * 53);
  EXPECT_LT(down.reached, down.points);   // beyond the reach: unreachable lanes
  EXPECT_GT(down.redone, 0);              // r = 0: left to the scalar path
  EXPECT_LT(down.redone, down.points / 10);  // the rest in lanes
  const Counts up = compare_lanes("elbow-up", grid("0.001:0.499:40", "-3:2:33"));
  EXPECT_EQ(up.reached, up.points);
  EXPECT_LT(up.redone, up.points / 10);
}

TEST(MapLanes, TwoLanesAsWellAsTheWidest) {  // SSE2's, which a processor with AVX2 does not pick
  EXPECT_GE(map_steps::MapPoints::widest_lanes(), 2);
  const Counts n = compare_lanes("elbow-down", grid("0:0.6:31", "45"), 2);
  EXPECT_GT(n.redone, 0);
  EXPECT_LT(n.redone, n.points / 10);
}

TEST(MapLanes, AnOffsetOriginMixesReachableAndUnreachableLanes) {
  MapGrid g = grid("0.05:0.6:23", "40");
  g.origin = Eigen::Vector3d(0.2, -0.1, 0);
  const Counts n = compare_lanes("elbow-down", g);
  EXPECT_GT(n.reached, n.points / 4);
  EXPECT_LT(n.reached, n.points);
}

}  // namespace
}  // namespace dhgen
