// Free conversion functions between ROS messages and the grid mapper's MRPT types; the WiFi
// and grid messages' own conversions (no MRPT) are in wifi_msgs.h.
#pragma once

#include <geometry_msgs/Transform.h>
#include <mrpt/obs/obs_frwds.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/LaserScan.h>
#include <memory>
#include <string>
#include <vector>

#include "wifi_map_merge/grid_mapper/pose2d.h"
#include "wifi_map_merge/grid_mapper/scan_checks.h"
#include "wifi_map_merge/grid_mapper/wifi_msgs.h"

namespace mrpt::maps
{
class COccupancyGridMap2D;
}

namespace wifi_map_merge
{
namespace grid_mapper
{
/// The planar part of a transform (yaw from the quaternion, through mrpt::ros1bridge).
Pose2D toPose2D(const geometry_msgs::Transform& transform);
geometry_msgs::Transform toTransformMsg(const Pose2D& pose);

LaserScanGeometry geometryOf(const sensor_msgs::LaserScan& scan);

/// A checked LaserScan (see checkLaserScan) as an MRPT observation seen from `sensor_pose`
/// (the laser in base_link).
std::shared_ptr<mrpt::obs::CObservation2DRangeScan> toMrptScan(
    const sensor_msgs::LaserScan& scan, const geometry_msgs::Transform& sensor_pose);

/// The occupancy grid through mrpt::ros1bridge::toROS.
nav_msgs::OccupancyGrid toOccupancyGridMsg(const mrpt::maps::COccupancyGridMap2D& grid,
                                           const std::string& frame_id, const ros::Time& stamp);

}  // namespace grid_mapper
}  // namespace wifi_map_merge
