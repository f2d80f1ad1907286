// Helpers of the appearance component's ROS tests (the mapper's rostests and the bag reader's
// test): spinning until a condition holds, a ~status value, and a one-access-point WiFi scan.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <ros/ros.h>

#include <string>

#include "wifi_map_merge/WifiScan.h"

namespace wifi_map_merge::test
{
/// Spins until `done` or the bound (a bound on a failing test, not a speed requirement).
template <class Done>
bool spinUntil(Done done, double bound_seconds = 120.0)
{
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(bound_seconds);
  while (!done() && ros::ok() && ros::WallTime::now() < end)
  {
    ros::spinOnce();
    ros::WallDuration(0.02).sleep();
  }
  return done();
}

/// The value of `key` in a status, or empty.
inline std::string valueOf(const diagnostic_msgs::DiagnosticStatus& status, const std::string& key)
{
  for (const auto& entry : status.values)
    if (entry.key == key) return entry.value;
  return "";
}

/// A scan at `stamp` of one access point heard at -40 - i dBm (so that each vertex's WiFi
/// names its frame).
inline WifiScan scanAt(double stamp, int i)
{
  WifiScan scan;
  scan.header.stamp = ros::Time(stamp);
  WifiAccessPoint access_point;
  access_point.bssid = "a4:2b:8c:00:00:01";
  access_point.rssi = -40.0f - static_cast<float>(i);
  scan.access_points.push_back(access_point);
  return scan;
}
}  // namespace wifi_map_merge::test
