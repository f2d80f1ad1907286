#include "wifi_map_merge/appearance/wifi_assigner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <regex>
#include <set>
#include <stdexcept>

namespace wifi_map_merge
{
namespace appearance
{
void validateScan(const WifiScanSample& scan)
{
  if (!std::isfinite(scan.stamp))
    throw std::invalid_argument("WiFi scan stamp is not a finite number");
  // Same rule as the dataset reader: a MAC address, or a dataset's AP name.
  static const std::regex mac("^([0-9a-f]{2}:){5}[0-9a-f]{2}$");
  static const std::regex name("^[A-Za-z0-9_.-]+$");
  std::set<std::string> seen;
  for (const WifiReading& reading : scan.readings)
  {
    const std::string where = "WiFi scan at " + std::to_string(scan.stamp) + ": ";
    if (!std::regex_match(reading.bssid, mac) && !std::regex_match(reading.bssid, name))
      throw std::invalid_argument(where + "bssid '" + reading.bssid +
                                  "' is not six lower-case hex pairs joined by ':'");
    if (!seen.insert(reading.bssid).second)
      throw std::invalid_argument(where + "bssid " + reading.bssid + " appears twice");
    if (!std::isfinite(reading.rssi) || reading.rssi < kMinRssi || reading.rssi > kMaxRssi)
      throw std::invalid_argument(where + "rssi " + std::to_string(reading.rssi) + " of " +
                                  reading.bssid + " is not a finite number in [-120, 0] dBm");
  }
}

namespace
{
constexpr double kScanHistory = 600.0;  // seconds
}  // namespace

WifiAssigner::WifiAssigner(double max_gap) : max_gap_(max_gap) {}

std::vector<WifiAssignment> WifiAssigner::addVertex(VertexId vertex, double stamp)
{
  pending_.push_back(Pending{vertex, stamp});
  last_vertex_stamp_ = stamp;
  return settleReady();
}

std::vector<WifiAssignment> WifiAssigner::addScan(const WifiScanSample& scan)
{
  scans_.push_back(scan);
  return settleReady();
}

std::vector<WifiAssignment> WifiAssigner::settleReady()
{
  std::vector<WifiAssignment> settled;
  while (!pending_.empty() && !scans_.empty() && scans_.back().stamp >= pending_.front().stamp)
  {
    const Pending vertex = pending_.front();
    const WifiScanSample* before = nullptr;
    const WifiScanSample* after = nullptr;
    for (const WifiScanSample& scan : scans_)
    {
      if (scan.stamp <= vertex.stamp) before = &scan;
      if (scan.stamp >= vertex.stamp)
      {
        after = &scan;
        break;
      }
    }
    settled.push_back(assign(vertex, before, after));
    pending_.pop_front();
  }
  forgetOldScans();
  return settled;
}

WifiAssignment WifiAssigner::assign(const Pending& pending, const WifiScanSample* before,
                                    const WifiScanSample* after) const
{
  const WifiScanSample* chosen = after;
  if (before && (!after || pending.stamp - before->stamp <= after->stamp - pending.stamp))
    chosen = before;
  WifiAssignment assignment;
  assignment.vertex = pending.vertex;
  assignment.vertex_stamp = pending.stamp;
  assignment.scan_stamp = std::numeric_limits<double>::quiet_NaN();
  if (!chosen) return assignment;
  // A stale scan before the image loses to the next one to arrive.
  if (after && std::abs(chosen->stamp - pending.stamp) > max_gap_) chosen = after;
  assignment.scan_stamp = chosen->stamp;
  assignment.within_gap = std::abs(chosen->stamp - pending.stamp) <= max_gap_;
  assignment.readings = chosen->readings;
  return assignment;
}

void WifiAssigner::forgetOldScans()
{
  // A scan is needed while it may be the last one before a waiting or a future vertex.
  double oldest_needed = pending_.empty() ? last_vertex_stamp_ : pending_.front().stamp;
  // Bounded memory while no image comes (camera down): an image more than kScanHistory behind
  // the newest scan is not expected, so older scans go.
  if (pending_.empty() && !scans_.empty())
    oldest_needed = std::max(oldest_needed, scans_.back().stamp - kScanHistory);
  while (scans_.size() >= 2 && scans_[1].stamp <= oldest_needed) scans_.pop_front();
}

std::vector<WifiAssignment> WifiAssigner::finish()
{
  std::vector<WifiAssignment> settled;
  for (const Pending& vertex : pending_)
  {
    const WifiScanSample* before = nullptr;
    for (const WifiScanSample& scan : scans_)
      if (scan.stamp <= vertex.stamp) before = &scan;
    settled.push_back(assign(vertex, before, nullptr));
  }
  pending_.clear();
  return settled;
}

}  // namespace appearance
}  // namespace wifi_map_merge
