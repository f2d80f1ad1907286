#include "wifi_map_merge/grid_mapper/wifi_msgs.h"

#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

namespace wifi_map_merge
{
namespace grid_mapper
{
std::vector<AccessPointReading> toReadings(const WifiScan& scan)
{
  std::vector<AccessPointReading> readings;
  readings.reserve(scan.access_points.size());
  for (const auto& ap : scan.access_points)
    readings.push_back({ap.bssid, ap.ssid, ap.frequency, static_cast<double>(ap.rssi)});
  return readings;
}

std::vector<WifiAccessPoint> toAccessPointMsgs(const std::vector<AccessPointReading>& readings)
{
  std::vector<WifiAccessPoint> msgs;
  msgs.reserve(readings.size());
  for (const AccessPointReading& reading : readings)
  {
    WifiAccessPoint msg;
    msg.bssid = reading.bssid;
    msg.ssid = reading.ssid;
    msg.frequency = reading.frequency;
    msg.rssi = static_cast<float>(reading.rssi);
    msgs.push_back(std::move(msg));
  }
  return msgs;
}

WifiMap toWifiMapMsg(const WifiSnapshot& snapshot, const std::vector<WifiScanRecord>& scans,
                     const std::string& frame_id, const ros::Time& stamp)
{
  WifiMap msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = stamp;
  msg.map_name = snapshot.map.name;
  for (std::size_t i = 0; i < snapshot.map.scans.size(); ++i)
  {
    const GridScan& placed = snapshot.map.scans[i];
    const WifiScanRecord& record = scans.at(snapshot.scan_index[i]);
    LocatedWifiScan located;
    located.stamp.fromSec(placed.stamp);
    located.x = placed.position.x();
    located.y = placed.position.y();
    located.cluster = static_cast<std::uint32_t>(snapshot.cluster_of[i]);
    located.access_points = toAccessPointMsgs(record.access_points);
    msg.scans.push_back(std::move(located));
  }
  for (const auto& cluster : snapshot.clusters)
  {
    geometry_msgs::Point centroid;
    centroid.x = cluster.centroid.x();
    centroid.y = cluster.centroid.y();
    msg.cluster_centroids.push_back(centroid);
  }
  return msg;
}

WifiMap toWifiMapMsg(const WifiSnapshot& snapshot, const WifiLog& log, const std::string& frame_id,
                     const ros::Time& stamp)
{
  return toWifiMapMsg(snapshot, log.scans(), frame_id, stamp);
}

bool sameWifiMapContent(const WifiMap& a, const WifiMap& b)
{
  if (a.scans.size() != b.scans.size() || a.cluster_centroids != b.cluster_centroids) return false;
  for (std::size_t i = 0; i < a.scans.size(); ++i)
    if (a.scans[i].stamp != b.scans[i].stamp || a.scans[i].x != b.scans[i].x ||
        a.scans[i].y != b.scans[i].y || a.scans[i].cluster != b.scans[i].cluster)
      return false;
  return true;
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
