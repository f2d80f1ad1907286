#include "wifi_map_merge/sim/sensors.h"

#include <limits>

#include "wifi_map_merge/core/pose2.h"
#include "wifi_map_merge/sim/rng.h"

namespace wifi_map_merge
{
namespace sim
{

std::vector<float> simulateLaser(const World& world, const Pose2& laser, const LaserOptions& params,
                                 Rng& rng)
{
  std::vector<float> ranges;
  ranges.reserve(params.beams);
  for (int i = 0; i < params.beams; ++i)
  {
    const double angle = laser.heading + params.angle_min + i * params.angleIncrement();
    RayHit hit;
    // Draw the noise for every beam so one beam's outcome does not shift the others'.
    const double noise = rng.normal(0.0, params.range_sigma);
    if (!world.castRay(laser.position, angle, params.range_max, &hit))
    {
      ranges.push_back(std::numeric_limits<float>::infinity());
      continue;
    }
    const double range = std::max(params.range_min, hit.range + noise);
    ranges.push_back(range > params.range_max ? std::numeric_limits<float>::infinity()
                                              : static_cast<float>(range));
  }
  return ranges;
}

WheelOdometry::WheelOdometry(const Pose2& start, const OdometryOptions& params, Rng& rng)
    : params_(params), previous_truth_(start), estimate_(start)
{
  scale_ = 1.0 + rng.normal(0.0, params.scale_error);
  bias_ = rng.normal(0.0, params.heading_bias);
}

const Pose2& WheelOdometry::update(const Pose2& truth, Rng& rng)
{
  // The true increment in the previous body frame, then noise proportional to it.
  const Eigen::Vector2d delta = truth.position - previous_truth_.position;
  const double c = std::cos(previous_truth_.heading), s = std::sin(previous_truth_.heading);
  const Eigen::Vector2d body(c * delta.x() + s * delta.y(), -s * delta.x() + c * delta.y());
  const double turn = wrapAngle(truth.heading - previous_truth_.heading);
  const double distance = body.norm();
  const double measured_turn = turn + bias_ * distance +
                               rng.normal(0.0, params_.rotation_noise * std::abs(turn) +
                                                   params_.rotation_per_metre * distance);
  const Eigen::Vector2d measured =
      body * scale_ * (1.0 + rng.normal(0.0, params_.translation_noise));
  const double ce = std::cos(estimate_.heading), se = std::sin(estimate_.heading);
  estimate_.position +=
      Eigen::Vector2d(ce * measured.x() - se * measured.y(), se * measured.x() + ce * measured.y());
  estimate_.heading = wrapAngle(estimate_.heading + measured_turn);
  previous_truth_ = truth;
  return estimate_;
}

Pose2 mountedPose(const Pose2& base, double x, double y, double yaw)
{
  const double c = std::cos(base.heading), s = std::sin(base.heading);
  Pose2 pose;
  pose.position = base.position + Eigen::Vector2d(c * x - s * y, s * x + c * y);
  pose.heading = wrapAngle(base.heading + yaw);
  return pose;
}

}  // namespace sim
}  // namespace wifi_map_merge
