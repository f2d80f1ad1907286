// map.yaml + map.pgm in map_server's format (trinary), as docs/formats.md asks for grid_<name>/.
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <string>

namespace wifi_map_merge
{
namespace grid_mapper
{
/// Thresholds written to map.yaml; cells at or above occupied_thresh are black, at or below
/// free_thresh white, unknown (-1) and anything between grey.
constexpr double kOccupiedThresh = 0.65;
constexpr double kFreeThresh = 0.196;

/// Writes `directory`/map.pgm and map.yaml (created with its parents; each file written to a
/// temporary name and renamed, so a reader never sees half a map). Throws std::runtime_error.
void writeMapFiles(const nav_msgs::OccupancyGrid& grid, const std::string& directory);

}  // namespace grid_mapper
}  // namespace wifi_map_merge
