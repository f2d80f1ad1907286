// A planar pose and the few operations the WiFi log needs on it. Kept free of MRPT so that
// headers others include (the WiFi log) stay light; the MRPT core converts at its boundary.
#pragma once

#include <cmath>

namespace wifi_map_merge
{
namespace grid_mapper
{
struct Pose2D
{
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;  ///< radians, in (-pi, pi]
};

inline double wrapAngle(double angle)
{
  return std::atan2(std::sin(angle), std::cos(angle));
}

/// a (+) b: b expressed in a's frame, brought to the frame a is expressed in.
inline Pose2D compose(const Pose2D& a, const Pose2D& b)
{
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrapAngle(a.yaw + b.yaw)};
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

}  // namespace grid_mapper
}  // namespace wifi_map_merge
