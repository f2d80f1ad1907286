// Conversions between the grid robots' ROS messages and the engine's types (free functions,
// tested alone in test/merger/test_conversions.cpp).

#include <cmath>
#include <cstdint>
#include <optional>

#include "wifi_map_merge/merger/merger_ros.h"

namespace wifi_map_merge::merger
{
namespace
{
/// Converts `scan` into `out` (its buffers reused), its bad readings dropped and described
/// ("<source>, scan <index>"); false when its position is not finite (scan dropped).
bool toGridScan(const LocatedWifiScan& scan, const std::string& source, std::size_t index,
                std::vector<std::string>& problems, GridScan& out)
{
  const auto where = [&] { return source + ", scan " + std::to_string(index); };
  if (!std::isfinite(scan.x) || !std::isfinite(scan.y))
  {
    problems.push_back(where() + ": position is not finite; scan dropped");
    return false;
  }
  out.stamp = scan.stamp.toSec();
  out.position = {scan.x, scan.y};
  out.readings.clear();
  // Grown by doubling, a scan's readings would hold up to twice their count: a 100x map's
  // 6.8 million readings came to 240 MB more.
  out.readings.reserve(scan.access_points.size());
  for (std::size_t j = 0; j < scan.access_points.size(); ++j)
  {
    const WifiAccessPoint& ap = scan.access_points[j];
    const bool blank = ap.bssid.empty() || ap.bssid.find_first_of(" \t\r\n,") != std::string::npos;
    if (blank || !std::isfinite(ap.rssi) || ap.rssi < kMinRssi || ap.rssi > kMaxRssi)
    {
      problems.push_back(where() + ", access point " + std::to_string(j) + " ('" + ap.bssid +
                         "', " + std::to_string(ap.rssi) + " dBm): " +
                         (blank ? "empty or malformed bssid" : "rssi outside [-120, 0] dBm") +
                         "; reading dropped");
      continue;
    }
    out.readings.push_back({ap.bssid, ap.rssi});
  }
  return true;
}

/// The engine's scan of a message's (see above); none when its position is not finite.
std::optional<GridScan> toGridScan(const LocatedWifiScan& scan, const std::string& source,
                                   std::size_t index, std::vector<std::string>& problems)
{
  GridScan out;
  if (!toGridScan(scan, source, index, problems, out)) return std::nullopt;
  return out;
}
}  // namespace

void readStreamedWifiMap(ros::serialization::IStream& stream, StreamedWifiMap& out)
{
  stream.next(out.header);
  stream.next(out.map_name);
  std::uint32_t count = 0;
  stream.next(count);
  out.scans_sent = count;
  out.map = PackedWifiMap(out.name);
  out.problems.clear();
  out.refused = count > out.max_scans;
  if (out.refused) return;  // the rest is never read
  const std::string source = "wifi_map of '" + out.name + "'";
  LocatedWifiScan scan;  // one at a time, its strings' buffers reused
  GridScan converted;    // the same
  for (std::size_t i = 0; i < count; ++i)
  {
    stream.next(scan);
    if (toGridScan(scan, source, i, out.problems, converted)) out.map.append(converted);
  }
  out.map.shrinkToFit();
}

std::vector<GridScan> toGridScans(const WifiMapUpdate& message, std::size_t skip,
                                  const std::string& name, std::vector<std::string>& problems)
{
  std::vector<GridScan> scans;
  const std::string source = "wifi_map_updates of '" + name + "'";
  for (std::size_t i = skip; i < message.scans.size(); ++i)
    if (auto scan = toGridScan(message.scans[i], source, message.first_scan + i, problems))
      scans.push_back(std::move(*scan));
  return scans;
}

namespace
{
std::string sizeRefusal(std::size_t scans, const GridRobot& robot, std::size_t max_scans,
                        const std::string& topic, const std::string& what)
{
  if (scans <= max_scans) return "";
  return robot.ns + "/" + topic + " of grid map '" + robot.name + "' refused: " + what +
         std::to_string(scans) + " scans, more than ~max_wifi_map_scans (" +
         std::to_string(max_scans) + ")";
}
}  // namespace

std::string checkWifiMapSize(const StreamedWifiMap& message, const GridRobot& robot)
{
  return sizeRefusal(message.scans_sent, robot, message.max_scans, "wifi_map", "");
}

std::string checkWifiMapSize(const WifiMapUpdate& message, const GridRobot& robot,
                             std::size_t max_scans)
{
  return sizeRefusal(std::size_t{message.first_scan} + message.scans.size(), robot, max_scans,
                     "wifi_map_updates", "its map would have ");
}

}  // namespace wifi_map_merge::merger
