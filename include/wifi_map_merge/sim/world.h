// Floor plans of the simulated worlds: wall segments with door gaps, the rooms and open areas
// between them, and the routes the simulated robots drive. ROS-free.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace wifi_map_merge
{
namespace sim
{
class Rng;

/// One straight wall segment; `texture` names its look (walls sharing a texture look alike).
struct Wall
{
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  int texture = 0;
  double length() const { return (b - a).norm(); }
};

struct Box
{
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
  bool contains(const Eigen::Vector2d& p, double margin = 0.0) const;
  double area() const { return (max - min).prod(); }
  Eigen::Vector2d center() const { return 0.5 * (min + max); }
};

/// A room reached through one door from an open area.
struct Room
{
  std::string name;
  Box box;
  Eigen::Vector2d door = Eigen::Vector2d::Zero();     ///< centre of the doorway
  Eigen::Vector2d outside = Eigen::Vector2d::Zero();  ///< the open-area point in front of it
  int style = 0;  ///< rooms of one style are furnished alike (perceptual aliasing)
};

using Polyline = std::vector<Eigen::Vector2d>;

/// A route a robot drives: for a grid robot, the map name it builds.
struct RobotRoute
{
  std::string map;
  Polyline waypoints;
};

struct RayHit
{
  double range = 0.0;
  int wall = -1;       ///< index into World::walls
  double along = 0.0;  ///< metres from the wall's first end point to the hit
};

class World
{
 public:
  std::string name;
  std::vector<Wall> walls;
  std::vector<Room> rooms;
  std::vector<Box> open_areas;          ///< corridors, hallways, halls
  Box bounds;                           ///< bounding box of all walls
  std::vector<RobotRoute> grid_routes;  ///< one per grid robot, not overlapping each other
  Polyline camera_route;                ///< overlaps the grid routes in part only
  std::vector<Polyline> survey_routes;  ///< cover the whole building (stop-and-scan surveys)

  /// Walls properly crossed by the segment from `from` to `to`.
  std::vector<int> wallsCrossed(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;
  bool lineOfSight(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;
  /// The first wall along a ray; false when none is nearer than max_range.
  bool castRay(const Eigen::Vector2d& origin, double angle, double max_range, RayHit* hit) const;
  /// Index of the room containing p, or -1.
  int roomAt(const Eigen::Vector2d& p) const;
  /// Places that look alike share a class: rooms of one style, stretches of open area.
  int lookAlikeClass(const Eigen::Vector2d& p) const;
  bool isFree(const Eigen::Vector2d& p) const;
  double freeArea() const;
  /// Uniform over rooms and open areas, at least `margin` from their boundary.
  Eigen::Vector2d randomFreePoint(Rng& rng, double margin) const;
};

/// "office", "two_wing", "hall"; throws std::invalid_argument naming the world otherwise.
World makeWorld(const std::string& name);
std::vector<std::string> worldNames();

/// Writes <dir>/<world>.pgm, <world>.yaml (map_server) and <world>_walls.csv (x0,y0,x1,y1).
void writeMapFiles(const World& world, const std::string& directory, double resolution = 0.05);

}  // namespace sim
}  // namespace wifi_map_merge
