// The merger's `~status` diagnostics (docs/merger.md), built from plain counters so that it
// is tested without a running node.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>

#include <cstdint>
#include <string>
#include <vector>

#include "wifi_map_merge/lcm/vertex_receiver.h"
#include "wifi_map_merge/merger/live_merger.h"

namespace wifi_map_merge::merger
{
struct MergerStatusInputs
{
  std::string robot_id;
  LiveMergerStats engine;
  lcm_link::ReceiverCounters lcm;
  std::vector<lcm_link::StreamStatus> streams;
  std::uint64_t wifi_map_updates = 0;  ///< WifiMapUpdates whose scans were appended
  /// Held now, waiting for the map they follow; dropped past UpdateChain::kMaxHeld.
  std::uint64_t wifi_map_updates_held = 0;
  std::uint64_t wifi_map_updates_dropped = 0;
  std::uint64_t ros_input_errors = 0;  ///< grid maps and WiFi maps refused or cut
  std::vector<double> latencies;       ///< seconds, receipt -> publication, any order
};

/// One status "merger: engine": WARN when the engine or the ROS inputs had errors.
diagnostic_msgs::DiagnosticStatus mergerStatus(const MergerStatusInputs& in);

}  // namespace wifi_map_merge::merger
