// The occupancy grid a perfect mapper would build from a grid robot's drive: what its laser
// saw from the true poses, in the grid map's own frame. ROS-free.
#pragma once

#include <string>

#include "wifi_map_merge/sim/sensors.h"
#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/sim/world.h"

namespace wifi_map_merge
{
namespace sim
{
struct TrueGridOptions
{
  double resolution = 0.05;  ///< metres per cell
  double spacing = 0.25;     ///< metres of driving between two noise-free sweeps
  LaserParams laser;
};

/// Writes <folder>/map.pgm and map.yaml (map_server: 0 occupied, 254 free, 205 unknown; origin
/// in the frame of robot.frame) from noise-free sweeps cast from robot's true poses along the
/// part of its path where it logged WiFi.
void writeTrueGridMap(const World& world, const RobotRun& robot, const TrueGridOptions& options,
                      const std::string& folder);

/// writeTrueGridMap for every grid robot of `team` into <directory>/grid_<map>/.
void writeTrueGridMaps(const SimulatedTeam& team, const std::string& directory,
                       const TrueGridOptions& options = TrueGridOptions());

}  // namespace sim
}  // namespace wifi_map_merge
