// The one planar pose of the package: a frame's position and heading in its parent frame,
// and the few operations on it. Header-only and free of MRPT and ROS, so that every layer
// (engine, grid mapper, merger) shares it; MRPT's CPose2D and tf convert at their boundaries.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace wifi_map_merge
{
inline double wrapAngle(double angle)
{
  return std::atan2(std::sin(angle), std::cos(angle));
}

struct Pose2D
{
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;  ///< radians, in (-pi, pi]

  /// A point of this pose's frame in the parent frame: R(yaw) p + (x, y).
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const
  {
    const double c = std::cos(yaw), s = std::sin(yaw);
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }
};

/// a (+) b: b expressed in a's frame, brought to the frame a is expressed in.
inline Pose2D compose(const Pose2D& a, const Pose2D& b)
{
  const Eigen::Vector2d t = a.apply({b.x, b.y});
  return {t.x(), t.y(), wrapAngle(a.yaw + b.yaw)};
}

/// (-)a: the pose of a's parent frame seen from a.
inline Pose2D inverse(const Pose2D& a)
{
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, wrapAngle(-a.yaw)};
}

/// b seen from a: (-)a (+) b.
inline Pose2D relative(const Pose2D& a, const Pose2D& b)
{
  return compose(inverse(a), b);
}

/// Linear in position, shortest way in yaw; fraction 0 gives a, 1 gives b.
inline Pose2D interpolate(const Pose2D& a, const Pose2D& b, double fraction)
{
  return {a.x + fraction * (b.x - a.x), a.y + fraction * (b.y - a.y),
          wrapAngle(a.yaw + fraction * wrapAngle(b.yaw - a.yaw))};
}

}  // namespace wifi_map_merge
