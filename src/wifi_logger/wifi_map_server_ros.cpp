#include "wifi_map_merge/wifi_logger/wifi_map_server_ros.h"

#include <nav_msgs/OccupancyGrid.h>

#include "wifi_map_merge/WifiMap.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/grid_mapper/wifi_msgs.h"
#include "wifi_map_merge/ros_parameter.h"
#include "wifi_map_merge/wifi_logger/saved_map.h"

namespace wifi_map_merge
{
namespace wifi_logger
{
MapServerOptions readServerParams(const ros::NodeHandle& pnh)
{
  MapServerOptions p;
  p.directory = readParameter(pnh, "directory", p.directory);
  p.map_name = readParameter(pnh, "map_name", p.map_name);
  p.frame_id = readParameter(pnh, "frame_id", p.frame_id);
  p.clustering.max_diameter = readParameter(pnh, "cluster_max_diameter", p.clustering.max_diameter);
  const int min_size =
      readParameter(pnh, "cluster_min_size", static_cast<int>(p.clustering.min_size));
  if (p.directory.empty())
    throw std::invalid_argument("parameter ~directory is required: the grid_<name>/ folder");
  if (p.map_name.empty()) p.map_name = mapNameOfFolder(p.directory);
  if (!isValidMapName(p.map_name))
    throw std::invalid_argument("parameter ~map_name '" + p.map_name +
                                "' must match [a-z0-9_]+ (set it when the folder is not "
                                "named grid_<name>)");
  if (p.frame_id.empty() || p.frame_id.front() == '/')
    throw std::invalid_argument("parameter ~frame_id must be a non-empty frame id without '/'");
  if (!(p.clustering.max_diameter > 0.0))
    throw std::invalid_argument("parameter ~cluster_max_diameter must be > 0 metres");
  if (min_size < 1) throw std::invalid_argument("parameter ~cluster_min_size must be >= 1");
  p.clustering.min_size = static_cast<std::size_t>(min_size);
  return p;
}

WifiMapServerRos::WifiMapServerRos(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : params_(readServerParams(private_nh))
{
  const SavedMap saved = readSavedMap(params_.directory, params_.map_name, params_.clustering);
  const ros::Time now = ros::Time::now();
  map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  wifi_map_pub_ = nh.advertise<WifiMap>("wifi_map", 1, true);
  map_pub_.publish(grid_mapper::toOccupancyGridMsg(saved.grid, params_.frame_id, now));
  wifi_map_pub_.publish(
      grid_mapper::toWifiMapMsg(saved.snapshot, saved.scans, params_.frame_id, now));
  ROS_INFO_STREAM("wifi_map_server: serving map '"
                  << params_.map_name << "' from " << params_.directory << " (" << saved.grid.width
                  << "x" << saved.grid.height << " cells, " << saved.snapshot.map.scans.size()
                  << " WiFi scans) in frame " << params_.frame_id);
}

}  // namespace wifi_logger
}  // namespace wifi_map_merge
