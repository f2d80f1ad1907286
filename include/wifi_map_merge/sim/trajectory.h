// Robot paths of the simulation: a polyline driven at constant speed, with headings that turn
// smoothly through corners. ROS-free.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "wifi_map_merge/sim/world.h"

namespace wifi_map_merge
{
namespace sim
{
class Rng;

struct Pose2
{
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;  ///< radians
};

class Path
{
 public:
  /// Repeated points are dropped; needs at least two distinct points.
  explicit Path(const Polyline& points);
  double length() const { return cumulative_.back(); }
  /// The pose `distance` metres along the path (clamped to its ends).
  Pose2 at(double distance) const;
  const Polyline& points() const { return points_; }

 private:
  double segmentHeading(std::size_t segment) const;

  Polyline points_;
  std::vector<double> cumulative_;  ///< distance from the start to each point
};

/// Drives `route` back and forth (every other lap reversed) until at least `length` metres,
/// moving each lap's waypoints by up to `jitter` metres so that laps do not coincide.
Path lapPath(const Polyline& route, double length, double jitter, Rng& rng);

/// Evenly spaced points along several polylines taken together, `count` in all.
Polyline spacedPoints(const std::vector<Polyline>& polylines, std::size_t count);

}  // namespace sim
}  // namespace wifi_map_merge
