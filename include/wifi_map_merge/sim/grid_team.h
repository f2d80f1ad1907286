// Teams of several grid robots that share a chosen amount of ground: the world's survey tour
// (the whole building) cut into one stretch per robot, neighbouring stretches extended into
// each other (or kept apart) until the robots' scans overlap as asked. ROS-free.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "wifi_map_merge/sim/world.h"

namespace wifi_map_merge
{
namespace sim
{
/// The overlap of two robots: the larger of the two shares "scans of one within `radius` of a
/// scan of the other" (the share of the robot that covered less ground). 0 when either is empty.
double scanOverlap(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                   double radius);

/// The part of `line` between `from` and `to` metres along it (clamped to its length).
Polyline cutPolyline(const Polyline& line, double from, double to);

/// The scan positions (world frame) of robot `robot` driving `route`; must give the same
/// positions for the same arguments (the caller draws with a copy of a fixed generator).
using DriveScans =
    std::function<std::vector<Eigen::Vector2d>(std::size_t robot, const Polyline& route)>;

struct GridTeamPlan
{
  std::vector<Polyline> routes;           ///< one per robot, in tour order
  std::vector<double> neighbour_overlap;  ///< measured, robots i and i + 1
};

/// Cuts the survey tour of `world` into `robots` stretches (2..4) whose neighbours overlap by
/// `overlap` (in [0, 0.9]) as scanOverlap measures it on `drive`'s scans: each boundary's shared
/// length is searched by bisection (a negative length is a gap). 0 means no scan within
/// `radius` of the neighbour's. Throws std::invalid_argument naming a wrong value.
GridTeamPlan planGridTeam(const World& world, int robots, double overlap, double radius,
                          const DriveScans& drive);

/// The names of the grid maps of a team of `robots`: a, b, c, d.
std::string gridTeamMapName(std::size_t robot);

}  // namespace sim
}  // namespace wifi_map_merge
