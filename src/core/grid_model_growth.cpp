// GridModel::extend: a grown map's model without training it again (grid_model.h).
#include <chrono>
#include <limits>

#include "wifi_map_merge/core/grid_model.h"

namespace wifi_map_merge
{
void GridModel::addScanRows(const GridScan& scan, const std::vector<int>& columns)
{
  FeatureOptions dbm;
  dbm.representation = Representation::kDbm;
  feature_index_.addRow(sparseFeatureRow(scan.readings, columns, options_.features));
  rssi_index_.addRow(sparseFeatureRow(scan.readings, columns, dbm));
}

std::shared_ptr<const GridModel> GridModel::extend(const std::shared_ptr<const GridModel>& base,
                                                   const std::vector<GridScan>& scans)
{
  if (!base || scans.empty() || base->usesClassifier()) return nullptr;
  const auto start = std::chrono::steady_clock::now();
  // A copy (sharing the indexes' rows and postings): the base stays in use, a merger holds it.
  std::shared_ptr<GridModel> model(new GridModel(*base));
  auto growth = std::make_shared<GridModelGrowth>();
  growth->base = base;
  growth->base_scans = base->scans();
  growth->base_columns = static_cast<int>(base->access_points_.size());
  std::vector<std::vector<int>> columns_of(scans.size());
  for (std::size_t s = 0; s < scans.size(); ++s)
    for (const WifiReading& reading : scans[s].readings)
      columns_of[s].push_back(model->access_points_.insert(reading.bssid));
  const int columns = static_cast<int>(model->access_points_.size());
  model->feature_index_.addColumns(columns - growth->base_columns);
  model->rssi_index_.addColumns(columns - growth->base_columns);
  growth->added = SignalIndex(columns, model->feature_index_.unheard());
  for (std::size_t s = 0; s < scans.size(); ++s)
  {
    // Row for row as train() would index the whole map, so the indexes equal a full train's.
    model->addScanRows(scans[s], columns_of[s]);
    growth->added.addRow(model->feature_index_.queryOfRow(model->feature_index_.rows() - 1));
    model->positions_.push_back(scans[s].position);
  }
  model->findLoudest();
  growth->louder_than.assign(static_cast<std::size_t>(growth->base_columns),
                             std::numeric_limits<float>::infinity());
  for (int c = 0; c < growth->base_columns; ++c)
    if (model->loudest_[c] != base->loudest_[c])
      growth->louder_than[static_cast<std::size_t>(c)] = base->loudest_[c];
  model->growth_ = std::move(growth);
  model->training_times_ = TrainingTimes();
  model->training_times_.features =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return model;
}

}  // namespace wifi_map_merge
