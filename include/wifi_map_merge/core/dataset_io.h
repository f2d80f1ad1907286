// Reading and writing the dataset and result files of docs/formats.md. Bad input raises
// InputError naming the file, the line and the reason; results are written whole or not at all.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "wifi_map_merge/core/packed_wifi_map.h"
#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
class InputError : public std::runtime_error
{
 public:
  InputError(const std::string& file, std::size_t line, const std::string& reason);
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

/// Reads grid_<name>/wifi.csv and appearance_<name>/{vertices,edges}.csv of a dataset directory.
Dataset readDataset(const std::string& directory);
/// The same with the grid maps packed, as merging takes them (a WifiReading's BSSID string is a
/// heap block per reading: making and freeing them was a sixth of a paper-sized merge).
struct PackedDataset
{
  std::vector<PackedWifiMap> grid_maps;
  std::vector<AppearanceMap> appearance_maps;
};
PackedDataset readPackedDataset(const std::string& directory);
/// Only the grid_<name>/wifi.csv logs (a dataset for aligning grid maps needs no appearance map).
std::vector<GridWifiMap> readGridMaps(const std::string& directory);
GridWifiMap readGridWifiCsv(const std::string& path, const std::string& name);
PackedWifiMap readPackedGridWifiCsv(const std::string& path, const std::string& name);
AppearanceMap readAppearanceMap(const std::string& directory, const std::string& name);

/// Writes a dataset in the contract layout (creates the directories).
void writeDataset(const Dataset& dataset, const std::string& directory);
void writeGridWifiCsv(const GridWifiMap& map, const std::string& path);
void writeAppearanceMap(const AppearanceMap& map, const std::string& directory);

/// merged.csv: `id,map,x,y` then extra columns `confidence,sigma`. With several appearance
/// maps, ids are written `<appearance name>/<id>`. Written to a temporary file and renamed.
void writeMergedCsv(const std::vector<VertexPlacement>& placements, const std::string& path,
                    bool qualify_ids);
std::vector<VertexPlacement> readMergedCsv(const std::string& path);

/// Ground truth of a generated or converted dataset, truth/appearance_<name>.csv:
/// `id,map,x,y,world_x,world_y` (map empty when the vertex lies in no grid map; x,y in
/// that map's frame). Never read by merging.
struct TruthVertex
{
  std::string appearance_map;
  VertexId id = 0;
  std::string grid_map;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d world = Eigen::Vector2d::Zero();
};
std::vector<TruthVertex> readTruth(const std::string& dataset_directory);
void writeTruth(const std::vector<TruthVertex>& truth, const std::string& dataset_directory);

/// `value` with `decimals` digits after the point, as the contract's files write numbers.
std::string formatNumber(double value, int decimals);

/// Writes `content` to `path` (its parents created) through a temporary file and a rename,
/// so a reader never sees half a file. Throws std::runtime_error naming the file.
void writeAtomically(const std::string& path, const std::string& content);

/// True for `[a-z0-9_]+`.
bool isValidMapName(const std::string& name);

}  // namespace wifi_map_merge
