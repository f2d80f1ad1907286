// What the merger writes for people and other tools: each grid map in map_server's format,
// the placed graph as GraphML, and a PNG of grid maps plus graph. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge::merger
{
/// An occupancy grid as nav_msgs/OccupancyGrid holds it: row-major from the origin cell,
/// values -1 (unknown) or 0..100.
struct GridImage
{
  std::string name;
  std::string frame;
  int width = 0;
  int height = 0;
  double resolution = 0.05;                          ///< metres per cell
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< of cell (0, 0), the map's frame
  double origin_yaw = 0.0;
  std::vector<std::int8_t> cells;
  /// Empty string, or what is wrong (sizes, resolution, values).
  std::string check() const;
};

/// Where each grid map is drawn in the merged frame: x offset, y offset, yaw.
struct Pose2
{
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const;
};

/// Grid maps side by side along x (a display layout, not a measured transform), unless a
/// pose is given for a map in `known`.
std::map<std::string, Pose2> layoutGrids(const std::vector<GridImage>& grids,
                                         const std::map<std::string, Pose2>& known,
                                         double gap = 2.0);

/// `directory`/map.pgm + map.yaml (map_server trinary, thresholds 0.65 / 0.196); written to
/// temporary names and renamed. Throws std::runtime_error naming the file.
void writeMapServerFiles(const GridImage& grid, const std::string& directory);

/// The placed graph: one node per vertex (map, grid map, x, y, confidence, sigma), one edge
/// per appearance edge (weight). Throws std::runtime_error naming the file.
void writeGraphMl(const std::vector<VertexPlacement>& placements,
                  const std::map<std::string, std::vector<AppearanceEdge>>& edges,
                  const std::string& path);

/// Colour of a grid map's vertices (by index), as 0..1 RGB; grey for "outside every map".
Eigen::Vector3d mapColour(int index);
Eigen::Vector3d outsideColour();

/// PNG of every grid map at its layout pose with the placed vertices (colour by grid map,
/// size by confidence), the edges between placed vertices, and the vertices outside every
/// map in a grey row below. Throws std::runtime_error naming the file.
void renderMergedPng(const std::vector<GridImage>& grids,
                     const std::map<std::string, Pose2>& layout,
                     const std::vector<VertexPlacement>& placements,
                     const std::map<std::string, std::vector<AppearanceEdge>>& edges,
                     const std::string& path, double pixels_per_metre = 20.0);

}  // namespace wifi_map_merge::merger
