// A wifi_map_merge/WifiMap read straight into a packed map while roscpp deserializes it.
// The merger subscribes to `<ns>/wifi_map` with this type (the same datatype, MD5 and
// definition, so publishers see a WifiMap subscriber): a grid robot's map of 100,000 scans
// otherwise exists twice, as the message (about 120 bytes a reading, two strings each) and as
// the engine's copy (70 as a GridWifiMap, 12 packed, and the model trains from it packed), and
// a map larger than ~max_wifi_map_scans is refused before any scan of it is allocated.
#pragma once

#include <ros/message_traits.h>
#include <ros/serialization.h>
#include <std_msgs/Header.h>

#include <boost/shared_ptr.hpp>
#include <cstddef>
#include <string>
#include <vector>

#include "wifi_map_merge/WifiMap.h"
#include "wifi_map_merge/core/packed_wifi_map.h"

namespace wifi_map_merge::merger
{
struct StreamedWifiMap
{
  // Set by the subscription's factory before a message is read into it.
  std::string name;           ///< the grid map's name, for map.name and the problems
  std::size_t max_scans = 0;  ///< more scans: refused, none read
  // Read from the message.
  std_msgs::Header header;
  std::string map_name;               ///< as the publisher named it
  std::size_t scans_sent = 0;         ///< the message's scans, good or bad
  bool refused = false;               ///< scans_sent > max_scans: `map` holds no scan
  PackedWifiMap map;                  ///< the good scans and readings
  std::vector<std::string> problems;  ///< every entry dropped: map, scan, access point, why

  using Ptr = boost::shared_ptr<StreamedWifiMap>;
};

/// Reads a serialized WifiMap into `out` (its name and max_scans already set). Throws
/// ros::serialization::StreamOverrunException when the buffer is shorter than it says.
void readStreamedWifiMap(ros::serialization::IStream& stream, StreamedWifiMap& out);
}  // namespace wifi_map_merge::merger

namespace ros::message_traits
{
template <>
struct MD5Sum<wifi_map_merge::merger::StreamedWifiMap>
{
  static const char* value() { return MD5Sum<wifi_map_merge::WifiMap>::value(); }
  static const char* value(const wifi_map_merge::merger::StreamedWifiMap&) { return value(); }
};
template <>
struct DataType<wifi_map_merge::merger::StreamedWifiMap>
{
  static const char* value() { return DataType<wifi_map_merge::WifiMap>::value(); }
  static const char* value(const wifi_map_merge::merger::StreamedWifiMap&) { return value(); }
};
template <>
struct Definition<wifi_map_merge::merger::StreamedWifiMap>
{
  static const char* value() { return Definition<wifi_map_merge::WifiMap>::value(); }
  static const char* value(const wifi_map_merge::merger::StreamedWifiMap&) { return value(); }
};
}  // namespace ros::message_traits

namespace ros::serialization
{
/// Only read: the merger never publishes one.
template <>
struct Serializer<wifi_map_merge::merger::StreamedWifiMap>
{
  inline static void read(IStream& stream, wifi_map_merge::merger::StreamedWifiMap& out)
  {
    wifi_map_merge::merger::readStreamedWifiMap(stream, out);
  }
};
}  // namespace ros::serialization
