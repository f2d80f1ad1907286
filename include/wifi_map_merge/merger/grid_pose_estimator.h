// The live merger's WiFi alignment of grid maps (core/grid_alignment.h) on a thread of its
// own: the newest WiFi map of each grid robot is handed over without waiting, the thread
// re-aligns every map against the root whenever something changed (the newest input wins
// over a pending one) and reports the result. ROS-free; the optional grid refinement (MRPT's
// ICP, grid_mapper/grid_refinement.h) is injected by the caller.
#pragma once

#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "wifi_map_merge/core/grid_alignment.h"
#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/core/packed_wifi_map.h"

namespace wifi_map_merge::merger
{
/// What the engine's GridRefinement returns (its result type is followed, not restated).
using GridRefinementResult =
    std::invoke_result_t<GridRefinement, const std::string&, const std::string&, const Pose2D&>;
/// Refines `map`'s pose in `parent`'s frame on the two occupancy grids, or returns nothing.
using GridRefiner = std::function<GridRefinementResult(
    const OccupancyGrid& parent, const OccupancyGrid& map, const Pose2D& initial)>;

struct GridEstimate
{
  std::string root;
  std::vector<MapTransform> transforms;        ///< alignGridMaps' rows
  std::map<std::string, Pose2D> in_root;       ///< posesInRoot of them
  std::map<std::string, std::string> reasons;  ///< unaligned map -> why, against the root
  std::string error;                           ///< the alignment threw: what it said
};

class GridPoseEstimator
{
 public:
  using Callback = std::function<void(const GridEstimate&)>;

  /// `refiner` may be empty (no refinement). `on_estimate` runs on the estimator's thread.
  GridPoseEstimator(GridAlignmentOptions options, GridRefiner refiner, Callback on_estimate);
  ~GridPoseEstimator();
  GridPoseEstimator(const GridPoseEstimator&) = delete;
  GridPoseEstimator& operator=(const GridPoseEstimator&) = delete;

  /// What the estimator keeps of a grid robot's whole WiFi map: the scans alignmentSample takes
  /// (at most the options' max_scans, every stride-th), packed (unpacked for each run only),
  /// and how many scans the whole had.
  struct WifiMapSample
  {
    PackedWifiMap map;
    std::size_t stride = 1;
    std::size_t scans = 0;
  };
  /// Copies only the sample: callable from any thread, before the map is handed on.
  WifiMapSample sample(const GridWifiMap& whole) const;
  WifiMapSample sample(const PackedWifiMap& whole) const;

  /// The sample of a grid robot's newest whole WiFi map, the root to align against (empty:
  /// not yet).
  void setWifiMap(WifiMapSample sample, const std::string& root);
  /// The same for a map whose sample is not taken yet (copies the sample).
  void setWifiMap(const GridWifiMap& whole, const std::string& root);
  /// Scans appended to the WiFi map of `name` (ignored until its whole map came); those the
  /// stride falls on join its sample, which is halved when it outgrows max_scans.
  void appendWifiScans(const std::string& name, const std::vector<GridScan>& scans,
                       const std::string& root);
  /// The newest occupancy grid of a grid robot (used by the refinement only).
  void setGrid(const OccupancyGrid& grid);
  /// How many alignments have finished (for tests and the status).
  std::size_t runs() const;
  /// How many scans of grid map `name` are held (its sample; 0: none), for tests.
  std::size_t heldScans(const std::string& name) const;

 private:
  void loop();

  GridAlignmentOptions options_;
  GridRefiner refiner_;
  Callback on_estimate_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  struct HeldMap
  {
    /// Shared with the run in progress, which copies none; appended to in place when no run
    /// holds it, else copied first.
    std::shared_ptr<PackedWifiMap> sample;
    std::size_t stride = 1;
    std::size_t scans = 0;  ///< of the whole map, appended ones included
  };
  std::map<std::string, HeldMap> wifi_maps_;
  std::map<std::string, OccupancyGrid> grids_;
  std::string root_;
  bool pending_ = false;
  bool stop_ = false;
  std::size_t runs_ = 0;
  std::thread thread_;
};

}  // namespace wifi_map_merge::merger
