// The grid map from true poses: what the laser saw, in the grid map's own frame.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/sim/true_grid.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge::sim;
using Eigen::Vector2d;

namespace
{
double distanceToWalls(const World& world, const Vector2d& p)
{
  double nearest = 1e9;
  for (const Wall& wall : world.walls)
  {
    const Vector2d ab = wall.b - wall.a;
    const double t = std::clamp((p - wall.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    nearest = std::min(nearest, (wall.a + t * ab - p).norm());
  }
  return nearest;
}
}  // namespace

TEST(SimTrueGrid, OccupiedCellsAreWallsInTheMapsFrame)
{
  const fs::path dir =
      fs::temp_directory_path() / ("wmm_sim_true_grid_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  TeamOptions o;
  o.world = "office";
  o.seed = 8;
  o.grid_scans = 200;
  o.vertices = 10;
  const SimulatedTeam team = simulateTeam(o);
  writeTrueGridMaps(team, dir.string());
  const RobotRun& grid = team.robots.front();
  ASSERT_FALSE(grid.camera);
  ASSERT_GT(std::abs(grid.frame.theta), 1e-3) << "a rotated map frame makes the test stronger";

  const cv::Mat image = cv::imread((dir / "grid_a" / "map.pgm").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(image.empty());
  std::ifstream yaml(dir / "grid_a" / "map.yaml");
  std::string line;
  double resolution = 0.0, ox = 0.0, oy = 0.0;
  while (std::getline(yaml, line))
  {
    std::sscanf(line.c_str(), "resolution: %lf", &resolution);
    std::sscanf(line.c_str(), "origin: [%lf, %lf", &ox, &oy);
  }
  ASSERT_DOUBLE_EQ(resolution, 0.05);
  // The world position of a cell's centre, through the map frame.
  const auto world = [&](int row, int col)
  {
    const Vector2d in_map(ox + (col + 0.5) * resolution,
                          oy + (image.rows - 1 - row + 0.5) * resolution);
    return grid.frame.toWorld(in_map);
  };
  std::size_t occupied = 0, free = 0;
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c)
    {
      const int value = image.at<std::uint8_t>(r, c);
      ASSERT_TRUE(value == 0 || value == 205 || value == 254) << value;
      if (value == 0)
      {
        ++occupied;
        EXPECT_LT(distanceToWalls(team.world, world(r, c)), 0.75 * resolution) << r << "," << c;
      }
      free += value == 254;
    }
  EXPECT_GT(occupied, 1000u);
  EXPECT_GT(free, 10 * occupied);
  // A corridor point the robot drove past is free; a point outside the building is unknown.
  const auto valueAt = [&](const Vector2d& w)
  {
    const Vector2d m = grid.frame.toMap(w);
    const int col = static_cast<int>(std::floor((m.x() - ox) / resolution));
    const int row = image.rows - 1 - static_cast<int>(std::floor((m.y() - oy) / resolution));
    if (row < 0 || col < 0 || row >= image.rows || col >= image.cols) return 205;
    return static_cast<int>(image.at<std::uint8_t>(row, col));
  };
  EXPECT_EQ(valueAt({10.0, 5.0}), 254);
  EXPECT_EQ(valueAt({10.0, -0.6}), 205);
  fs::remove_all(dir);
}
