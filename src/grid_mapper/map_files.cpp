#include "wifi_map_merge/grid_mapper/map_files.h"

#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/grid_mapper/wifi_msgs.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
void writeMapFiles(const nav_msgs::OccupancyGrid& grid, const std::string& directory,
                   const std::string& name)
{
  writeMapServerFiles(toOccupancyGrid(grid, name), directory);
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
