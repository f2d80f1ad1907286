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

GridPoseEstimator::WifiMapSample GridPoseEstimator::sample(const GridWifiMap& whole) const
{
  const std::size_t stride = alignmentStride(whole.scans.size(), options_.max_scans);
  return {PackedWifiMap(whole, stride), stride, whole.scans.size()};
}

GridPoseEstimator::WifiMapSample GridPoseEstimator::sample(const PackedWifiMap& whole) const
{
  const std::size_t stride = alignmentStride(whole.size(), options_.max_scans);
  return {PackedWifiMap(whole, stride), stride, whole.size()};
}

void GridPoseEstimator::setWifiMap(WifiMapSample sample, const std::string& root)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string name = sample.map.name();
    wifi_maps_[name] = {std::make_shared<PackedWifiMap>(std::move(sample.map)), sample.stride,
                        sample.scans};
    root_ = root;
    pending_ = true;
  }
  wake_.notify_all();
}

void GridPoseEstimator::setWifiMap(const GridWifiMap& whole, const std::string& root)
{
  setWifiMap(sample(whole), root);
}

void GridPoseEstimator::appendWifiScans(const std::string& name, const std::vector<GridScan>& scans,
                                        const std::string& root)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = wifi_maps_.find(name);
    if (found == wifi_maps_.end()) return;  // its whole map comes first
    HeldMap& held = found->second;
    if (held.sample.use_count() > 1)  // a run reads it
      held.sample = std::make_shared<PackedWifiMap>(*held.sample);
    // Kept: the whole's scans at multiples of the stride; every other one of them are those at
    // multiples of twice the stride.
    const std::size_t first = (held.stride - held.scans % held.stride) % held.stride;
    held.sample->append(scans, first, held.stride);
    held.scans += scans.size();
    while (options_.max_scans > 0 && held.sample->size() > options_.max_scans)
    {
      held.sample->keepEveryOtherScan();
      held.stride *= 2;
    }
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

std::size_t GridPoseEstimator::heldScans(const std::string& name) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = wifi_maps_.find(name);
  return found == wifi_maps_.end() ? 0 : found->second.sample->size();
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
    std::vector<std::shared_ptr<const PackedWifiMap>> held;  // alive until unpacked
    for (const auto& [name, map] : wifi_maps_) held.push_back(map.sample);
    const std::map<std::string, OccupancyGrid> grids = grids_;
    GridEstimate estimate;
    estimate.root = root_;
    lock.unlock();  // inputs arriving meanwhile make the next run
    std::vector<GridWifiMap> unpacked;
    for (const auto& sample : held) unpacked.push_back(sample->unpack());
    held.clear();
    std::vector<const GridWifiMap*> maps;
    for (const GridWifiMap& map : unpacked) maps.push_back(&map);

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
