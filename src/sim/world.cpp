// The three built-in floor plans and their robot routes, and plain 2D geometry on them.
#include "wifi_map_merge/sim/world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "wifi_map_merge/sim/rng.h"
#include "wifi_map_merge/sim/true_grid.h"

namespace wifi_map_merge
{
namespace sim
{
namespace
{
using Eigen::Vector2d;

constexpr double kDoorWidth = 1.0;
constexpr double kCorridorY0 = 4.0;  // corridors of office and wings span y in [4, 6]
constexpr double kCorridorY1 = 6.0;
constexpr double kBuildingDepth = 10.0;
constexpr double kRoomInset = 1.0;  // robots keep this far from room walls

double cross(const Vector2d& u, const Vector2d& v)
{
  return u.x() * v.y() - u.y() * v.x();
}

/// Adds the wall from a to b, leaving a door gap centred at each of `doors` (metres from a).
void addWall(World& world, const Vector2d& a, const Vector2d& b, int texture,
             std::vector<double> doors = {})
{
  const double length = (b - a).norm();
  const Vector2d direction = (b - a) / length;
  std::sort(doors.begin(), doors.end());
  double start = 0.0;
  for (const double door : doors)
  {
    const double end = door - 0.5 * kDoorWidth;
    if (end > start) world.walls.push_back({a + start * direction, a + end * direction, texture});
    start = door + 0.5 * kDoorWidth;
  }
  if (length > start) world.walls.push_back({a + start * direction, b, texture});
}

/// An office wing: a corridor along x at y in [4, 6] with `rooms_per_side` rooms south and
/// north of it, one door each. Textures repeat along the corridor so stretches look alike.
void addWing(World& world, double x0, double width, int rooms_per_side, const std::string& prefix,
             bool open_west, bool open_east)
{
  const double room_width = width / rooms_per_side;
  const double x1 = x0 + width;
  for (int i = 0; i < rooms_per_side; ++i)
  {
    const double rx0 = x0 + i * room_width;
    const double rx1 = rx0 + room_width;
    const double door_x = 0.5 * (rx0 + rx1);
    addWall(world, {rx0, 0.0}, {rx1, 0.0}, 30 + i % 2);
    addWall(world, {rx0, kBuildingDepth}, {rx1, kBuildingDepth}, 32 + i % 2);
    addWall(world, {rx0, kCorridorY0}, {rx1, kCorridorY0}, i % 3, {0.5 * room_width});
    addWall(world, {rx0, kCorridorY1}, {rx1, kCorridorY1}, 3 + i % 3, {0.5 * room_width});
    if (i > 0)
    {
      addWall(world, {rx0, 0.0}, {rx0, kCorridorY0}, 20 + i % 2);
      addWall(world, {rx0, kCorridorY1}, {rx0, kBuildingDepth}, 22 + i % 2);
    }
    const double corridor_y = 0.5 * (kCorridorY0 + kCorridorY1);
    world.rooms.push_back({prefix + "s" + std::to_string(i),
                           Box{{rx0, 0.0}, {rx1, kCorridorY0}},
                           {door_x, kCorridorY0},
                           {door_x, corridor_y},
                           i % 2});
    world.rooms.push_back({prefix + "n" + std::to_string(i),
                           Box{{rx0, kCorridorY1}, {rx1, kBuildingDepth}},
                           {door_x, kCorridorY1},
                           {door_x, corridor_y},
                           (i + 1) % 2});
  }
  for (const auto& [x, open] : {std::make_pair(x0, open_west), std::make_pair(x1, open_east)})
  {
    if (open)
    {
      addWall(world, {x, 0.0}, {x, kCorridorY0}, 10);
      addWall(world, {x, kCorridorY1}, {x, kBuildingDepth}, 10);
    }
    else
      addWall(world, {x, 0.0}, {x, kBuildingDepth}, 10);
  }
  world.open_areas.push_back(Box{{x0, kCorridorY0}, {x1, kCorridorY1}});
}

const Room& roomNamed(const World& world, const std::string& name)
{
  for (const Room& room : world.rooms)
    if (room.name == name) return room;
  throw std::logic_error("world " + world.name + " has no room " + name);
}

/// Door, a loop along the room's walls kept kRoomInset away from them, and back to the door.
void appendRoomLoop(const Room& room, Polyline& route)
{
  const bool door_on_max_y = std::abs(room.door.y() - room.box.max.y()) < 1e-9;
  const double near_y =
      door_on_max_y ? room.box.max.y() - kRoomInset : room.box.min.y() + kRoomInset;
  const double far_y =
      door_on_max_y ? room.box.min.y() + kRoomInset : room.box.max.y() - kRoomInset;
  const double left = room.box.min.x() + kRoomInset;
  const double right = room.box.max.x() - kRoomInset;
  const Vector2d inner(room.door.x(), near_y);
  route.push_back(room.outside);
  route.push_back(room.door);
  route.insert(route.end(),
               {inner, {left, near_y}, {left, far_y}, {right, far_y}, {right, near_y}});
  route.push_back(inner);
  route.push_back(room.door);
  route.push_back(room.outside);
}

/// Along the corridor from x_from to x_to, into each named room on the way.
Polyline corridorRoute(const World& world, double x_from, double x_to,
                       const std::vector<std::string>& room_names)
{
  std::vector<const Room*> rooms;
  for (const std::string& name : room_names) rooms.push_back(&roomNamed(world, name));
  const double sign = x_to >= x_from ? 1.0 : -1.0;
  std::stable_sort(rooms.begin(), rooms.end(),
                   [sign](const Room* a, const Room* b)
                   { return sign * a->outside.x() < sign * b->outside.x(); });
  const double corridor_y = 0.5 * (kCorridorY0 + kCorridorY1);
  Polyline route{{x_from, corridor_y}};
  for (const Room* room : rooms) appendRoomLoop(*room, route);
  route.push_back({x_to, corridor_y});
  return route;
}

Polyline concatenate(std::vector<Polyline> parts)
{
  Polyline all;
  for (const Polyline& part : parts) all.insert(all.end(), part.begin(), part.end());
  return all;
}

void finish(World& world)
{
  Vector2d low = Vector2d::Constant(std::numeric_limits<double>::max());
  Vector2d high = -low;
  for (const Wall& wall : world.walls)
  {
    low = low.cwiseMin(wall.a).cwiseMin(wall.b);
    high = high.cwiseMax(wall.a).cwiseMax(wall.b);
  }
  world.bounds = Box{low, high};
}

// A corridor 30 m x 2 m between ten 6 m x 4 m rooms: 300 m^2, as in the paper's Sec. V.
World makeOffice()
{
  World world;
  world.name = "office";
  addWing(world, 0.0, 30.0, 5, "", false, false);
  world.grid_routes.push_back(
      {"a", corridorRoute(world, 1.0, 19.0, {"s0", "n0", "s1", "n1", "s2"})});
  world.camera_route = corridorRoute(world, 12.0, 29.0, {"s2", "n3", "s3", "n4", "s4"});
  world.survey_routes = {corridorRoute(
      world, 1.0, 29.0, {"s0", "n0", "s1", "n1", "s2", "n2", "s3", "n3", "s4", "n4"})};
  finish(world);
  return world;
}

// Two 20 m x 10 m wings joined by a 10 m hallway that only the camera robot drives (Fig. 5).
World makeTwoWing()
{
  World world;
  world.name = "two_wing";
  addWing(world, 0.0, 20.0, 3, "a_", false, true);
  addWing(world, 30.0, 20.0, 3, "b_", true, false);
  for (int i = 0; i < 2; ++i)
  {
    const double x = 20.0 + 5.0 * i;
    addWall(world, {x, kCorridorY0}, {x + 5.0, kCorridorY0}, i % 3);
    addWall(world, {x, kCorridorY1}, {x + 5.0, kCorridorY1}, 3 + i % 3);
  }
  world.open_areas.push_back(Box{{20.0, kCorridorY0}, {30.0, kCorridorY1}});
  world.grid_routes.push_back(
      {"a", corridorRoute(world, 1.0, 19.0, {"a_s0", "a_n0", "a_s1", "a_n1"})});
  world.grid_routes.push_back(
      {"b", corridorRoute(world, 31.0, 49.0, {"b_s1", "b_n1", "b_s2", "b_n2"})});
  world.camera_route = concatenate({corridorRoute(world, 6.0, 20.0, {"a_n1", "a_s2"}),
                                    corridorRoute(world, 30.0, 45.0, {"b_s0", "b_n1"})});
  world.survey_routes = {
      corridorRoute(world, 1.0, 19.0, {"a_s0", "a_n0", "a_s1", "a_n1", "a_s2", "a_n2"}),
      corridorRoute(world, 21.0, 29.0, {}),
      corridorRoute(world, 31.0, 49.0, {"b_s0", "b_n0", "b_s1", "b_n1", "b_s2", "b_n2"})};
  finish(world);
  return world;
}

// One open 30 m x 20 m hall with a partition wall, a free-standing wall and a pillar.
World makeHall()
{
  World world;
  world.name = "hall";
  addWall(world, {0.0, 0.0}, {30.0, 0.0}, 30);
  addWall(world, {30.0, 0.0}, {30.0, 20.0}, 31);
  addWall(world, {30.0, 20.0}, {0.0, 20.0}, 30);
  addWall(world, {0.0, 20.0}, {0.0, 0.0}, 31);
  addWall(world, {15.0, 0.0}, {15.0, 8.0}, 20);
  addWall(world, {5.0, 14.0}, {12.0, 14.0}, 21);
  const Vector2d pillar(22.0, 10.0);
  const double half = 0.5;
  addWall(world, pillar + Vector2d(-half, -half), pillar + Vector2d(half, -half), 40);
  addWall(world, pillar + Vector2d(half, -half), pillar + Vector2d(half, half), 40);
  addWall(world, pillar + Vector2d(half, half), pillar + Vector2d(-half, half), 40);
  addWall(world, pillar + Vector2d(-half, half), pillar + Vector2d(-half, -half), 40);
  world.open_areas.push_back(Box{{0.0, 0.0}, {30.0, 20.0}});
  Polyline lawnmower;
  const std::vector<double> rows = {1.5, 4.0, 6.5, 9.0, 11.5, 16.5, 18.5};
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    const bool eastward = i % 2 == 0;
    lawnmower.push_back({eastward ? 1.5 : 13.5, rows[i]});
    lawnmower.push_back({eastward ? 13.5 : 1.5, rows[i]});
  }
  world.grid_routes.push_back({"a", lawnmower});
  world.camera_route = {{6.0, 6.0},  {6.0, 11.0}, {19.0, 11.0}, {19.0, 17.5}, {28.0, 17.5},
                        {28.0, 2.5}, {17.0, 2.5}, {17.0, 11.0}, {6.0, 11.0},  {6.0, 6.0}};
  Polyline east_columns;
  for (int i = 0; i < 7; ++i)
  {
    const double x = 17.0 + 2.0 * i;  // clear of the pillar at x in [21.5, 22.5]
    const bool northward = i % 2 == 0;
    east_columns.push_back({x, northward ? 1.5 : 18.5});
    east_columns.push_back({x, northward ? 18.5 : 1.5});
  }
  world.survey_routes = {lawnmower, east_columns};
  finish(world);
  return world;
}

}  // namespace

bool Box::contains(const Eigen::Vector2d& p, double margin) const
{
  return p.x() >= min.x() + margin && p.x() <= max.x() - margin && p.y() >= min.y() + margin &&
         p.y() <= max.y() - margin;
}

std::vector<int> World::wallsCrossed(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const
{
  std::vector<int> crossed;
  const Vector2d r = to - from;
  for (std::size_t i = 0; i < walls.size(); ++i)
  {
    const Vector2d s = walls[i].b - walls[i].a;
    const double denominator = cross(r, s);
    if (std::abs(denominator) < 1e-12) continue;  // parallel: grazing does not attenuate
    const Vector2d offset = walls[i].a - from;
    const double t = cross(offset, s) / denominator;
    const double u = cross(offset, r) / denominator;
    if (t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0) crossed.push_back(static_cast<int>(i));
  }
  return crossed;
}

bool World::lineOfSight(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const
{
  return wallsCrossed(from, to).empty();
}

bool World::castRay(const Eigen::Vector2d& origin, double angle, double max_range,
                    RayHit* hit) const
{
  const Vector2d direction(std::cos(angle), std::sin(angle));
  double best = max_range;
  int best_wall = -1;
  double best_along = 0.0;
  for (std::size_t i = 0; i < walls.size(); ++i)
  {
    const Vector2d s = walls[i].b - walls[i].a;
    const double denominator = cross(direction, s);
    if (std::abs(denominator) < 1e-12) continue;
    const Vector2d offset = walls[i].a - origin;
    const double t = cross(offset, s) / denominator;
    const double u = cross(offset, direction) / denominator;
    if (t > 1e-9 && t < best && u >= 0.0 && u <= 1.0)
    {
      best = t;
      best_wall = static_cast<int>(i);
      best_along = u * s.norm();
    }
  }
  if (best_wall < 0) return false;
  if (hit) *hit = RayHit{best, best_wall, best_along};
  return true;
}

int World::roomAt(const Eigen::Vector2d& p) const
{
  for (std::size_t i = 0; i < rooms.size(); ++i)
    if (rooms[i].box.contains(p)) return static_cast<int>(i);
  return -1;
}

int World::lookAlikeClass(const Eigen::Vector2d& p) const
{
  const int room = roomAt(p);
  if (room >= 0) return rooms[room].style;
  // Open areas: 6 m stretches whose wall textures repeat with period three (see addWing).
  const int cell = static_cast<int>(std::floor(p.x() / 6.0) + std::floor(p.y() / 6.0));
  return 100 + ((cell % 3) + 3) % 3;
}

bool World::isFree(const Eigen::Vector2d& p) const
{
  if (roomAt(p) >= 0) return true;
  for (const Box& area : open_areas)
    if (area.contains(p)) return true;
  return false;
}

double World::freeArea() const
{
  double area = 0.0;
  for (const Room& room : rooms) area += room.box.area();
  for (const Box& box : open_areas) area += box.area();
  return area;
}

Eigen::Vector2d World::randomFreePoint(Rng& rng, double margin) const
{
  std::vector<const Box*> boxes;
  for (const Room& room : rooms) boxes.push_back(&room.box);
  for (const Box& box : open_areas) boxes.push_back(&box);
  double pick = rng.uniform(0.0, freeArea());
  const Box* chosen = boxes.back();
  for (const Box* box : boxes)
  {
    if (pick < box->area())
    {
      chosen = box;
      break;
    }
    pick -= box->area();
  }
  const double mx = std::min(margin, 0.45 * (chosen->max.x() - chosen->min.x()));
  const double my = std::min(margin, 0.45 * (chosen->max.y() - chosen->min.y()));
  return {rng.uniform(chosen->min.x() + mx, chosen->max.x() - mx),
          rng.uniform(chosen->min.y() + my, chosen->max.y() - my)};
}

World makeWorld(const std::string& name)
{
  if (name == "office") return makeOffice();
  if (name == "two_wing") return makeTwoWing();
  if (name == "hall") return makeHall();
  throw std::invalid_argument("unknown world '" + name + "' (known: office, two_wing, hall)");
}

std::vector<std::string> worldNames()
{
  return {"office", "two_wing", "hall"};
}

void writeMapFiles(const World& world, const std::string& directory, double resolution)
{
  namespace fs = std::filesystem;
  fs::create_directories(directory);
  const double margin = 1.0;
  const Vector2d origin = world.bounds.min - Vector2d::Constant(margin);
  const Vector2d extent = world.bounds.max - world.bounds.min + Vector2d::Constant(2.0 * margin);
  const int cols = static_cast<int>(std::ceil(extent.x() / resolution));
  const int rows = static_cast<int>(std::ceil(extent.y() / resolution));
  // map_server convention: row 0 is the top (largest y); 254 free, 0 occupied, 205 unknown.
  cv::Mat image(rows, cols, CV_8UC1, cv::Scalar(205));
  const auto pixel = [&](const Vector2d& p)
  {
    return cv::Point(static_cast<int>(std::lround((p.x() - origin.x()) / resolution)),
                     rows - 1 - static_cast<int>(std::lround((p.y() - origin.y()) / resolution)));
  };
  std::vector<const Box*> boxes;
  for (const Room& room : world.rooms) boxes.push_back(&room.box);
  for (const Box& box : world.open_areas) boxes.push_back(&box);
  for (const Box* box : boxes)
    cv::rectangle(image, pixel(box->min), pixel(box->max), cv::Scalar(254), cv::FILLED);
  const int thickness = std::max(1, static_cast<int>(std::lround(0.1 / resolution)));
  for (const Wall& wall : world.walls)
    cv::line(image, pixel(wall.a), pixel(wall.b), cv::Scalar(0), thickness);
  writeMapServerFiles(gridFromTrinaryImage(image, resolution, origin, world.name), directory,
                      world.name);

  const std::string stem = (fs::path(directory) / world.name).string();
  char line[256];
  std::ofstream walls(stem + "_walls.csv");
  walls << "x0,y0,x1,y1\n";
  for (const Wall& wall : world.walls)
  {
    std::snprintf(line, sizeof line, "%.3f,%.3f,%.3f,%.3f\n", wall.a.x(), wall.a.y(), wall.b.x(),
                  wall.b.y());
    walls << line;
  }
  if (!walls.flush()) throw std::runtime_error(stem + "_walls.csv: cannot write");
}

}  // namespace sim
}  // namespace wifi_map_merge
