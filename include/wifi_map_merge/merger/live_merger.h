// The engine run live: vertices merge incrementally on a merge thread, grid models train on a
// training thread (only when a grid robot's WiFi map really changed), and every caller returns
// at once. Each merge produces an immutable snapshot handed to a callback. ROS-free.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "wifi_map_merge/core/merger.h"
#include "wifi_map_merge/core/packed_wifi_map.h"

namespace wifi_map_merge::merger
{
using SteadyTime = std::chrono::steady_clock::time_point;

struct LiveMergerOptions
{
  EngineOptions engine;
  /// Seconds: least time between two incremental merges (vertices arriving meanwhile are
  /// merged together); bounds the CPU a fast camera robot can take.
  double min_merge_interval = 0.0;
  /// Seconds without new input after which a full merge from scratch runs (so the published
  /// map converges to the batch answer of `wmm merge`); <= 0: never automatically.
  double idle_full_merge_delay = 1.0;
  /// Seconds: least time between two trainings of one grid map (a growing WiFi map is
  /// republished often; the newest waits and wins).
  double min_train_interval = 0.0;
  /// Grid maps trained at once, each on a thread of its own: a big WiFi map that trains for
  /// a minute holds up neither the merges nor the training of the other maps.
  std::size_t training_threads = 2;
  /// Trains one grid map; empty: GridModel::train (tests inject a slow one).
  std::function<std::shared_ptr<const GridModel>(const GridWifiMap&, const EngineOptions&)> trainer;
  /// Throws std::invalid_argument naming the option.
  void validate() const;
};

/// One appearance map as received: vertices in arrival order, edges source = the new vertex.
struct ReceivedGraph
{
  std::vector<AppearanceVertex> vertices;
  std::vector<AppearanceEdge> edges;
};

struct MergeSnapshot
{
  std::uint64_t revision = 0;
  bool full = false;                   ///< a merge from scratch, as `wmm merge` would do
  std::vector<std::string> grid_maps;  ///< with a trained model
  std::vector<VertexPlacement> placements;
  std::vector<OverlapSummary> summaries;
  std::map<std::string, std::vector<AppearanceEdge>> edges;  ///< appearance map -> its edges
  std::size_t vertices = 0;
  /// Receipt time of the oldest vertex first published by this snapshot (latency); empty
  /// when the snapshot publishes no new vertex.
  std::vector<SteadyTime> receipts;
  StageTimes stage_times;
};

struct LiveMergerStats
{
  std::uint64_t vertices = 0;
  std::uint64_t merges = 0;
  std::uint64_t full_merges = 0;
  std::uint64_t trainings = 0;
  std::uint64_t trainings_skipped = 0;  ///< WiFi maps equal to the one already trained
  /// Grown WiFi maps whose new scans were added to the model (GridModel::extend), not trained.
  std::uint64_t extensions = 0;
  std::uint64_t scans_appended = 0;  ///< scans received by appendGridScans
  /// Scans appended to a version that then failed to train: lost until the next whole map.
  std::uint64_t appends_lost = 0;
  /// Retrained models swapped in with their column evaluated off the merge thread (counted
  /// once the merge that took them in has published).
  std::uint64_t prepared_models = 0;
  std::uint64_t errors = 0;
};

class LiveMerger
{
 public:
  using SnapshotCallback = std::function<void(std::shared_ptr<const MergeSnapshot>)>;
  using ErrorCallback = std::function<void(const std::string&)>;

  /// Starts the two threads. Callbacks run on the merge thread.
  LiveMerger(const LiveMergerOptions& options, SnapshotCallback on_snapshot,
             ErrorCallback on_error);
  ~LiveMerger();
  LiveMerger(const LiveMerger&) = delete;
  LiveMerger& operator=(const LiveMerger&) = delete;

  /// Queues training for a grid map (the newest map of a name wins); returns at once. A map
  /// equal to the one already trained is ignored. One that only appended scans to it, fewer
  /// than kExtendShare of the scans its last full training had, is extended at once (not held
  /// back by min_train_interval) and only the vertices the new scans can change are merged
  /// again; past that share it is trained again in full, in the background as before.
  bool setGridMap(const GridWifiMap& map);
  /// The same, taking the map: its readings are freed once packed (the merger holds and trains
  /// every map packed). All return false when the map was ignored: equal to its newest
  /// version, or a prefix of it (an older whole map that arrived after scans appended to it,
  /// appendGridScans).
  bool setGridMap(GridWifiMap&& map);
  /// The same for a map received packed (StreamedWifiMap): held and trained as it is.
  bool setGridMap(PackedWifiMap&& map);
  /// Appends `scans` to the newest version of grid map `name` (queued, in training or trained)
  /// without copying it, as setGridMap of that version with them appended would: a WiFi map's
  /// update topic (WifiMapUpdate) carries only its new scans. False when no version of `name`
  /// is known (its whole map must come first).
  bool appendGridScans(const std::string& name, std::vector<GridScan>&& scans);
  /// A growing map is trained in full again once it gained this share of its scans since its
  /// last full training: the forest, clusters and calibration of an extended model are those
  /// of the scans it was trained on.
  static constexpr double kExtendShare = 0.1;
  /// Queues vertices of an appearance map; returns at once.
  void addVertices(const std::string& appearance_map, const std::vector<AppearanceVertex>& vertices,
                   const std::vector<AppearanceEdge>& edges,
                   SteadyTime receipt = std::chrono::steady_clock::now());
  /// Queues a merge from scratch.
  void requestFullMerge();
  /// Forgets every appearance map (received and queued vertices); the grid models stay. The
  /// next snapshot, a merge from scratch, places nothing.
  void clearAppearanceMaps();
  /// Waits until every queued input is trained and merged and a full merge ran after it.
  /// False on timeout.
  bool waitForFullMerge(double timeout_seconds);

  /// Options changed while running (validated: throws std::invalid_argument naming the
  /// option): the next merge runs from scratch with them. With `retrain`, every grid map is
  /// trained again first (for options its model keeps, such as the overlap thresholds).
  void setOptions(const LiveMergerOptions& options, bool retrain);
  LiveMergerOptions options() const;

  std::shared_ptr<const MergeSnapshot> latest() const;
  std::map<std::string, ReceivedGraph> graphs() const;
  LiveMergerStats stats() const;

 private:
  struct Pending
  {
    std::string map;
    std::vector<AppearanceVertex> vertices;
    std::vector<AppearanceEdge> edges;
    SteadyTime receipt;
  };

  /// A retrained model to evaluate against a snapshot of the merger, off the merge thread.
  struct PrepareJob
  {
    std::shared_ptr<const GridModel> model;
    /// Shared by the models that reach one merge: one copy of the merger, not one each.
    std::shared_ptr<const std::vector<AppearanceSnapshot>> maps;
    EngineOptions engine;
    std::uint64_t generation = 0;  ///< of the merger the snapshot is of
  };
  struct Prepared
  {
    PreparedGridModel model;
    std::uint64_t generation = 0;
  };

  /// A version of a grid map waiting for a training thread.
  struct QueuedMap
  {
    /// The whole map, packed (the model trains from it and it is kept as trained_maps_'), or
    /// (appended) only the scans appended to the version of base_scans scans that was trained
    /// or in training when they came: its whole is built only if a full training needs it.
    std::string name;
    PackedWifiMap whole{};
    std::vector<GridScan> appended_scans{};
    bool appended = false;
    std::size_t base_scans = 0;
    std::size_t scans() const
    {
      return appended ? base_scans + appended_scans.size() : whole.size();
    }
  };

  void trainLoop();
  /// Counts and says so when knownVersionHolds(map) (under the lock).
  bool skipUnchanged(const PackedWifiMap& map);
  /// Whether `map` equals the newest version of its name or is a prefix of it (under the lock).
  bool knownVersionHolds(const PackedWifiMap& map) const;
  /// Queues `map` as its name's newest version and wakes a training thread (under the lock).
  void queueForTraining(PackedWifiMap&& map);
  /// Evaluates queued retrained models against their snapshots and hands them to the merge
  /// thread (prepared_), which meanwhile merges on with the old models.
  void prepareLoop();
  /// Nothing queued, trained, prepared or merged is waiting (under the lock).
  bool quiet() const;
  /// The queued map whose turn comes first and that no other thread trains, and when it is due
  /// (to_train_.end() when none; under the lock).
  std::map<std::string, QueuedMap>::iterator nextToTrain(SteadyTime& due);
  /// Whether a version of `scans` scans of map `name` may be extended from its last trained
  /// model rather than trained again: more scans, within kExtendShare of its last full
  /// training (under the lock; whether it only appended scans is checked outside it).
  bool extendable(const std::string& name, std::size_t scans) const;
  /// The model of `queued`: extended from `base` when it only appends scans to `previous`
  /// (base's map), else trained (an appended version made whole from `previous` first).
  /// `extended` says which.
  std::shared_ptr<const GridModel> trainOrExtend(QueuedMap& queued,
                                                 const std::shared_ptr<const GridModel>& base,
                                                 const PackedWifiMap* previous,
                                                 const EngineOptions& engine, bool& extended);
  /// Takes a trained or extended model of `queued` in (under the lock).
  void keepModel(QueuedMap&& queued, std::shared_ptr<const GridModel> model, bool extended,
                 std::uint64_t generation);
  void mergeLoop();
  /// One merge outside the lock: the new models in, then a full merge from scratch (`full`,
  /// or no engine yet) or the pending vertices added; publishes. True when it merged fully.
  bool mergeOnce(bool full, const std::vector<Pending>& pending,
                 const std::map<std::string, std::shared_ptr<const GridModel>>& new_models,
                 std::map<std::string, Prepared> prepared);
  std::unique_ptr<Merger> buildFromScratch(
      const std::map<std::string, std::shared_ptr<const GridModel>>& models);
  void publish(Merger& merger, bool full, std::vector<SteadyTime> receipts);

  LiveMergerOptions options_;
  SnapshotCallback on_snapshot_;
  ErrorCallback on_error_;

  mutable std::mutex mutex_;
  std::condition_variable train_wake_;
  std::condition_variable merge_wake_;
  /// The prepare thread's own: a notify_one of train_wake_ must reach a training thread.
  std::condition_variable prepare_wake_;
  std::condition_variable idle_;
  bool stopping_ = false;
  std::map<std::string, QueuedMap> to_train_;
  /// The version each model was trained or extended on, packed: its readings are millions.
  std::map<std::string, PackedWifiMap> trained_maps_;
  std::map<std::string, std::shared_ptr<const GridModel>> trained_models_;  ///< the newest each
  std::map<std::string, std::size_t> fully_trained_scans_;  ///< scans at the last full training
  std::uint64_t options_generation_ = 0;            ///< setOptions with retrain so many times
  std::map<std::string, SteadyTime> last_trained_;  ///< the input of each model, for change checks
  std::size_t training_ = 0;
  /// Maps a training thread works on, with the scans of the version it trains.
  std::map<std::string, std::size_t> in_training_;
  std::map<std::string, std::shared_ptr<const GridModel>> new_models_;
  std::vector<PrepareJob> to_prepare_;
  std::size_t preparing_ = 0;
  std::map<std::string, Prepared> prepared_;
  std::vector<Pending> pending_;
  bool full_requested_ = false;
  bool merging_ = false;  ///< the merge thread works outside the lock
  bool dirty_ = false;    ///< merged incrementally since the last full merge
  SteadyTime last_input_;
  std::map<std::string, ReceivedGraph> graphs_;  ///< everything received, for full merges
  std::shared_ptr<const MergeSnapshot> latest_;
  LiveMergerStats stats_;
  std::uint64_t revision_ = 0;

  // Owned by the merge thread only.
  std::unique_ptr<Merger> merger_;
  std::uint64_t generation_ = 0;  ///< merger_ rebuilt from scratch so many times
  std::uint64_t adopted_ = 0;     ///< prepared models swapped in by the last mergeOnce
  bool rereads_due_ = false;      ///< merger_ left grown estimates for the next merge
  std::map<std::string, std::shared_ptr<const GridModel>> models_;

  std::vector<std::thread> train_threads_;
  std::thread merge_thread_;
  std::thread prepare_thread_;
};

}  // namespace wifi_map_merge::merger
