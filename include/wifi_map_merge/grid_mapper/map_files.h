// map.yaml + map.pgm in map_server's format (trinary), as docs/formats.md asks for grid_<name>/:
// the grid mapper's grid written by the core's one map writer (writeMapServerFiles).
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <string>

namespace wifi_map_merge
{
namespace grid_mapper
{
/// Writes `directory`/map.pgm and map.yaml (created with its parents; each file written to a
/// temporary name and renamed, so a reader never sees half a map) through the core's
/// writeMapServerFiles; `name` names the map in errors. Throws std::runtime_error.
void writeMapFiles(const nav_msgs::OccupancyGrid& grid, const std::string& directory,
                   const std::string& name = "");

}  // namespace grid_mapper
}  // namespace wifi_map_merge
