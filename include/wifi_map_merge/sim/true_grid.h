// The occupancy grid a perfect mapper would build from a grid robot's drive: what its laser
// saw from the true poses, in the grid map's own frame. ROS-free.
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>

#include "wifi_map_merge/core/occupancy_grid.h"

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
  LaserOptions laser;
};

/// A map_server trinary image (0 occupied, 254 free, else unknown; row 0 the top) as the
/// grid written through writeMapServerFiles, its origin rounded to the millimetre (as the
/// simulator's yaml files always carried it).
OccupancyGrid gridFromTrinaryImage(const cv::Mat& image, double resolution,
                                   const Eigen::Vector2d& origin, const std::string& name);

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
