// Checks of incoming WiFi and laser scans (ROS-free, MRPT-free). A bad reading never becomes
// an entry of the WiFi log: each check says what was wrong so the caller can log it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wifi_map_merge
{
namespace grid_mapper
{
/// One access point as received, before any check.
struct AccessPointReading
{
  std::string bssid;
  std::string ssid;
  std::uint32_t frequency = 0;  ///< MHz
  double rssi = 0.0;            ///< dBm
};

/// One WiFi scan that passed the checks: stamp in seconds, every access point valid.
struct WifiScanRecord
{
  double stamp = 0.0;
  std::vector<AccessPointReading> access_points;
};

/// Lower-cases a BSSID written as six hex pairs joined by ':' (or '-'); nullopt when malformed.
std::optional<std::string> normalizeBssid(const std::string& bssid);

struct WifiScanCheck
{
  std::optional<WifiScanRecord> accepted;  ///< empty when the whole scan is refused
  std::string rejection;                   ///< why the scan was refused
  std::string kind;                  ///< "stamp", "time", "empty" or "invalid" (for throttling)
  std::vector<std::string> dropped;  ///< one line per access point left out of an accepted scan
};

/// Refuses a scan with a non-finite stamp, a stamp not after `previous_stamp` (time going
/// backwards or a duplicate), no access point, or no valid access point. Inside an accepted
/// scan, access points with a malformed BSSID, a non-finite RSSI, an RSSI outside
/// [kMinRssi, kMaxRssi] or a repeated BSSID are left out, each with a line in `dropped`.
WifiScanCheck checkWifiScan(double stamp, const std::vector<AccessPointReading>& access_points,
                            std::optional<double> previous_stamp);

/// Geometry and ranges of a planar laser scan, as in sensor_msgs/LaserScan.
struct LaserScanGeometry
{
  double angle_min = 0.0;
  double angle_max = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;
};

struct LaserScanCheck
{
  std::size_t valid = 0;         ///< ranges usable for SLAM
  std::size_t not_finite = 0;    ///< NaN or infinite (REP-117: no return / invalid)
  std::size_t out_of_range = 0;  ///< finite but outside [range_min, range_max)
  std::string rejection;         ///< non-empty when the whole scan must be refused
};

/// Refuses a scan with an inconsistent geometry (non-finite or non-positive increment, ranges
/// count not matching the angles, range_max <= range_min), or without any usable range.
LaserScanCheck checkLaserScan(const LaserScanGeometry& geometry, const std::vector<float>& ranges);

}  // namespace grid_mapper
}  // namespace wifi_map_merge
