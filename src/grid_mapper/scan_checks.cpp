#include "wifi_map_merge/grid_mapper/scan_checks.h"

#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
std::optional<std::string> normalizeBssid(const std::string& bssid)
{
  constexpr std::size_t kLength = 17;  // "aa:bb:cc:dd:ee:ff"
  if (bssid.size() != kLength) return std::nullopt;
  const char separator = bssid[2];
  if (separator != ':' && separator != '-') return std::nullopt;
  std::string normalized(kLength, ':');
  for (std::size_t i = 0; i < kLength; ++i)
  {
    const char c = bssid[i];
    if (i % 3 == 2)
    {
      if (c != separator) return std::nullopt;
      continue;
    }
    if (!std::isxdigit(static_cast<unsigned char>(c))) return std::nullopt;
    normalized[i] = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return normalized;
}

namespace
{
std::string describeAccessPoint(std::size_t index, const AccessPointReading& ap)
{
  std::ostringstream out;
  out << "access point " << index << " (bssid '" << ap.bssid << "')";
  return out.str();
}

/// Empty when the reading is usable; otherwise why not.
std::string accessPointProblem(const AccessPointReading& ap)
{
  if (!normalizeBssid(ap.bssid)) return "malformed BSSID (needs six hex pairs joined by ':')";
  if (!std::isfinite(ap.rssi)) return "RSSI is not a finite number";
  if (ap.rssi < kMinRssi || ap.rssi > kMaxRssi)
  {
    std::ostringstream out;
    out << "RSSI " << ap.rssi << " dBm outside [" << kMinRssi << ", " << kMaxRssi << "]";
    return out.str();
  }
  return "";
}
}  // namespace

WifiScanCheck checkWifiScan(double stamp, const std::vector<AccessPointReading>& access_points,
                            std::optional<double> previous_stamp)
{
  WifiScanCheck check;
  std::ostringstream why;
  if (!std::isfinite(stamp))
  {
    check.rejection = "stamp is not a finite number";
    check.kind = "stamp";
    return check;
  }
  if (previous_stamp && stamp <= *previous_stamp)
  {
    why.precision(9);
    why << "stamp " << stamp << " s is not after the previous scan's " << *previous_stamp
        << " s (time going backwards or a repeated scan)";
    check.rejection = why.str();
    check.kind = "time";
    return check;
  }
  if (access_points.empty())
  {
    check.rejection = "empty scan: no access point heard";
    check.kind = "empty";
    return check;
  }
  WifiScanRecord record;
  record.stamp = stamp;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < access_points.size(); ++i)
  {
    const AccessPointReading& ap = access_points[i];
    std::string problem = accessPointProblem(ap);
    AccessPointReading clean = ap;
    if (problem.empty())
    {
      clean.bssid = *normalizeBssid(ap.bssid);
      if (!seen.insert(clean.bssid).second) problem = "BSSID repeated in the same scan";
    }
    if (!problem.empty())
    {
      check.dropped.push_back(describeAccessPoint(i, ap) + ": " + problem);
      continue;
    }
    record.access_points.push_back(clean);
  }
  if (record.access_points.empty())
  {
    check.rejection = "no valid access point (" + check.dropped.front() + ")";
    check.kind = "invalid";
    check.dropped.clear();
    return check;
  }
  check.accepted = std::move(record);
  return check;
}

LaserScanCheck checkLaserScan(const LaserScanGeometry& geometry, const std::vector<float>& ranges)
{
  LaserScanCheck check;
  const bool angles_finite = std::isfinite(geometry.angle_min) &&
                             std::isfinite(geometry.angle_max) &&
                             std::isfinite(geometry.angle_increment);
  if (!angles_finite || geometry.angle_increment <= 0.0 || geometry.angle_max <= geometry.angle_min)
  {
    check.rejection = "inconsistent angles (angle_increment must be > 0, angle_max > angle_min)";
    return check;
  }
  if (!std::isfinite(geometry.range_min) || !std::isfinite(geometry.range_max) ||
      geometry.range_max <= geometry.range_min)
  {
    check.rejection = "inconsistent range limits (range_max must be > range_min)";
    return check;
  }
  const double expected = (geometry.angle_max - geometry.angle_min) / geometry.angle_increment + 1;
  if (ranges.size() < 2 || std::abs(expected - static_cast<double>(ranges.size())) > 1.0)
  {
    std::ostringstream why;
    why << ranges.size() << " ranges where the angles give " << expected;
    check.rejection = why.str();
    return check;
  }
  for (const float r : ranges)
  {
    if (!std::isfinite(r))
      ++check.not_finite;
    else if (r < geometry.range_min || r >= geometry.range_max)
      ++check.out_of_range;
    else
      ++check.valid;
  }
  if (check.valid == 0) check.rejection = "empty scan: no range inside [range_min, range_max)";
  return check;
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
