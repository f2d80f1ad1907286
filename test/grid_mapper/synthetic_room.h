// The synthetic world of the grid mapper's tests: a rectangular room with three boxes, a
// rounded-rectangle loop driven at constant speed, a 360-degree laser and six access points.
// Shared by the bag writer (make_test_bag.cpp) and the rostest's map checks.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace wifi_map_merge
{
namespace grid_mapper
{
namespace synthetic
{
struct Segment
{
  double x0, y0, x1, y1;
};

struct Box
{
  double min_x, min_y, max_x, max_y;
};

/// Room walls and boxes, metres, in the world frame = the map frame (the robot starts at the
/// origin facing +x, so SLAM's map frame coincides with this one).
inline std::vector<Box> boxes()
{
  return {{1.8, 1.0, 2.6, 1.8}, {5.6, 1.0, 6.0, 1.6}, {0.8, 3.3, 1.4, 3.7}};
}
constexpr double kRoomMinX = -1.5, kRoomMinY = -1.0, kRoomMaxX = 6.5, kRoomMaxY = 4.0;

inline std::vector<Segment> segments()
{
  std::vector<Segment> walls = {{kRoomMinX, kRoomMinY, kRoomMaxX, kRoomMinY},
                                {kRoomMaxX, kRoomMinY, kRoomMaxX, kRoomMaxY},
                                {kRoomMaxX, kRoomMaxY, kRoomMinX, kRoomMaxY},
                                {kRoomMinX, kRoomMaxY, kRoomMinX, kRoomMinY}};
  for (const Box& b : boxes())
  {
    walls.push_back({b.min_x, b.min_y, b.max_x, b.min_y});
    walls.push_back({b.max_x, b.min_y, b.max_x, b.max_y});
    walls.push_back({b.max_x, b.max_y, b.min_x, b.max_y});
    walls.push_back({b.min_x, b.max_y, b.min_x, b.min_y});
  }
  return walls;
}

/// Distance along the ray from (x, y) with heading `angle` to the nearest segment.
inline double rayCast(double x, double y, double angle, const std::vector<Segment>& walls)
{
  const double dx = std::cos(angle), dy = std::sin(angle);
  double best = std::numeric_limits<double>::infinity();
  for (const Segment& s : walls)
  {
    const double ex = s.x1 - s.x0, ey = s.y1 - s.y0;
    const double denom = dx * ey - dy * ex;
    if (std::abs(denom) < 1e-12) continue;
    const double t = ((s.x0 - x) * ey - (s.y0 - y) * ex) / denom;
    const double u = ((s.x0 - x) * dy - (s.y0 - y) * dx) / denom;
    if (t > 0 && u >= 0 && u <= 1) best = std::min(best, t);
  }
  return best;
}

struct TruthPose
{
  double x, y, yaw, v, w;  ///< pose and its body-frame velocities
};

constexpr double kSpeed = 0.4;  ///< m/s
constexpr double kCornerRadius = 0.5;
constexpr double kStartPause = 1.0;  ///< s standing still before and after the loop
/// Rounded rectangle: bottom edge y = 0 from x = 0 to 4.5, right x = 5.0, top y = 2.8, left
/// x = -0.5, driven anticlockwise from the origin.
inline double loopLength()
{
  return 2 * 4.5 + 2 * 1.8 + 2 * M_PI * kCornerRadius;
}
inline double loopDuration()
{
  return loopLength() / kSpeed + 2 * kStartPause;
}

inline TruthPose truthAt(double t)
{
  double s = std::clamp((t - kStartPause) * kSpeed, 0.0, loopLength());
  const bool moving = t > kStartPause && s < loopLength();
  const double v = moving ? kSpeed : 0.0;
  const double r = kCornerRadius;
  struct Piece
  {
    double length;
    bool arc;
    double x, y, yaw;  // start of a straight, or centre and start heading of an arc
  };
  const Piece pieces[] = {
      {4.5, false, 0.0, 0.0, 0.0},        {M_PI / 2 * r, true, 4.5, 0.5, 0.0},
      {1.8, false, 5.0, 0.5, M_PI / 2},   {M_PI / 2 * r, true, 4.5, 2.3, M_PI / 2},
      {4.5, false, 4.5, 2.8, M_PI},       {M_PI / 2 * r, true, 0.0, 2.3, M_PI},
      {1.8, false, -0.5, 2.3, -M_PI / 2}, {M_PI / 2 * r, true, 0.0, 0.5, -M_PI / 2}};
  for (const Piece& p : pieces)
  {
    if (s > p.length && &p != &pieces[7])
    {
      s -= p.length;
      continue;
    }
    s = std::min(s, p.length);
    if (!p.arc) return {p.x + s * std::cos(p.yaw), p.y + s * std::sin(p.yaw), p.yaw, v, 0.0};
    const double heading = p.yaw + s / r;
    // Anticlockwise around the centre: the robot is at heading - 90 degrees from it.
    return {p.x + r * std::sin(heading), p.y - r * std::cos(heading),
            std::atan2(std::sin(heading), std::cos(heading)), v, moving ? v / r : 0.0};
  }
  return {0, 0, 0, 0, 0};
}

struct AccessPoint
{
  const char* bssid;
  const char* ssid;
  unsigned frequency;
  double x, y;
};
inline std::vector<AccessPoint> accessPoints()
{
  return {{"a4:2b:8c:00:00:01", "lab", 2412, -1.0, -0.5},
          {"a4:2b:8c:00:00:02", "lab", 5180, 6.0, -0.5},
          {"a4:2b:8c:00:00:03", "lab-guest", 2437, 6.0, 3.5},
          {"a4:2b:8c:00:00:04", "", 5745, -1.0, 3.5},
          {"a4:2b:8c:00:00:05", "printer", 2462, 2.2, 1.4},
          {"a4:2b:8c:00:00:06", "corridor", 2412, 12.0, 1.5}};
}

/// Log-distance path loss (exponent 2.5, -40 dBm at 1 m), without noise.
inline double meanRssi(const AccessPoint& ap, double x, double y)
{
  const double d = std::max(0.5, std::hypot(ap.x - x, ap.y - y));
  return -40.0 - 25.0 * std::log10(d);
}

}  // namespace synthetic
}  // namespace grid_mapper
}  // namespace wifi_map_merge
