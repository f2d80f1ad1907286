#include "wifi_map_merge/sim/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wifi_map_merge/core/pose2.h"
#include "wifi_map_merge/sim/rng.h"

namespace wifi_map_merge
{
namespace sim
{
namespace
{
constexpr double kTurnBlend = 0.25;  // metres before and after a corner over which heading turns

std::vector<double> cumulativeLengths(const Polyline& points)
{
  std::vector<double> cumulative{0.0};
  for (std::size_t i = 1; i < points.size(); ++i)
    cumulative.push_back(cumulative.back() + (points[i] - points[i - 1]).norm());
  return cumulative;
}
}  // namespace

Path::Path(const Polyline& points)
{
  for (const Eigen::Vector2d& p : points)
    if (points_.empty() || (p - points_.back()).norm() > 1e-6) points_.push_back(p);
  if (points_.size() < 2) throw std::invalid_argument("path: needs two distinct points");
  cumulative_ = cumulativeLengths(points_);
}

double Path::segmentHeading(std::size_t segment) const
{
  const Eigen::Vector2d d = points_[segment + 1] - points_[segment];
  return std::atan2(d.y(), d.x());
}

Pose2 Path::at(double distance) const
{
  distance = std::clamp(distance, 0.0, length());
  const std::size_t segment = std::min<std::size_t>(
      std::upper_bound(cumulative_.begin(), cumulative_.end(), distance) - cumulative_.begin() - 1,
      points_.size() - 2);
  const double start = cumulative_[segment];
  const double end = cumulative_[segment + 1];
  const double fraction = (distance - start) / (end - start);
  Pose2 pose;
  pose.position = points_[segment] + fraction * (points_[segment + 1] - points_[segment]);
  const double heading = segmentHeading(segment);
  // Turn over the last and first kTurnBlend metres around a corner; both halves meet halfway.
  const double to_end = end - distance;
  const double from_start = distance - start;
  if (to_end < kTurnBlend && segment + 2 < points_.size())
  {
    const double turn = wrapAngle(segmentHeading(segment + 1) - heading);
    pose.heading = wrapAngle(heading + turn * 0.5 * (kTurnBlend - to_end) / kTurnBlend);
  }
  else if (from_start < kTurnBlend && segment > 0)
  {
    const double turn = wrapAngle(heading - segmentHeading(segment - 1));
    pose.heading = wrapAngle(heading - turn * 0.5 * (kTurnBlend - from_start) / kTurnBlend);
  }
  else
    pose.heading = heading;
  return pose;
}

Path lapPath(const Polyline& route, double length, double jitter, Rng& rng)
{
  const std::vector<double> lap_lengths = cumulativeLengths(route);
  if (route.size() < 2 || lap_lengths.back() <= 0.0)
    throw std::invalid_argument("lapPath: the route has no length");
  Polyline points;
  double total = 0.0;
  for (std::size_t lap = 0; total < length || points.size() < 2; ++lap)
  {
    Polyline waypoints = route;
    if (lap % 2 == 1) std::reverse(waypoints.begin(), waypoints.end());
    for (Eigen::Vector2d& p : waypoints)
    {
      const Eigen::Vector2d moved =
          p + Eigen::Vector2d(rng.uniform(-jitter, jitter), rng.uniform(-jitter, jitter));
      if (!points.empty()) total += (moved - points.back()).norm();
      points.push_back(moved);
    }
  }
  return Path(points);
}

Polyline spacedPoints(const std::vector<Polyline>& polylines, std::size_t count)
{
  std::vector<Path> paths;
  double total = 0.0;
  for (const Polyline& line : polylines)
  {
    paths.emplace_back(line);
    total += paths.back().length();
  }
  Polyline points;
  const double spacing = total / static_cast<double>(std::max<std::size_t>(count, 1));
  for (std::size_t i = 0; i < count; ++i)
  {
    double s = (i + 0.5) * spacing;
    for (const Path& path : paths)
    {
      if (s <= path.length())
      {
        points.push_back(path.at(s).position);
        break;
      }
      s -= path.length();
    }
  }
  return points;
}

}  // namespace sim
}  // namespace wifi_map_merge
