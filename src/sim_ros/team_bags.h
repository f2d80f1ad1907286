// Writes one rosbag per robot of a simulated team (standard messages plus the package's
// WifiScan), the camera frames as files and the true poses. No ROS header here, so that
// `wmm simulate` (src/tools/cmd_simulate.cpp) compiles without ROS; the ROS code is in
// team_bags.cpp (library wmm_sim_ros). Topics and frames: docs/sim.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wifi_map_merge/sim/camera.h"
#include "wifi_map_merge/sim/sensors.h"
#include "wifi_map_merge/sim/team.h"

namespace wifi_map_merge
{
namespace sim_ros
{
/// Where a sensor sits on the robot: base_link -> sensor.
struct Mount
{
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double yaw = 0.0;
};

struct BagOptions
{
  double sensor_rate_hz = 10.0;  ///< laser, odometry and tf
  double camera_rate_hz = 1.0;   ///< images and camera info
  sim::LaserOptions laser;
  sim::OdometryOptions odometry;
  sim::CameraOptions camera;
  Mount laser_mount{0.2, 0.0, 0.3, 0.0};
  /// The camera looks along the robot's heading; z is CameraOptions::mount_height.
  Mount camera_mount{0.1, 0.0, 1.0, 0.0};
  /// Also write the camera frames to DIR/camera/ and the views at the vertices to
  /// DIR/appearance_<name>/images/<id>.png.
  bool write_images = true;

  /// Throws std::invalid_argument naming the option to fix.
  void validate() const;
};

/// What one robot's bag holds, for the summary line and the tests.
struct BagSummary
{
  std::string robot;
  std::string path;
  std::size_t laser_scans = 0;
  std::size_t odometry = 0;
  std::size_t wifi_scans = 0;
  std::size_t images = 0;
};

/// Writes DIR/bags/<robot>.bag for every robot of `team`, DIR/truth/poses_<robot>.csv
/// (stamp,x,y,theta,odom_x,odom_y,odom_theta at the sensor rate: the true base_link pose in
/// the world and the odometry's estimate in <robot>/odom) and, with write_images, the camera
/// files of docs/sim.md. The same team, options and seed give the same bytes.
std::vector<BagSummary> writeTeamBags(const sim::SimulatedTeam& team, const BagOptions& options,
                                      std::uint64_t seed, const std::string& directory);

/// Namespace and frame prefix of a robot: grid_robot for grid map a, grid_robot_<map> for
/// the others, camera_robot for the camera robot.
std::string robotNamespace(const sim::RobotRun& robot);

}  // namespace sim_ros
}  // namespace wifi_map_merge
