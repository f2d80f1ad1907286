// Refines a WiFi estimate of one grid map's frame in another's on the occupancy grids
// themselves: the occupied cells of both as MRPT point maps, aligned by MRPT's ICP from the
// WiFi estimate. ROS-free (MRPT only); the engine's alignment takes it as a GridRefinement.
#pragma once

#include <cstddef>
#include <optional>

#include "wifi_map_merge/core/grid_alignment.h"
#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/core/pose2.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
struct GridRefinementOptions
{
  double max_correction = 4.0;   ///< metres: ICP may move the estimate this far
  double max_rotation = 0.35;    ///< radians
  double min_goodness = 0.2;     ///< MRPT ICP's share of matched points, to accept
  double start_distance = 2.0;   ///< metres: ICP's first matching distance
  double start_step = 1.0;       ///< metres between the starts around the estimate
  double start_yaw_step = 0.05;  ///< radians between the starts' headings
  std::size_t min_points = 30;   ///< occupied cells each grid needs
};

/// The pose of `map`'s frame in `parent`'s, refined from `initial`, scored by how well the
/// walls agree where both grids know the ground; nothing when either grid has too few walls,
/// too little common ground, agrees less than min_goodness, or ICP moved too far.
std::optional<GridMatch> refineOnGrids(const OccupancyGrid& parent, const OccupancyGrid& map,
                                       const Pose2D& initial,
                                       const GridRefinementOptions& options = {});

}  // namespace grid_mapper
}  // namespace wifi_map_merge
