// A grid robot's WiFi map in a twelfth of the memory of a GridWifiMap: what the live merger
// receives a map into, keeps once trained and trains from (GridModel::train takes it as is).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "wifi_map_merge/core/features.h"
#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
/// A GridWifiMap with each reading an access point number and its RSSI: about 12 bytes a
/// reading where a WifiReading takes some 70 (its 17-character BSSID does not fit a string's
/// inline buffer, so every reading holds a heap block). A map of 100,000 scans is ~80 MB
/// instead of ~500. Every value is kept exactly, so unpack() gives the map back as it was.
class PackedWifiMap
{
 public:
  PackedWifiMap() = default;
  explicit PackedWifiMap(std::string name) : name_(std::move(name)) {}
  /// Every `stride`-th scan of `map`, from its first.
  explicit PackedWifiMap(const GridWifiMap& map, std::size_t stride = 1);
  /// Every `stride`-th scan of `map`, from its first.
  PackedWifiMap(const PackedWifiMap& map, std::size_t stride);
  PackedWifiMap(const PackedWifiMap&) = default;
  PackedWifiMap(PackedWifiMap&&) = default;
  PackedWifiMap& operator=(const PackedWifiMap&) = default;
  PackedWifiMap& operator=(PackedWifiMap&&) = default;

  const std::string& name() const { return name_; }
  std::size_t size() const { return stamps_.size(); }  ///< scans
  bool empty() const { return stamps_.empty(); }
  /// Appends scans[from], scans[from + stride], ...
  void append(const std::vector<GridScan>& scans, std::size_t from = 0, std::size_t stride = 1);
  void append(const GridScan& scan);
  /// Appends `other`'s scans, its access points renumbered into this map's.
  void append(const PackedWifiMap& other);
  /// Starts scan size() (a reader that builds the map row by row needs no GridScan);
  /// appendReading() adds its readings.
  void beginScan(double stamp, const Eigen::Vector2d& position);
  /// A reading of the last scan begun; `access_point` is a column of accessPoints().
  void appendReading(std::uint32_t access_point, double rssi);
  /// The column of `bssid` in accessPoints(), added when new.
  std::uint32_t insertAccessPoint(const std::string& bssid)
  {
    return static_cast<std::uint32_t>(access_points_.insert(bssid));
  }
  /// Gives back what its arrays hold beyond their size (read scan by scan, they grew by
  /// doubling: up to twice the map).
  void shrinkToFit();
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
  /// Whether scans [first, first + count) equal `other`'s [from, from + count) (both hold them;
  /// their access point numbers may differ, the BSSIDs are compared).
  bool sameScans(std::size_t first, const PackedWifiMap& other, std::size_t from,
                 std::size_t count) const;
  GridWifiMap unpack() const;
  /// Scans [from, size()) as the engine's scans.
  std::vector<GridScan> unpackScans(std::size_t from) const;

  // Scan i's parts, for a reader that needs no GridScan (GridModel::train).
  double stamp(std::size_t i) const { return stamps_[i]; }
  Eigen::Vector2d position(std::size_t i) const { return {xs_[i], ys_[i]}; }
  std::size_t firstReading(std::size_t i) const { return first_reading_[i]; }
  std::size_t endReading(std::size_t i) const { return first_reading_[i + 1]; }
  /// Of each reading (scan i's are [firstReading(i), endReading(i))): its column in
  /// accessPoints(), and its RSSI in dBm.
  const std::vector<std::uint32_t>& readingAccessPoints() const { return access_point_; }
  const std::vector<double>& readingRssi() const { return rssi_; }
  const AccessPointIndex& accessPoints() const { return access_points_; }

 private:
  std::string name_;
  AccessPointIndex access_points_;
  std::vector<double> stamps_;
  std::vector<double> xs_, ys_;
  std::vector<std::size_t> first_reading_{0};  ///< of each scan, and one past the last
  std::vector<std::uint32_t> access_point_;    ///< of each reading: access_points_' column
  std::vector<double> rssi_;
};

}  // namespace wifi_map_merge
