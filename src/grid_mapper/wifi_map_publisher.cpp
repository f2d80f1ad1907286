#include "wifi_map_merge/grid_mapper/wifi_map_publisher.h"

#include "wifi_map_merge/grid_mapper/wifi_msgs.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
std::optional<std::size_t> appendedAfter(const WifiMap& published, const WifiMap& map)
{
  if (map.scans.size() <= published.scans.size()) return std::nullopt;
  for (std::size_t i = 0; i < published.scans.size(); ++i)
  {
    const LocatedWifiScan& a = published.scans[i];
    const LocatedWifiScan& b = map.scans[i];
    if (a.stamp != b.stamp || a.x != b.x || a.y != b.y) return std::nullopt;
  }
  return published.scans.size();
}

WifiMapUpdate toWifiMapUpdateMsg(const WifiMap& map, std::size_t first)
{
  WifiMapUpdate update;
  update.header = map.header;
  update.map_name = map.map_name;
  update.first_scan = static_cast<std::uint32_t>(first);
  update.scans.assign(map.scans.begin() + static_cast<long>(first), map.scans.end());
  update.cluster_centroids = map.cluster_centroids;
  return update;
}

WifiMapPublisher::WifiMapPublisher(ros::NodeHandle& nh, double full_period)
    : whole_pub_(nh.advertise<WifiMap>("wifi_map", 1, true)),
      update_pub_(nh.advertise<WifiMapUpdate>("wifi_map_updates", 16)),
      full_period_(full_period)
{
}

WifiMapPublisher::Sent WifiMapPublisher::publish(WifiMap&& map)
{
  const ros::Time now = map.header.stamp;
  const bool whole_due =
      full_period_ <= 0.0 || !published_ || (now - last_whole_).toSec() >= full_period_;
  if (published_ && sameWifiMapContent(map, *published_))
  {
    // Unchanged since updates: the latched whole map catches up, for subscribers to come.
    if (whole_due && !whole_current_)
    {
      published_->header.stamp = now;
      whole_pub_.publish(*published_);
      last_whole_ = now;
      whole_current_ = true;
      return Sent::kWhole;
    }
    return Sent::kNothing;
  }
  const std::optional<std::size_t> first =
      whole_due ? std::nullopt : appendedAfter(*published_, map);
  if (first)
  {
    update_pub_.publish(toWifiMapUpdateMsg(map, *first));
    published_ = std::move(map);
    whole_current_ = false;
    return Sent::kUpdate;
  }
  whole_pub_.publish(map);
  last_whole_ = now;
  published_ = std::move(map);
  whole_current_ = true;
  return Sent::kWhole;
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
