#include "wifi_map_merge/sim/grid_team.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wifi_map_merge
{
namespace sim
{
namespace
{
constexpr int kBisections = 30;
constexpr double kMinStretch = 2.0;  // metres: a robot's stretch never shrinks below this

double shareNear(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                 double radius)
{
  if (a.empty() || b.empty()) return 0.0;
  const double r2 = radius * radius;
  std::size_t near = 0;
  for (const Eigen::Vector2d& p : a)
    near += std::any_of(b.begin(), b.end(),
                        [&](const Eigen::Vector2d& q) { return (p - q).squaredNorm() <= r2; });
  return static_cast<double>(near) / static_cast<double>(a.size());
}

double polylineLength(const Polyline& line)
{
  double length = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) length += (line[i] - line[i - 1]).norm();
  return length;
}

/// One robot's stretch of the tour, [start, end] metres along it.
struct Stretch
{
  double start = 0.0;
  double end = 0.0;
};

class Planner
{
 public:
  Planner(const World& world, int robots, double radius, const DriveScans& drive)
      : radius_(radius), drive_(drive), extension_(static_cast<std::size_t>(robots - 1), 0.0)
  {
    for (const Polyline& part : world.survey_routes)
      tour_.insert(tour_.end(), part.begin(), part.end());
    length_ = polylineLength(tour_);
    piece_ = length_ / robots;
  }

  Stretch stretch(std::size_t robot) const
  {
    const std::size_t n = extension_.size() + 1;
    Stretch s;
    s.start = robot == 0 ? 0.0 : piece_ * robot - 0.5 * extension_[robot - 1];
    s.end = robot + 1 == n ? length_ : piece_ * (robot + 1) + 0.5 * extension_[robot];
    s.start = std::clamp(s.start, 0.0, length_ - kMinStretch);
    s.end = std::clamp(s.end, s.start + kMinStretch, length_);
    return s;
  }

  Polyline route(std::size_t robot) const
  {
    const Stretch s = stretch(robot);
    return cutPolyline(tour_, s.start, s.end);
  }

  double pairOverlap(std::size_t boundary) const
  {
    return scanOverlap(drive_(boundary, route(boundary)), drive_(boundary + 1, route(boundary + 1)),
                       radius_);
  }

  /// Sets the shared length of boundary `b` whose overlap is nearest `target` (for 0: the
  /// smallest gap that still overlaps nothing).
  void solveBoundary(std::size_t b, double target)
  {
    double lo = -0.5 * piece_, hi = 1.8 * piece_;
    extension_[b] = lo;
    const double at_lo = pairOverlap(b);
    if (at_lo > target)
      throw std::invalid_argument("grid team: robots " + gridTeamMapName(b) + " and " +
                                  gridTeamMapName(b + 1) + " overlap " + std::to_string(at_lo) +
                                  " even with a gap; cannot reach " + std::to_string(target));
    extension_[b] = hi;
    const double at_hi = pairOverlap(b);
    if (at_hi <= target)
      throw std::invalid_argument("grid team: overlap " + std::to_string(target) +
                                  " is beyond reach (at most " + std::to_string(at_hi) + ")");
    double lo_value = at_lo, hi_value = at_hi;
    for (int i = 0; i < kBisections; ++i)
    {
      extension_[b] = 0.5 * (lo + hi);
      const double value = pairOverlap(b);
      (value > target ? hi : lo) = extension_[b];
      (value > target ? hi_value : lo_value) = value;
    }
    // 0 must stay 0 (the lower side); otherwise the nearer of the two sides.
    const bool take_hi = target > 0.0 && hi_value - target < target - lo_value;
    extension_[b] = take_hi ? hi : lo;
  }

 private:
  double radius_;
  const DriveScans& drive_;
  std::vector<double> extension_;  ///< metres shared at each boundary; < 0 a gap
  Polyline tour_;
  double length_ = 0.0;
  double piece_ = 0.0;
};

Eigen::Vector2d pointAlong(const Polyline& line, double distance)
{
  for (std::size_t i = 1; i < line.size(); ++i)
  {
    const double segment = (line[i] - line[i - 1]).norm();
    if (distance <= segment && segment > 0.0)
      return line[i - 1] + (distance / segment) * (line[i] - line[i - 1]);
    distance -= segment;
  }
  return line.back();
}
}  // namespace

double scanOverlap(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                   double radius)
{
  return std::max(shareNear(a, b, radius), shareNear(b, a, radius));
}

Polyline cutPolyline(const Polyline& line, double from, double to)
{
  if (line.empty()) return {};
  const double length = polylineLength(line);
  from = std::clamp(from, 0.0, length);
  to = std::clamp(to, from, length);
  Polyline cut{pointAlong(line, from)};
  double along = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i)
  {
    along += (line[i] - line[i - 1]).norm();
    if (along > from && along < to) cut.push_back(line[i]);
  }
  cut.push_back(pointAlong(line, to));
  return cut;
}

std::string gridTeamMapName(std::size_t robot)
{
  return std::string(1, static_cast<char>('a' + robot));
}

GridTeamPlan planGridTeam(const World& world, int robots, double overlap, double radius,
                          const DriveScans& drive)
{
  if (robots < 2 || robots > 4)
    throw std::invalid_argument("grid team: grid-robots must be 2..4, got " +
                                std::to_string(robots));
  if (!(overlap >= 0.0 && overlap <= 0.9))
    throw std::invalid_argument("grid team: grid-overlap must be in [0, 0.9], got " +
                                std::to_string(overlap));
  if (!(radius > 0.0)) throw std::invalid_argument("grid team: the overlap radius must be > 0");
  Planner planner(world, robots, radius, drive);
  // A boundary's overlap depends on its neighbours' stretches too: a few sweeps settle them.
  const int sweeps = robots == 2 ? 1 : 3;
  for (int sweep = 0; sweep < sweeps; ++sweep)
    for (int b = 0; b + 1 < robots; ++b)
      planner.solveBoundary(static_cast<std::size_t>(b), overlap);
  GridTeamPlan plan;
  for (int r = 0; r < robots; ++r)
    plan.routes.push_back(planner.route(static_cast<std::size_t>(r)));
  for (int b = 0; b + 1 < robots; ++b)
    plan.neighbour_overlap.push_back(planner.pairOverlap(static_cast<std::size_t>(b)));
  return plan;
}

}  // namespace sim
}  // namespace wifi_map_merge
