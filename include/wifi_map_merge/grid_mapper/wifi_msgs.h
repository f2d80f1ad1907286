// Conversions between the package's WiFi messages, nav_msgs/OccupancyGrid and the ROS-free
// types of the WiFi log and the engine. ROS messages only (no MRPT), so that every node that
// logs or serves WiFi maps (grid_mapper, wifi_logger, wifi_map_server) shares them.
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <ros/time.h>
#include <string>
#include <vector>

#include "wifi_map_merge/WifiMap.h"
#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/grid_mapper/scan_checks.h"
#include "wifi_map_merge/grid_mapper/wifi_log.h"
#include "wifi_map_merge/ros_occupancy_grid.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
std::vector<AccessPointReading> toReadings(const WifiScan& scan);
/// The inverse of toReadings.
std::vector<WifiAccessPoint> toAccessPointMsgs(const std::vector<AccessPointReading>& readings);

/// The WiFi map for the merger: every placed scan with its cluster, and the cluster centroids;
/// `scans` are the log's scans that snapshot.scan_index points into.
WifiMap toWifiMapMsg(const WifiSnapshot& snapshot, const std::vector<WifiScanRecord>& scans,
                     const std::string& frame_id, const ros::Time& stamp);
WifiMap toWifiMapMsg(const WifiSnapshot& snapshot, const WifiLog& log, const std::string& frame_id,
                     const ros::Time& stamp);

/// Same scans at the same positions and the same clusters: nothing new for the merger.
bool sameWifiMapContent(const WifiMap& a, const WifiMap& b);

/// nav_msgs/OccupancyGrid and the engine's grid: the package's one pair (ros_occupancy_grid.h).
using ::wifi_map_merge::toOccupancyGrid;
using ::wifi_map_merge::toOccupancyGridMsg;

}  // namespace grid_mapper
}  // namespace wifi_map_merge
