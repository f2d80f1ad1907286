// Conversions between the grid robots' ROS messages and the engine's types (free functions,
// tested alone in test/merger/test_conversions.cpp).

#include <cmath>

#include "wifi_map_merge/merger/merger_ros.h"

namespace wifi_map_merge::merger
{
GridWifiMap toGridWifiMap(const WifiMap& message, const std::string& name,
                          std::vector<std::string>& problems)
{
  GridWifiMap map;
  map.name = name;
  for (std::size_t i = 0; i < message.scans.size(); ++i)
  {
    const LocatedWifiScan& scan = message.scans[i];
    const std::string where = "wifi_map of '" + name + "', scan " + std::to_string(i);
    if (!std::isfinite(scan.x) || !std::isfinite(scan.y))
    {
      problems.push_back(where + ": position is not finite; scan dropped");
      continue;
    }
    GridScan out;
    out.stamp = scan.stamp.toSec();
    out.position = {scan.x, scan.y};
    for (std::size_t j = 0; j < scan.access_points.size(); ++j)
    {
      const WifiAccessPoint& ap = scan.access_points[j];
      const bool blank =
          ap.bssid.empty() || ap.bssid.find_first_of(" \t\r\n,") != std::string::npos;
      if (blank || !std::isfinite(ap.rssi) || ap.rssi < kMinRssi || ap.rssi > kMaxRssi)
      {
        problems.push_back(where + ", access point " + std::to_string(j) + " ('" + ap.bssid +
                           "', " + std::to_string(ap.rssi) + " dBm): " +
                           (blank ? "empty or malformed bssid" : "rssi outside [-120, 0] dBm") +
                           "; reading dropped");
        continue;
      }
      out.readings.push_back({ap.bssid, ap.rssi});
    }
    map.scans.push_back(std::move(out));
  }
  return map;
}

std::string checkWifiMapSize(const WifiMap& message, const GridRobot& robot, std::size_t max_scans)
{
  if (message.scans.size() <= max_scans) return "";
  return robot.ns + "/wifi_map of grid map '" + robot.name +
         "' refused: " + std::to_string(message.scans.size()) +
         " scans, more than ~max_wifi_map_scans (" + std::to_string(max_scans) + ")";
}

}  // namespace wifi_map_merge::merger
