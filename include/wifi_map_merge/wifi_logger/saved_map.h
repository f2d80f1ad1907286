// A grid robot's saved folder (grid_<name>/ of docs/formats.md: map.yaml + its image and
// wifi.csv) read back as the WiFi map a live robot would publish. ROS-free.
#pragma once

#include <string>
#include <vector>

#include "wifi_map_merge/core/clustering.h"
#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/core/wifi_types.h"
#include "wifi_map_merge/grid_mapper/scan_checks.h"
#include "wifi_map_merge/grid_mapper/wifi_log.h"

namespace wifi_map_merge
{
namespace wifi_logger
{
struct SavedMap
{
  OccupancyGrid grid;
  /// The scans of wifi.csv as the WiFi log keeps them (no SSID or frequency in the file).
  std::vector<grid_mapper::WifiScanRecord> scans;
  grid_mapper::WifiSnapshot snapshot;  ///< every scan placed where wifi.csv puts it, clustered
};

/// The map name of a folder: its name without the "grid_" prefix (grid_a -> a).
std::string mapNameOfFolder(const std::string& directory);

/// Reads `directory`/map.yaml with the core's readMapServerFiles and `directory`/wifi.csv with
/// readGridWifiCsv. Throws std::runtime_error (InputError for wifi.csv) naming the file and
/// the key or line that is wrong.
SavedMap readSavedMap(const std::string& directory, const std::string& name,
                      const ClusteringOptions& clustering);

}  // namespace wifi_logger
}  // namespace wifi_map_merge
