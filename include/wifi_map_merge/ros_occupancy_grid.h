// nav_msgs/OccupancyGrid to and from the package's grid (core/occupancy_grid.h): one pair of
// conversions for every node that receives or publishes grids (grid mapper, wifi_logger's map
// server, merger). Header-only, so that no component needs another's library for it.
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>

#include <cstdint>
#include <string>

#include "wifi_map_merge/core/occupancy_grid.h"

namespace wifi_map_merge
{
/// The message's cells, size, resolution, origin and frame; check() tells what is wrong with
/// a malformed one.
inline OccupancyGrid toOccupancyGrid(const nav_msgs::OccupancyGrid& msg, const std::string& name)
{
  OccupancyGrid grid;
  grid.name = name;
  grid.frame = msg.header.frame_id;
  grid.width = static_cast<int>(msg.info.width);
  grid.height = static_cast<int>(msg.info.height);
  grid.resolution = msg.info.resolution;
  grid.origin = Eigen::Vector2d(msg.info.origin.position.x, msg.info.origin.position.y);
  grid.origin_yaw = tf2::getYaw(msg.info.origin.orientation);
  grid.cells.assign(msg.data.begin(), msg.data.end());
  return grid;
}

inline nav_msgs::OccupancyGrid toOccupancyGridMsg(const OccupancyGrid& grid,
                                                  const std::string& frame_id,
                                                  const ros::Time& stamp)
{
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  msg.info.map_load_time = stamp;
  msg.info.resolution = static_cast<float>(grid.resolution);
  msg.info.width = static_cast<std::uint32_t>(grid.width);
  msg.info.height = static_cast<std::uint32_t>(grid.height);
  msg.info.origin.position.x = grid.origin.x();
  msg.info.origin.position.y = grid.origin.y();
  tf2::Quaternion rotation;
  rotation.setRPY(0.0, 0.0, grid.origin_yaw);
  msg.info.origin.orientation.x = rotation.x();
  msg.info.origin.orientation.y = rotation.y();
  msg.info.origin.orientation.z = rotation.z();
  msg.info.origin.orientation.w = rotation.w();
  msg.data.assign(grid.cells.begin(), grid.cells.end());
  return msg;
}

}  // namespace wifi_map_merge
