// PackedWifiMap (packed_wifi_map.h).
#include "wifi_map_merge/merger/packed_wifi_map.h"

namespace wifi_map_merge::merger
{
PackedWifiMap::PackedWifiMap(const GridWifiMap& map, std::size_t stride) : name_(map.name)
{
  append(map.scans, 0, stride);
}

void PackedWifiMap::append(const std::vector<GridScan>& scans, std::size_t from, std::size_t stride)
{
  std::size_t readings = 0;
  for (std::size_t i = from; i < scans.size(); i += stride) readings += scans[i].readings.size();
  access_point_.reserve(access_point_.size() + readings);
  rssi_.reserve(rssi_.size() + readings);
  for (std::size_t i = from; i < scans.size(); i += stride)
  {
    const GridScan& scan = scans[i];
    stamps_.push_back(scan.stamp);
    xs_.push_back(scan.position.x());
    ys_.push_back(scan.position.y());
    for (const WifiReading& reading : scan.readings)
    {
      access_point_.push_back(static_cast<std::uint32_t>(access_points_.insert(reading.bssid)));
      rssi_.push_back(reading.rssi);
    }
    first_reading_.push_back(access_point_.size());
  }
}

bool PackedWifiMap::sameScans(std::size_t first, const std::vector<GridScan>& scans,
                              std::size_t from, std::size_t count) const
{
  const std::vector<std::string>& names = access_points_.names();
  for (std::size_t k = 0; k < count; ++k)
  {
    const std::size_t i = first + k;
    const GridScan& scan = scans[from + k];
    const std::size_t begin = first_reading_[i];
    if (stamps_[i] != scan.stamp || xs_[i] != scan.position.x() || ys_[i] != scan.position.y() ||
        first_reading_[i + 1] - begin != scan.readings.size())
      return false;
    for (std::size_t j = 0; j < scan.readings.size(); ++j)
      if (rssi_[begin + j] != scan.readings[j].rssi ||
          names[access_point_[begin + j]] != scan.readings[j].bssid)
        return false;
  }
  return true;
}

void PackedWifiMap::keepEveryOtherScan()
{
  std::size_t kept = 0;
  std::size_t reading = 0;
  for (std::size_t i = 0; i < size(); i += 2, ++kept)
  {
    // Scan i moves to kept <= i: its entries are read before any is overwritten.
    const std::size_t begin = first_reading_[i];
    const std::size_t end = first_reading_[i + 1];
    stamps_[kept] = stamps_[i];
    xs_[kept] = xs_[i];
    ys_[kept] = ys_[i];
    first_reading_[kept] = reading;
    for (std::size_t r = begin; r < end; ++r, ++reading)
    {
      access_point_[reading] = access_point_[r];
      rssi_[reading] = rssi_[r];
    }
  }
  stamps_.resize(kept);
  xs_.resize(kept);
  ys_.resize(kept);
  first_reading_.resize(kept + 1);
  first_reading_[kept] = reading;
  access_point_.resize(reading);
  rssi_.resize(reading);
}

GridWifiMap PackedWifiMap::unpack() const
{
  const std::vector<std::string>& names = access_points_.names();
  GridWifiMap map;
  map.name = name_;
  map.scans.resize(size());
  for (std::size_t i = 0; i < size(); ++i)
  {
    GridScan& scan = map.scans[i];
    scan.stamp = stamps_[i];
    scan.position = {xs_[i], ys_[i]};
    scan.readings.reserve(first_reading_[i + 1] - first_reading_[i]);
    for (std::size_t r = first_reading_[i]; r < first_reading_[i + 1]; ++r)
      scan.readings.push_back({names[access_point_[r]], rssi_[r]});
  }
  return map;
}

}  // namespace wifi_map_merge::merger
