#include "wifi_map_merge/merger/grid_pose_estimator.h"

namespace wifi_map_merge::merger
{
GridPoseEstimator::GridPoseEstimator(GridAlignmentOptions options, GridRefiner refiner,
                                     Callback on_estimate)
    : options_(std::move(options)),
      refiner_(std::move(refiner)),
      on_estimate_(std::move(on_estimate)),
      thread_([this] { loop(); })
{
}

GridPoseEstimator::~GridPoseEstimator()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void GridPoseEstimator::setWifiMap(GridWifiMap map, const std::string& root)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string name = map.name;
    wifi_maps_[name] = std::make_shared<GridWifiMap>(std::move(map));
    root_ = root;
    pending_ = true;
  }
  wake_.notify_all();
}

void GridPoseEstimator::appendWifiScans(const std::string& name, const std::vector<GridScan>& scans,
                                        const std::string& root)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto map = wifi_maps_.find(name);
    if (map == wifi_maps_.end()) return;  // its whole map comes first
    std::shared_ptr<GridWifiMap>& held = map->second;
    if (held.use_count() > 1) held = std::make_shared<GridWifiMap>(*held);  // a run reads it
    held->scans.insert(held->scans.end(), scans.begin(), scans.end());
    root_ = root;
    pending_ = true;
  }
  wake_.notify_all();
}

void GridPoseEstimator::setGrid(const OccupancyGrid& grid)
{
  std::lock_guard<std::mutex> lock(mutex_);
  grids_[grid.name] = grid;  // no new run: the WiFi maps decide the alignment
}

std::size_t GridPoseEstimator::runs() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return runs_;
}

void GridPoseEstimator::loop()
{
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;)
  {
    wake_.wait(lock, [this] { return stop_ || pending_; });
    if (stop_) return;
    pending_ = false;
    // The root must be among the maps, and there must be something to align with it.
    if (root_.empty() || !wifi_maps_.count(root_) || wifi_maps_.size() < 2) continue;
    std::vector<std::shared_ptr<const GridWifiMap>> held;  // alive until the run ends
    std::vector<const GridWifiMap*> maps;
    for (const auto& [name, map] : wifi_maps_)
    {
      held.push_back(map);
      maps.push_back(map.get());
    }
    const std::map<std::string, OccupancyGrid> grids = grids_;
    GridEstimate estimate;
    estimate.root = root_;
    lock.unlock();  // inputs arriving meanwhile make the next run

    GridRefinement refine;
    if (refiner_)
      refine = [this, &grids](const std::string& parent, const std::string& map,
                              const Pose2D& initial) -> GridRefinementResult
      {
        const auto p = grids.find(parent), m = grids.find(map);
        if (p == grids.end() || m == grids.end()) return GridRefinementResult();
        return refiner_(p->second, m->second, initial);
      };
    try
    {
      std::vector<PairAlignment> pairs;
      estimate.transforms = alignGridMaps(maps, options_, estimate.root, refine, &pairs);
      estimate.in_root = posesInRoot(estimate.transforms, estimate.root);
      for (const PairAlignment& pair : pairs)
      {
        if (pair.aligned || pair.reason.empty()) continue;
        if (pair.parent == estimate.root) estimate.reasons[pair.map] = pair.reason;
        if (pair.map == estimate.root) estimate.reasons[pair.parent] = pair.reason;
      }
    }
    catch (const std::exception& error)
    {
      estimate.transforms.clear();
      estimate.in_root.clear();
      estimate.error = error.what();
    }
    on_estimate_(estimate);

    lock.lock();
    ++runs_;
  }
}

}  // namespace wifi_map_merge::merger
