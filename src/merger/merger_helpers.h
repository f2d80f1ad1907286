// Small helpers shared by the merger's ROS glue files (src/merger/merger_*.cpp); not installed.
#pragma once

#include <diagnostic_msgs/KeyValue.h>
#include <geometry_msgs/Point.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge::merger
{
/// "a, b, c", or "none".
inline std::string joined(const std::vector<std::string>& items)
{
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out.empty() ? "none" : out;
}

inline geometry_msgs::Point point(const Eigen::Vector2d& p)
{
  geometry_msgs::Point out;
  out.x = p.x();
  out.y = p.y();
  return out;
}

inline diagnostic_msgs::KeyValue keyValue(const std::string& key, const std::string& value)
{
  diagnostic_msgs::KeyValue out;
  out.key = key;
  out.value = value;
  return out;
}

}  // namespace wifi_map_merge::merger
