// What the merger writes for people and other tools: each grid map in map_server's format,
// the placed graph as GraphML, and a PNG of grid maps plus graph. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/core/pose2.h"
#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge::merger
{
/// An occupancy grid as nav_msgs/OccupancyGrid holds it (the package's one grid type).
using GridImage = ::wifi_map_merge::OccupancyGrid;

/// A grid map's pose in the merged frame: x offset, y offset, yaw.
using Pose2 = ::wifi_map_merge::Pose2D;

/// The placed graph: one node per vertex (map, grid map, x, y, confidence, sigma), one edge
/// per appearance edge (weight). Throws std::runtime_error naming the file.
void writeGraphMl(const std::vector<VertexPlacement>& placements,
                  const std::map<std::string, std::vector<AppearanceEdge>>& edges,
                  const std::string& path);

/// Colour of a grid map's vertices (by index), as 0..1 RGB; grey for "outside every map".
Eigen::Vector3d mapColour(int index);
Eigen::Vector3d outsideColour();

/// PNG of every grid map at its pose in `poses` (identity when it has none) with the placed
/// vertices (colour by grid map,
/// size by confidence), the edges between placed vertices, and the vertices outside every
/// map in a grey row below. Throws std::runtime_error naming the file.
void renderMergedPng(const std::vector<GridImage>& grids, const std::map<std::string, Pose2>& poses,
                     const std::vector<VertexPlacement>& placements,
                     const std::map<std::string, std::vector<AppearanceEdge>>& edges,
                     const std::string& path, double pixels_per_metre = 20.0);

}  // namespace wifi_map_merge::merger
