#include "wifi_map_merge/sim/true_grid.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "wifi_map_merge/core/occupancy_grid.h"

namespace wifi_map_merge
{
namespace sim
{
namespace
{
struct Beam
{
  Eigen::Vector2d from;  ///< map frame
  Eigen::Vector2d to;
  bool hit = false;  ///< false: no wall within range, `to` is at the maximum range
};
}  // namespace

void writeTrueGridMap(const World& world, const RobotRun& robot, const TrueGridOptions& o,
                      const std::string& folder)
{
  if (o.resolution <= 0.0 || o.spacing <= 0.0)
    throw std::invalid_argument("true grid map: resolution and spacing must be > 0");
  if (robot.stamps.empty())
    throw std::invalid_argument("true grid map: robot " + robot.name + " has no scan");
  // The drive between the first and the last WiFi scan, one sweep every `spacing` metres.
  const double first = (robot.stamps.front() - robot.start_stamp) * robot.speed;
  const double last = (robot.stamps.back() - robot.start_stamp) * robot.speed;
  std::vector<Beam> beams;
  Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::max()), high = -low;
  for (double s = first; s <= last + 1e-9; s += o.spacing)
  {
    const Pose2 pose = robot.path.at(s);
    const Eigen::Vector2d origin = robot.frame.toMap(pose.position);
    for (int i = 0; i < o.laser.beams; ++i)
    {
      const double angle = pose.heading + o.laser.angle_min + i * o.laser.angleIncrement();
      RayHit hit;
      const bool found = world.castRay(pose.position, angle, o.laser.range_max, &hit);
      const double range = found ? hit.range : o.laser.range_max;
      const Eigen::Vector2d end =
          pose.position + range * Eigen::Vector2d(std::cos(angle), std::sin(angle));
      beams.push_back({origin, robot.frame.toMap(end), found});
      low = low.cwiseMin(origin).cwiseMin(beams.back().to);
      high = high.cwiseMax(origin).cwiseMax(beams.back().to);
    }
  }
  const Eigen::Vector2d map_origin = low - Eigen::Vector2d::Constant(0.5);
  const int cols = static_cast<int>(std::ceil((high.x() - map_origin.x() + 0.5) / o.resolution));
  const int rows = static_cast<int>(std::ceil((high.y() - map_origin.y() + 0.5) / o.resolution));
  // map_server convention: row 0 is the top (largest y).
  cv::Mat image(rows, cols, CV_8UC1, cv::Scalar(205));
  const auto pixel = [&](const Eigen::Vector2d& p)
  {
    return cv::Point(
        static_cast<int>(std::floor((p.x() - map_origin.x()) / o.resolution)),
        rows - 1 - static_cast<int>(std::floor((p.y() - map_origin.y()) / o.resolution)));
  };
  // Free along every beam first, then the end points of beams that hit, so walls stay walls.
  for (const Beam& b : beams)
    cv::line(image, pixel(b.from), pixel(b.to), cv::Scalar(254), 1, cv::LINE_8);
  for (const Beam& b : beams)
    if (b.hit) image.at<std::uint8_t>(pixel(b.to)) = 0;

  OccupancyGrid grid;
  grid.name = robot.name;
  grid.frame = robot.name;
  grid.width = cols;
  grid.height = rows;
  grid.resolution = o.resolution;
  // Millimetres, as the yaml always carried it (the cells stay where they were drawn).
  grid.origin = (map_origin * 1000.0).array().round() / 1000.0;
  grid.cells.resize(static_cast<std::size_t>(cols) * rows);
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col)
    {
      const std::uint8_t pixel = image.at<std::uint8_t>(rows - 1 - row, col);
      grid.cells[static_cast<std::size_t>(row) * cols + col] =
          pixel == 0 ? 100 : (pixel == 254 ? 0 : -1);
    }
  std::filesystem::create_directories(folder);
  writeMapServerFiles(grid, folder);
}

void writeTrueGridMaps(const SimulatedTeam& team, const std::string& directory,
                       const TrueGridOptions& options)
{
  for (const RobotRun& robot : team.robots)
    if (!robot.camera)
      writeTrueGridMap(team.world, robot, options,
                       (std::filesystem::path(directory) / ("grid_" + robot.name)).string());
}

}  // namespace sim
}  // namespace wifi_map_merge
