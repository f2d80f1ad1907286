// MRPT ICP refinement of a WiFi alignment on the occupancy grids (grid_mapper/grid_refinement.h):
// a room drawn in two frames whose true relative pose is known.
#include <gtest/gtest.h>

#include "wifi_map_merge/grid_mapper/grid_refinement.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
namespace
{
/// Walls of an irregular room (so that no shift or turn maps it onto itself), seen from a
/// frame at `pose` in the room's frame, rasterised at 5 cm.
OccupancyGrid roomSeenFrom(const Pose2D& pose)
{
  const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> walls = {
      {{0, 0}, {12, 0}}, {{12, 0}, {12, 5}}, {{12, 5}, {7, 5}},  {{7, 5}, {7, 9}},
      {{7, 9}, {0, 9}},  {{0, 9}, {0, 0}},   {{3, 3}, {4.5, 3}}, {{9, 1.5}, {9, 3.5}}};
  OccupancyGrid grid;
  grid.resolution = 0.05;
  grid.width = grid.height = 400;
  grid.origin = {-10.0, -10.0};
  grid.cells.assign(static_cast<std::size_t>(grid.width) * grid.height, -1);
  const Pose2D to_frame = inverse(pose);
  for (const auto& [a, b] : walls)
    for (double t = 0.0; t <= 1.0; t += 0.002)
    {
      const Eigen::Vector2d p = to_frame.apply(a + t * (b - a)) - grid.origin;
      const int col = static_cast<int>(p.x() / grid.resolution),
                row = static_cast<int>(p.y() / grid.resolution);
      if (col >= 0 && row >= 0 && col < grid.width && row < grid.height)
        grid.cells[static_cast<std::size_t>(row) * grid.width + col] = 100;
    }
  return grid;
}

TEST(GridRefinement, IcpPullsARoughEstimateOntoTheWalls)
{
  const Pose2D truth{1.5, -2.0, 0.4};
  const OccupancyGrid parent = roomSeenFrom({}), map = roomSeenFrom(truth);
  const Pose2D rough{truth.x + 0.8, truth.y - 0.6, truth.yaw + 0.05};
  const std::optional<GridMatch> refined = refineOnGrids(parent, map, rough);
  ASSERT_TRUE(refined.has_value());
  EXPECT_NEAR(refined->pose.x, truth.x, 0.1);
  EXPECT_NEAR(refined->pose.y, truth.y, 0.1);
  EXPECT_NEAR(wrapAngle(refined->pose.yaw - truth.yaw), 0.0, 0.02);
  EXPECT_GT(refined->score, 0.9);  // the same room: nearly every wall cell matches
}

TEST(GridRefinement, RefusesGridsWithoutWalls)
{
  OccupancyGrid empty = roomSeenFrom({});
  std::fill(empty.cells.begin(), empty.cells.end(), 0);
  EXPECT_FALSE(refineOnGrids(roomSeenFrom({}), empty, {}).has_value());
}

}  // namespace
}  // namespace grid_mapper
}  // namespace wifi_map_merge
