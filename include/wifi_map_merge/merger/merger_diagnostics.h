// The merger's health on /diagnostics (docs/merger.md, "Diagnostics"): what rqt_robot_monitor
// and diagnostic_aggregator show. The statuses are built by free functions from the merger's
// state (tested without a node); MergerDiagnostics publishes them through diagnostic_updater.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <ros/node_handle.h>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "wifi_map_merge/merger/live_merger.h"
#include "wifi_map_merge/merger/merger_status.h"

namespace wifi_map_merge
{
class PublicationRate;
class QuietUpdater;
}  // namespace wifi_map_merge

namespace wifi_map_merge::merger
{
/// The `~overlap` status of an appearance map while no grid map is trained: STALE, undecided.
diagnostic_msgs::DiagnosticStatus undecidedStatus(const std::string& map, std::size_t count);
/// The `~overlap` status of one appearance map of `count` vertices: OK when it overlaps a grid
/// map with a sure verdict, WARN when it overlaps none or the verdict is uncertain;
/// `overlapping` gets the grid maps it overlaps.
diagnostic_msgs::DiagnosticStatus overlapStatus(const std::string& map, std::size_t count,
                                                const OverlapSummary& summary,
                                                const std::vector<std::string>& grid_maps,
                                                std::vector<std::string>& overlapping);

/// The camera vertices' counters of the "vertices" status.
struct VertexCounters
{
  std::uint64_t received = 0;      ///< delivered over LCM in this run
  std::uint64_t merged = 0;        ///< given to the engine, the journal's replay included
  std::uint64_t rejected = 0;      ///< LCM messages refused: authentication, malformed, limits
  std::uint64_t duplicates = 0;    ///< vertices delivered or held already
  std::uint64_t resends = 0;       ///< resend requests sent to camera robots
  std::uint64_t held_now = 0;      ///< waiting for an edge's target
  std::uint64_t held_dropped = 0;  ///< held vertices dropped past a bound
};
VertexCounters vertexCounters(const MergerStatusInputs& in);
/// "vertices": the counters; WARN when messages were rejected or held vertices dropped since
/// the previous report (`before`), OK otherwise (a rejection long ago stays in the counts).
diagnostic_msgs::DiagnosticStatus vertexStatus(const VertexCounters& now,
                                               const VertexCounters& before);
/// "latency": receipt -> publication of the vertices published since the previous report
/// (seconds, any order); WARN when the largest exceeds `warn_above` s (0: never).
diagnostic_msgs::DiagnosticStatus latencyStatus(std::vector<double> recent, double warn_above);
/// The /diagnostics task name of one of the merger's own statuses: without the "merger: "
/// that the latched topics carry (diagnostic_updater puts the node's name there).
std::string diagnosticTaskName(const std::string& status_name);

/// Publishes the merger's statuses on /diagnostics: "engine" (mergerStatus), "vertices",
/// "latency", "runtime parameters", the rates of the snapshot publications and of ~map, one
/// status per appearance map (as on ~overlap) and per grid map (as on ~status). Thread-safe.
class MergerDiagnostics
{
 public:
  /// Reads ~diagnostics_latency_warning (s, >= 0); throws std::invalid_argument naming it.
  MergerDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& robot_id,
                    double period);
  ~MergerDiagnostics();

  /// A snapshot was published (~markers, ~overlap, ~vertex_poses); its receipts give latency.
  void onSnapshot(const MergeSnapshot& snapshot);
  /// ~map had something new to show; then whether it was published.
  void onMapInput();
  void onMapPublished();
  /// The per-appearance-map statuses just published on ~overlap.
  void setOverlap(const std::vector<diagnostic_msgs::DiagnosticStatus>& statuses);
  /// "runtime parameters" (runtimeParametersStatus, merger_reconfigure.h).
  void setRuntimeParameters(const diagnostic_msgs::DiagnosticStatus& status);
  /// Publishes everything: `engine` is mergerStatus(in), `grids` the grid maps' statuses.
  void report(const MergerStatusInputs& in, const diagnostic_msgs::DiagnosticStatus& engine,
              const std::vector<diagnostic_msgs::DiagnosticStatus>& grids);

 private:
  /// Adds a task for each new map status and removes those of maps gone.
  void syncMapTasks();

  double latency_warning_ = 10.0;
  std::unique_ptr<QuietUpdater> updater_;
  std::unique_ptr<PublicationRate> snapshot_rate_;
  std::unique_ptr<PublicationRate> map_rate_;

  std::mutex mutex_;  ///< what follows; never held while calling into updater_
  std::uint64_t merged_inputs_ = 0;
  std::uint64_t map_inputs_ = 0;
  std::vector<double> recent_latencies_;
  VertexCounters before_;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> fixed_;  ///< by task name
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> overlap_;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> grids_;
  std::set<std::string> map_tasks_;  ///< per-map tasks registered with updater_
};

}  // namespace wifi_map_merge::merger
