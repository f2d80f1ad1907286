// Refines a WiFi estimate of one grid map's frame in another's on the occupancy grids
// themselves: the occupied cells of both as MRPT point maps, aligned by MRPT's ICP from the
// WiFi estimate. ROS-free (MRPT only); the engine's alignment takes it as a GridRefinement.
#pragma once

#include <optional>

#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/core/pose2.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
struct GridRefinementOptions
{
  double max_correction = 3.0;       ///< metres: ICP may move the estimate this far
  double max_rotation = 0.35;        ///< radians
  double min_goodness = 0.6;         ///< MRPT ICP's share of matched points to accept
};

/// The pose of `map`'s frame in `parent`'s, refined from `initial`; nothing when either grid
/// has too few occupied cells, ICP does not converge, or it moves further than allowed.
std::optional<Pose2D> refineOnGrids(const OccupancyGrid& parent, const OccupancyGrid& map,
                                    const Pose2D& initial,
                                    const GridRefinementOptions& options = {});

}  // namespace grid_mapper
}  // namespace wifi_map_merge
