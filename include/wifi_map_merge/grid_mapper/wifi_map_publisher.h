// The WiFi map as grid_mapper and wifi_logger publish it: the whole map latched on `wifi_map`,
// and between two whole maps only the scans appended since on `wifi_map_updates`
// (WifiMapUpdate), as m-explore's map_merge takes `map` and `map_updates`. A building's map is
// 100,000 scans: sending it whole for every new scan costs the publisher, the network and every
// merger seconds each time.
#pragma once

#include <ros/node_handle.h>
#include <ros/publisher.h>

#include <cstddef>
#include <optional>

#include "wifi_map_merge/WifiMap.h"
#include "wifi_map_merge/WifiMapUpdate.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
/// How many scans `map` has before its new ones when it only appends scans to `published`
/// (the same stamps and positions, in order; the clusters may differ), else nothing.
std::optional<std::size_t> appendedAfter(const WifiMap& published, const WifiMap& map);
/// `map`'s scans from `first` on, as an update of the map that has `first` scans.
WifiMapUpdate toWifiMapUpdateMsg(const WifiMap& map, std::size_t first);

class WifiMapPublisher
{
 public:
  enum class Sent
  {
    kNothing,
    kWhole,
    kUpdate
  };
  /// Advertises `wifi_map` (latched) and `wifi_map_updates` on `nh`. The whole map goes out
  /// when a scan moved (a SLAM correction), and `full_period` s after the last whole one when
  /// updates followed it, changed or not (a subscriber that joined late or missed an update
  /// catches up then); 0: always whole, no updates.
  WifiMapPublisher(ros::NodeHandle& nh, double full_period);
  /// Publishes what changed in `map` since the last call: nothing, its new scans, or all of it.
  Sent publish(WifiMap&& map);

 private:
  ros::Publisher whole_pub_;
  ros::Publisher update_pub_;
  double full_period_;
  std::optional<WifiMap> published_;  ///< the content subscribers have, whole or by updates
  ros::Time last_whole_;
  bool whole_current_ = false;  ///< the latched whole map is published_ (no update since)
};

}  // namespace grid_mapper
}  // namespace wifi_map_merge
