// Plain data of the merging engine: WiFi scans of grid robots, appearance-graph
// vertices of camera robots, and the result of a merge. No ROS, no OpenCV here.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace wifi_map_merge
{
/// The model value of an access point that a scan did not hear (Erinc et al., Sec. III).
constexpr double kUnheardRssi = -100.0;
/// Accepted range of a heard reading, in dBm.
constexpr double kMinRssi = -120.0;
constexpr double kMaxRssi = 0.0;

struct WifiReading
{
  std::string bssid;           ///< six lower-case hex pairs joined by ':' (or a dataset's AP name)
  double rssi = kUnheardRssi;  ///< dBm
};

/// One WiFi scan of a grid robot, at the SLAM position it was taken from.
struct GridScan
{
  double stamp = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< metres, the grid map's frame
  std::vector<WifiReading> readings;
};

/// The WiFi log of one occupancy-grid robot.
struct GridWifiMap
{
  std::string name;
  std::vector<GridScan> scans;
};

using VertexId = std::uint64_t;

/// One image of an appearance graph with the WiFi scan taken nearest to it in time.
struct AppearanceVertex
{
  VertexId id = 0;
  double stamp = 0.0;
  std::vector<WifiReading> readings;
};

/// Undirected; weight = image similarity (number of shared features), > 0.
struct AppearanceEdge
{
  VertexId source = 0;
  VertexId target = 0;
  double weight = 0.0;
};

struct AppearanceMap
{
  std::string name;
  std::vector<AppearanceVertex> vertices;
  std::vector<AppearanceEdge> edges;
};

/// Everything a merge reads: one or more grid maps, one or more appearance maps.
struct Dataset
{
  std::vector<GridWifiMap> grid_maps;
  std::vector<AppearanceMap> appearance_maps;
};

/// Where one appearance vertex was placed; an empty grid_map is the null label.
struct VertexPlacement
{
  std::string appearance_map;
  VertexId id = 0;
  std::string grid_map;                                ///< empty: the vertex lies in no grid map
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< the grid map's frame
  double overlap_confidence = 0.0;                     ///< in [0, 1]: belief in the map decision
  double position_sigma = 0.0;                         ///< metres: spread of the placement estimate
  bool placed() const { return !grid_map.empty(); }
};

}  // namespace wifi_map_merge
