#include "wifi_map_merge/grid_mapper/map_files.h"

#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace wifi_map_merge
{
namespace grid_mapper
{
namespace
{
// map_server's map_saver is a node, not a library, and MRPT saves images without map_server's
// yaml; the trinary PGM is a few lines, written by hand here.
unsigned char pgmValue(std::int8_t occupancy)
{
  constexpr unsigned char kOccupied = 0, kFree = 254, kUnknown = 205;
  if (occupancy < 0) return kUnknown;
  const double p = occupancy / 100.0;
  if (p >= kOccupiedThresh) return kOccupied;
  if (p <= kFreeThresh) return kFree;
  return kUnknown;
}

void commit(const std::filesystem::path& temporary, const std::filesystem::path& target)
{
  std::filesystem::rename(temporary, target);
}
}  // namespace

void writeMapFiles(const nav_msgs::OccupancyGrid& grid, const std::string& directory)
{
  namespace fs = std::filesystem;
  fs::create_directories(directory);
  const fs::path dir(directory);
  const auto width = grid.info.width, height = grid.info.height;
  if (grid.data.size() != static_cast<std::size_t>(width) * height)
    throw std::runtime_error("occupancy grid data does not match its width x height");

  const fs::path pgm_tmp = dir / ".map.pgm.tmp";
  {
    std::ofstream pgm(pgm_tmp, std::ios::binary);
    pgm << "P5\n# wifi_map_merge grid_mapper\n" << width << " " << height << "\n255\n";
    // PGM rows go top to bottom; the grid's rows go from the origin (bottom) upwards.
    for (std::uint32_t row = height; row-- > 0;)
      for (std::uint32_t col = 0; col < width; ++col)
        pgm.put(static_cast<char>(pgmValue(grid.data[row * width + col])));
    if (!pgm) throw std::runtime_error("cannot write " + pgm_tmp.string());
  }
  const fs::path yaml_tmp = dir / ".map.yaml.tmp";
  {
    std::ofstream yaml(yaml_tmp);
    yaml.precision(10);
    yaml << "image: map.pgm\nresolution: " << grid.info.resolution << "\norigin: ["
         << grid.info.origin.position.x << ", " << grid.info.origin.position.y << ", "
         << tf2::getYaw(grid.info.origin.orientation)
         << "]\nnegate: 0\noccupied_thresh: " << kOccupiedThresh << "\nfree_thresh: " << kFreeThresh
         << "\n";
    if (!yaml) throw std::runtime_error("cannot write " + yaml_tmp.string());
  }
  commit(pgm_tmp, dir / "map.pgm");
  commit(yaml_tmp, dir / "map.yaml");
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
