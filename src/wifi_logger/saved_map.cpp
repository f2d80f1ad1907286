#include "wifi_map_merge/wifi_logger/saved_map.h"

#include <filesystem>
#include <stdexcept>

#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
namespace wifi_logger
{
namespace fs = std::filesystem;

std::string mapNameOfFolder(const std::string& directory)
{
  std::string name = fs::path(directory).lexically_normal().filename().string();
  if (name.empty()) name = fs::path(directory).lexically_normal().parent_path().filename().string();
  const std::string prefix = "grid_";
  if (name.rfind(prefix, 0) == 0) name = name.substr(prefix.size());
  return name;
}

SavedMap readSavedMap(const std::string& directory, const std::string& name,
                      const ClusteringOptions& clustering)
{
  if (!fs::is_directory(directory)) throw std::runtime_error(directory + ": not a folder");
  SavedMap saved;
  saved.grid = readMapServerFiles((fs::path(directory) / "map.yaml").string(), name);
  const GridWifiMap wifi = readGridWifiCsv((fs::path(directory) / "wifi.csv").string(), name);
  grid_mapper::WifiSnapshot& snapshot = saved.snapshot;
  snapshot.map = wifi;
  for (std::size_t i = 0; i < wifi.scans.size(); ++i)
  {
    grid_mapper::WifiScanRecord record;
    record.stamp = wifi.scans[i].stamp;
    for (const WifiReading& reading : wifi.scans[i].readings)
      record.access_points.push_back({reading.bssid, "", 0, reading.rssi});
    saved.scans.push_back(std::move(record));
    snapshot.scan_index.push_back(i);
  }
  grid_mapper::clusterPositions(snapshot, clustering);
  return saved;
}

}  // namespace wifi_logger
}  // namespace wifi_map_merge
