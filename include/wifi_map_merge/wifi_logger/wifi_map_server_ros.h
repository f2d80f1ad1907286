// ROS glue of wifi_map_server: serves a saved grid_<name>/ folder (map.yaml + wifi.csv) as the
// latched `map` (nav_msgs/OccupancyGrid) and `wifi_map` (wifi_map_merge/WifiMap) a live grid
// robot publishes, so that a map saved earlier joins a live merge. Parameters:
// docs/wifi_logger.md.
#pragma once

#include <ros/ros.h>
#include <string>

#include "wifi_map_merge/core/clustering.h"

namespace wifi_map_merge
{
namespace wifi_logger
{
struct MapServerOptions
{
  std::string directory;  ///< the grid_<name>/ folder; required
  std::string map_name;   ///< empty: the folder's name without "grid_"
  std::string frame_id = "map";
  ClusteringOptions clustering;
};

/// Reads and validates every ~parameter; throws std::invalid_argument naming the parameter.
MapServerOptions readServerParams(const ros::NodeHandle& private_nh);

class WifiMapServerRos
{
 public:
  /// Reads the folder and publishes both topics once (latched); throws std::runtime_error
  /// naming the file and the field that is wrong.
  WifiMapServerRos(ros::NodeHandle nh, ros::NodeHandle private_nh);

 private:
  MapServerOptions params_;
  ros::Publisher map_pub_, wifi_map_pub_;
};

}  // namespace wifi_logger
}  // namespace wifi_map_merge
