// A grid robot's WiFi map as the live merger keeps it once trained: what it must compare the
// next version against and build a full retraining from, in a twelfth of the memory.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wifi_map_merge/core/features.h"
#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge::merger
{
/// A GridWifiMap with each reading an access point number and its RSSI: about 12 bytes a
/// reading where a WifiReading takes some 70 (its 17-character BSSID does not fit a string's
/// inline buffer, so every reading holds a heap block). A map of 100,000 scans is ~80 MB
/// instead of ~500. Every value is kept exactly, so unpack() gives the map back as it was.
class PackedWifiMap
{
 public:
  PackedWifiMap() = default;
  /// Every `stride`-th scan of `map`, from its first.
  explicit PackedWifiMap(const GridWifiMap& map, std::size_t stride = 1);

  const std::string& name() const { return name_; }
  std::size_t size() const { return stamps_.size(); }  ///< scans
  /// Appends scans[from], scans[from + stride], ...
  void append(const std::vector<GridScan>& scans, std::size_t from = 0, std::size_t stride = 1);
  /// Keeps its scans 0, 2, 4, ... (a sample that outgrew its cap, at twice the stride).
  void keepEveryOtherScan();
  /// Whether scans [first, first + count) equal `scans` [from, from + count) (both hold them).
  bool sameScans(std::size_t first, const std::vector<GridScan>& scans, std::size_t from,
                 std::size_t count) const;
  /// Whether its first `count` scans equal the first `count` of `map`.
  bool sameFirstScans(const GridWifiMap& map, std::size_t count) const
  {
    return sameScans(0, map.scans, 0, count);
  }
  GridWifiMap unpack() const;

 private:
  std::string name_;
  AccessPointIndex access_points_;
  std::vector<double> stamps_;
  std::vector<double> xs_, ys_;
  std::vector<std::size_t> first_reading_{0};  ///< of each scan, and one past the last
  std::vector<std::uint32_t> access_point_;    ///< of each reading: access_points_' column
  std::vector<double> rssi_;
};

}  // namespace wifi_map_merge::merger
