// Gives each appearance vertex the WiFi scan nearest to it in time. No ROS here.
//
// Rule (docs/appearance.md): a vertex waits until a scan stamped at or after its image has been
// received, since until then a closer scan may still come. It then takes the nearer of the last
// scan before and the first scan after its stamp when that one is within `max_gap` seconds;
// otherwise the scan before is stale (the robot may have moved since) and the vertex takes the
// first scan after it, however late. finish() settles the vertices still waiting at the end
// with the last scan before them (flagged stale when beyond `max_gap`) or, with no scan at
// all, with no access point heard.
#pragma once

#include <deque>
#include <limits>
#include <string>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
namespace appearance
{
struct WifiScanSample
{
  double stamp = 0.0;
  std::vector<WifiReading> readings;
};

struct WifiAssignment
{
  VertexId vertex = 0;
  double vertex_stamp = 0.0;
  double scan_stamp = 0.0;  ///< NaN when no scan was ever received
  bool within_gap = false;  ///< |scan_stamp - vertex_stamp| <= max_gap
  std::vector<WifiReading> readings;
};

/// Throws std::invalid_argument naming what is wrong: a non-finite stamp, an empty or
/// malformed BSSID, a duplicated BSSID, a non-finite RSSI or one outside [-120, 0] dBm.
void validateScan(const WifiScanSample& scan);

class WifiAssigner
{
 public:
  explicit WifiAssigner(double max_gap);

  /// Queues a vertex; stamps must increase (checked by the caller). Returns the vertices that
  /// can be settled now, in order (the new one when a later scan was already received).
  std::vector<WifiAssignment> addVertex(VertexId vertex, double stamp);
  /// Scans must be valid and their stamps increase (checked by the caller).
  std::vector<WifiAssignment> addScan(const WifiScanSample& scan);
  std::vector<WifiAssignment> finish();

  std::size_t pending() const { return pending_.size(); }
  double maxGap() const { return max_gap_; }

 private:
  struct Pending
  {
    VertexId vertex;
    double stamp;
  };
  std::vector<WifiAssignment> settleReady();
  WifiAssignment assign(const Pending& pending, const WifiScanSample* before,
                        const WifiScanSample* after) const;
  void forgetOldScans();

  double max_gap_;
  std::deque<WifiScanSample> scans_;  ///< the last one before the oldest vertex, and later ones
  std::deque<Pending> pending_;
  double last_vertex_stamp_ = -std::numeric_limits<double>::infinity();
};

}  // namespace appearance
}  // namespace wifi_map_merge
