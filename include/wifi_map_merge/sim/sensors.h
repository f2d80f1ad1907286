// Simulated robot sensors in a floor plan: a 2D laser scanner and wheel odometry with drift.
// ROS-free; src/sim_ros turns their output into messages.
#pragma once

#include <cmath>
#include <vector>

#include "wifi_map_merge/sim/trajectory.h"
#include "wifi_map_merge/sim/world.h"

namespace wifi_map_merge
{
namespace sim
{
class Rng;

struct LaserOptions
{
  double angle_min = -0.75 * M_PI;  ///< a 270-degree field, as common indoor scanners have
  double angle_max = 0.75 * M_PI;
  int beams = 541;  ///< 0.5 degree apart
  double range_min = 0.05;
  double range_max = 20.0;
  double range_sigma = 0.01;  ///< metres
  double angleIncrement() const { return (angle_max - angle_min) / (beams - 1); }
};

/// Ranges of one sweep from `laser` (the scanner's pose in the world); +inf where no wall lies
/// within range_max (REP 117).
std::vector<float> simulateLaser(const World& world, const Pose2& laser, const LaserOptions& params,
                                 Rng& rng);

struct OdometryOptions
{
  double translation_noise = 0.02;    ///< relative sigma of each translation increment
  double rotation_noise = 0.02;       ///< relative sigma of each rotation increment
  double rotation_per_metre = 0.005;  ///< rotation sigma (rad) per metre of an increment (slip)
  double scale_error = 0.01;          ///< systematic wheel-radius error (fraction)
  double heading_bias = 0.002;        ///< systematic rad per metre (unequal wheels)
};

/// Integrates noisy increments of the true motion: the estimate drifts without bound as real
/// wheel odometry does.
class WheelOdometry
{
 public:
  WheelOdometry(const Pose2& start, const OdometryOptions& params, Rng& rng);
  /// Moves the estimate by the motion from the previous true pose to `truth`; returns it.
  const Pose2& update(const Pose2& truth, Rng& rng);
  const Pose2& estimate() const { return estimate_; }

 private:
  OdometryOptions params_;
  Pose2 previous_truth_;
  Pose2 estimate_;  ///< in the odom frame, which starts at the robot's start pose
  double scale_ = 1.0;
  double bias_ = 0.0;
};

/// The pose of a sensor mounted at (x, y, yaw) on a robot at `base`.
Pose2 mountedPose(const Pose2& base, double x, double y, double yaw);

}  // namespace sim
}  // namespace wifi_map_merge
