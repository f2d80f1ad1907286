// GridModel's signal indexes of a grid map's scans, from a GridWifiMap or a PackedWifiMap: row
// for row the same model either way.
#include <stdexcept>
#include <string>
#include <vector>

#include "wifi_map_merge/core/grid_model.h"
#include "wifi_map_merge/core/packed_wifi_map.h"
#include "wifi_map_merge/core/parallel.h"

namespace wifi_map_merge
{
namespace
{
/// Both indexes of `scans` rows, row s being row_of(s, representation). Sparse only: a dense
/// matrix is 3 GB at 100x the paper's size (100k scans, 7.5k access points, a few dozen heard
/// by each scan).
template <typename RowOf>
void buildIndexes(int columns, const FeatureOptions& features, std::size_t scans, RowOf row_of,
                  SignalIndex& feature_index, SignalIndex& rssi_index)
{
  FeatureOptions dbm;
  dbm.representation = Representation::kDbm;
  feature_index = SignalIndex(columns, unheardFeatureValue(features));
  rssi_index = SignalIndex(columns, static_cast<float>(kUnheardRssi));
  // The two indexes are independent: one each core.
  parallelFor(2,
              [&](std::size_t which)
              {
                SignalIndex& index = which == 0 ? feature_index : rssi_index;
                const FeatureOptions& representation = which == 0 ? features : dbm;
                for (std::size_t s = 0; s < scans; ++s) index.addRow(row_of(s, representation));
              });
}
}  // namespace

std::shared_ptr<const GridModel> GridModel::train(const PackedWifiMap& map,
                                                  const EngineOptions& options,
                                                  const ProgressSink* progress)
{
  if (map.empty()) throw std::invalid_argument("grid map '" + map.name() + "' has no scans");
  return train(
      map.name(), options, progress, [&](GridModel& model) { model.indexScans(map); },
      [&](GridModel& model) { model.trainOverlapClassifier(map.unpackScans(0)); }, [] {});
}

void GridModel::indexScans(const GridWifiMap& map)
{
  // Each reading's column looked up once for both indexes (the columns are numbered in
  // reading order, as indexAccessPoints numbers them).
  access_points_ = AccessPointIndex();
  std::vector<std::vector<int>> columns_of(map.scans.size());
  for (std::size_t s = 0; s < map.scans.size(); ++s)
  {
    columns_of[s].reserve(map.scans[s].readings.size());
    for (const WifiReading& reading : map.scans[s].readings)
      columns_of[s].push_back(access_points_.insert(reading.bssid));
  }
  buildIndexes(
      static_cast<int>(access_points_.size()), options_.features, map.scans.size(),
      [&](std::size_t s, const FeatureOptions& representation)
      { return sparseFeatureRow(map.scans[s].readings, columns_of[s], representation); },
      feature_index_, rssi_index_);
  findLoudest();
  for (const GridScan& scan : map.scans) positions_.push_back(scan.position);
}

void GridModel::indexScans(const PackedWifiMap& map)
{
  // The map's access point numbers are those of the order it was packed in (a sample's
  // skip some): renumbered in reading order, as the GridWifiMap's are, so both give one model.
  access_points_ = AccessPointIndex();
  const std::vector<std::string>& names = map.accessPoints().names();
  const std::vector<std::uint32_t>& heard = map.readingAccessPoints();
  std::vector<int> column_of(names.size(), -1);
  std::vector<int> columns(heard.size());
  for (std::size_t r = 0; r < heard.size(); ++r)
  {
    int& column = column_of[heard[r]];
    if (column < 0) column = access_points_.insert(names[heard[r]]);
    columns[r] = column;
  }
  const double* rssi = map.readingRssi().data();
  buildIndexes(
      static_cast<int>(access_points_.size()), options_.features, map.size(),
      [&](std::size_t s, const FeatureOptions& representation)
      {
        const std::size_t first = map.firstReading(s);
        return sparseFeatureRow(rssi + first, columns.data() + first, map.endReading(s) - first,
                                representation);
      },
      feature_index_, rssi_index_);
  findLoudest();
  positions_.reserve(map.size());
  for (std::size_t s = 0; s < map.size(); ++s) positions_.push_back(map.position(s));
}

}  // namespace wifi_map_merge
