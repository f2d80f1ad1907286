// PackedWifiMap (packed_wifi_map.h).
#include "wifi_map_merge/core/packed_wifi_map.h"

namespace wifi_map_merge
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
  for (std::size_t i = from; i < scans.size(); i += stride) append(scans[i]);
}

void PackedWifiMap::append(const GridScan& scan)
{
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

void PackedWifiMap::append(const PackedWifiMap& other)
{
  std::vector<std::uint32_t> column_of;
  column_of.reserve(other.access_points_.size());
  for (const std::string& bssid : other.access_points_.names())
    column_of.push_back(insertAccessPoint(bssid));
  stamps_.insert(stamps_.end(), other.stamps_.begin(), other.stamps_.end());
  xs_.insert(xs_.end(), other.xs_.begin(), other.xs_.end());
  ys_.insert(ys_.end(), other.ys_.begin(), other.ys_.end());
  const std::size_t base = access_point_.size();
  for (std::size_t i = 1; i < other.first_reading_.size(); ++i)
    first_reading_.push_back(base + other.first_reading_[i]);
  access_point_.reserve(base + other.access_point_.size());
  for (const std::uint32_t column : other.access_point_) access_point_.push_back(column_of[column]);
  rssi_.insert(rssi_.end(), other.rssi_.begin(), other.rssi_.end());
}

void PackedWifiMap::beginScan(double stamp, const Eigen::Vector2d& position)
{
  stamps_.push_back(stamp);
  xs_.push_back(position.x());
  ys_.push_back(position.y());
  first_reading_.push_back(access_point_.size());
}

void PackedWifiMap::appendReading(std::uint32_t access_point, double rssi)
{
  access_point_.push_back(access_point);
  rssi_.push_back(rssi);
  first_reading_.back() = access_point_.size();
}

PackedWifiMap::PackedWifiMap(const PackedWifiMap& map, std::size_t stride) : name_(map.name_)
{
  const std::vector<std::string>& names = map.access_points_.names();
  for (std::size_t i = 0; i < map.size(); i += stride)
  {
    stamps_.push_back(map.stamps_[i]);
    xs_.push_back(map.xs_[i]);
    ys_.push_back(map.ys_[i]);
    for (std::size_t r = map.first_reading_[i]; r < map.first_reading_[i + 1]; ++r)
    {
      // Renumbered in the order they are heard here, as append() numbers a GridWifiMap's.
      access_point_.push_back(
          static_cast<std::uint32_t>(access_points_.insert(names[map.access_point_[r]])));
      rssi_.push_back(map.rssi_[r]);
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

bool PackedWifiMap::sameScans(std::size_t first, const PackedWifiMap& other, std::size_t from,
                              std::size_t count) const
{
  const std::vector<std::string>& names = access_points_.names();
  const std::vector<std::string>& other_names = other.access_points_.names();
  for (std::size_t k = 0; k < count; ++k)
  {
    const std::size_t i = first + k;
    const std::size_t o = from + k;
    const std::size_t begin = first_reading_[i];
    const std::size_t other_begin = other.first_reading_[o];
    const std::size_t readings = first_reading_[i + 1] - begin;
    if (stamps_[i] != other.stamps_[o] || xs_[i] != other.xs_[o] || ys_[i] != other.ys_[o] ||
        other.first_reading_[o + 1] - other_begin != readings)
      return false;
    for (std::size_t j = 0; j < readings; ++j)
      if (rssi_[begin + j] != other.rssi_[other_begin + j] ||
          names[access_point_[begin + j]] != other_names[other.access_point_[other_begin + j]])
        return false;
  }
  return true;
}

void PackedWifiMap::shrinkToFit()
{
  stamps_.shrink_to_fit();
  xs_.shrink_to_fit();
  ys_.shrink_to_fit();
  first_reading_.shrink_to_fit();
  access_point_.shrink_to_fit();
  rssi_.shrink_to_fit();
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
  GridWifiMap map;
  map.name = name_;
  map.scans = unpackScans(0);
  return map;
}

std::vector<GridScan> PackedWifiMap::unpackScans(std::size_t from) const
{
  const std::vector<std::string>& names = access_points_.names();
  std::vector<GridScan> scans(size() > from ? size() - from : 0);
  for (std::size_t k = 0; k < scans.size(); ++k)
  {
    const std::size_t i = from + k;
    GridScan& scan = scans[k];
    scan.stamp = stamps_[i];
    scan.position = {xs_[i], ys_[i]};
    scan.readings.reserve(first_reading_[i + 1] - first_reading_[i]);
    for (std::size_t r = first_reading_[i]; r < first_reading_[i + 1]; ++r)
      scan.readings.push_back({names[access_point_[r]], rssi_[r]});
  }
  return scans;
}

}  // namespace wifi_map_merge
