// The merger's runtime knobs (docs/merger.md, "Runtime knobs"): dynamic_reconfigure
// (cfg/Merger.cfg) on the merger's private namespace. A change is checked as at start-up and
// refused whole, naming the parameter, when a value is out of range; an accepted one takes
// effect at the next merge (a merge from scratch is queued at once).
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <ros/node_handle.h>

#include <functional>
#include <memory>
#include <string>

#include "wifi_map_merge/merger/live_merger.h"

namespace wifi_map_merge::merger
{
/// What can change while the merger runs.
struct RuntimeKnobs
{
  double min_merge_interval = 0.0;  ///< s, LiveMergerOptions
  double min_train_interval = 0.0;  ///< s, LiveMergerOptions
  double smoothing_strength = 0.0;  ///< engine.overlap
  /// engine.overlap.boundary_quantile: the engine has no separate "overlap threshold bias";
  /// this quantile of a grid map's own boundary scores is its inside/outside threshold.
  double boundary_quantile = 0.0;
  double vertex_scale = 0.0;  ///< m, the markers
};

RuntimeKnobs knobsOf(const LiveMergerOptions& live, double vertex_scale);
/// `live` with the knobs' values; throws std::invalid_argument "parameter ~NAME: ..." naming
/// the first knob out of range (the ranges of the start-up parameters).
LiveMergerOptions withKnobs(const LiveMergerOptions& live, const RuntimeKnobs& knobs);
/// Whether the grid maps must be trained again (their models keep the thresholds).
bool needsRetraining(const RuntimeKnobs& before, const RuntimeKnobs& after);
/// "min_merge_interval 0 -> 1.5, vertex_scale 0.25 -> 0.5"; empty when nothing changed.
std::string describeChanges(const RuntimeKnobs& before, const RuntimeKnobs& after);
/// "runtime parameters" on /diagnostics: the values in force; WARN with the refusal when the
/// last change was refused.
diagnostic_msgs::DiagnosticStatus runtimeParametersStatus(const RuntimeKnobs& in_force,
                                                          const std::string& last_refusal);

/// The dynamic_reconfigure server. `apply` gets each requested set of knobs and answers
/// empty (applied) or why it is refused; a refused request leaves every knob as it was.
class MergerReconfigure
{
 public:
  using Apply = std::function<std::string(const RuntimeKnobs&)>;
  MergerReconfigure(const ros::NodeHandle& pnh, const RuntimeKnobs& initial, Apply apply);
  ~MergerReconfigure();

 private:
  struct Server;
  std::unique_ptr<Server> server_;
};

}  // namespace wifi_map_merge::merger
