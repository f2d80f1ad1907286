// A small radio world for the engine's tests: access points with log-distance path loss and
// Gaussian noise in an open plane (no walls), so that the expected answers are known.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
namespace test
{
class SyntheticRadio
{
 public:
  /// Access points on a lattice of `spacing` metres covering [x0, x1] x [y0, y1].
  SyntheticRadio(double x0, double x1, double y0, double y1, double spacing, unsigned seed)
      : random_(seed)
  {
    for (double x = x0; x <= x1 + 1e-9; x += spacing)
      for (double y = y0; y <= y1 + 1e-9; y += spacing) access_points_.emplace_back(x, y);
  }

  /// One scan at `p`: -40 dBm at 1 m, exponent 3, noise sigma 2 dB, detection at -90 dBm;
  /// `card_offset` is added to every reading (a different WiFi card).
  std::vector<WifiReading> scan(const Eigen::Vector2d& p, double card_offset = 0.0)
  {
    std::normal_distribution<double> noise(0.0, 2.0);
    std::vector<WifiReading> readings;
    for (std::size_t i = 0; i < access_points_.size(); ++i)
    {
      const double d = std::max(1.0, (access_points_[i] - p).norm());
      const double rssi = -40.0 - 30.0 * std::log10(d) + noise(random_) + card_offset;
      if (rssi > -90.0) readings.push_back({bssid(i), std::round(rssi)});
    }
    return readings;
  }

  /// A grid map of scans along horizontal lines y = y0, y0 + 1, ... between x0 and x1.
  GridWifiMap gridMap(const std::string& name, double x0, double x1, double y0, double y1,
                      double step = 0.5)
  {
    GridWifiMap map;
    map.name = name;
    double stamp = 0.0;
    for (double y = y0; y <= y1 + 1e-9; y += 1.0)
      for (double x = x0; x <= x1 + 1e-9; x += step)
      {
        GridScan scan;
        scan.stamp = stamp += 0.5;
        scan.position = Eigen::Vector2d(x, y);
        scan.readings = this->scan(scan.position);
        map.scans.push_back(scan);
      }
    return map;
  }

  /// A chain of vertices at the given positions, each joined to the next with weight 100.
  AppearanceMap chain(const std::string& name, const std::vector<Eigen::Vector2d>& positions,
                      double card_offset = 0.0, VertexId first_id = 0)
  {
    AppearanceMap map;
    map.name = name;
    for (std::size_t i = 0; i < positions.size(); ++i)
    {
      AppearanceVertex v;
      v.id = first_id + i;
      v.stamp = static_cast<double>(i);
      v.readings = scan(positions[i], card_offset);
      map.vertices.push_back(v);
      if (i > 0) map.edges.push_back({first_id + i - 1, first_id + i, 100.0});
    }
    return map;
  }

  static std::string bssid(std::size_t i)
  {
    char text[18];
    std::snprintf(text, sizeof(text), "02:00:00:00:%02x:%02x", static_cast<unsigned>(i / 256),
                  static_cast<unsigned>(i % 256));
    return text;
  }

 private:
  std::vector<Eigen::Vector2d> access_points_;
  std::mt19937 random_;
};

/// Points on the segment from a to b, `count` of them, ends included.
inline std::vector<Eigen::Vector2d> segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                            int count)
{
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < count; ++i)
    points.push_back(a + (b - a) * (count == 1 ? 0.0 : double(i) / (count - 1)));
  return points;
}

}  // namespace test
}  // namespace wifi_map_merge
