// An occupancy grid as plain data (the cells of nav_msgs/OccupancyGrid without ROS), and
// map_server's map.yaml + map.pgm files: the package's one grid type and one map writer,
// shared by the simulator, the grid mapper, the offline tools and the merger.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace wifi_map_merge
{
/// Row-major from the origin cell, values -1 (unknown) or 0..100 (occupancy percent).
struct OccupancyGrid
{
  std::string name;
  std::string frame;
  int width = 0;
  int height = 0;
  double resolution = 0.05;                          ///< metres per cell
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< of cell (0, 0), the map's frame
  double origin_yaw = 0.0;
  std::vector<std::int8_t> cells;
  /// Empty string, or what is wrong (sizes, resolution, values).
  std::string check() const;
  std::int8_t at(int col, int row) const
  {
    return cells[static_cast<std::size_t>(row) * width + col];
  }
  /// The centre of cell (col, row) in the map's frame.
  Eigen::Vector2d cellCentre(int col, int row) const;
};

/// map_server's trinary thresholds: cells at or above kOccupiedThresh are written black, at
/// or below kFreeThresh white, unknown and anything between grey.
constexpr double kOccupiedThresh = 0.65;
constexpr double kFreeThresh = 0.196;

/// The map_server trinary grey level of a cell value: 0 occupied, 254 free, 205 unknown.
std::uint8_t mapServerPixel(int value);

/// The trinary image of a grid as map_server draws it, row-major with the top row (largest y)
/// first, one grey level (mapServerPixel) per cell.
std::vector<std::uint8_t> mapServerImage(const OccupancyGrid& grid);

/// `directory`/<stem>.pgm + <stem>.yaml (map_server trinary; `stem` "map" for a dataset's grid,
/// the world's name for the floor plans of maps/); each written to a temporary name and
/// renamed. Throws std::runtime_error naming the map and what is wrong, or the file.
void writeMapServerFiles(const OccupancyGrid& grid, const std::string& directory,
                         const std::string& stem = "map");

/// Reads a map_server map.yaml and the image it names (PGM, binary or plain, 8 or 16 bits;
/// `negate`, the two thresholds; trinary: occupied 100, free 0, unknown -1). Throws
/// std::runtime_error naming the file and the key or value that is wrong.
OccupancyGrid readMapServerFiles(const std::string& yaml_path, const std::string& name = "");

}  // namespace wifi_map_merge
