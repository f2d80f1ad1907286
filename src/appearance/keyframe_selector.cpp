#include "wifi_map_merge/appearance/keyframe_selector.h"

#include <cmath>
#include <stdexcept>

namespace wifi_map_merge
{
namespace appearance
{
void validate(const KeyframeOptions& p, const std::string& prefix)
{
  auto require = [&](bool ok, const std::string& name, const std::string& rule, double value)
  {
    if (!ok)
      throw std::invalid_argument("parameter " + prefix + name + " " + rule + ", got " +
                                  std::to_string(value));
  };
  require(std::isfinite(p.distance), "distance", "must be a finite number of metres", p.distance);
  require(std::isfinite(p.angle), "angle", "must be a finite number of radians", p.angle);
  require(std::isfinite(p.interval) && p.interval >= 0.0, "interval",
          "must be a finite number of seconds >= 0", p.interval);
}

double angleDifference(double a, double b)
{
  double difference = std::remainder(a - b, 2.0 * M_PI);
  if (difference <= -M_PI) difference += 2.0 * M_PI;
  return difference;
}

KeyframeSelector::KeyframeSelector(const KeyframeOptions& parameters) : parameters_(parameters) {}

bool KeyframeSelector::offer(double stamp, const std::optional<Pose2D>& pose)
{
  bool take = !has_last_;
  if (has_last_)
  {
    if (stamp < last_stamp_) return false;
    const bool uses_motion = parameters_.distance > 0.0 || parameters_.angle > 0.0;
    if (pose && last_pose_)
    {
      const double moved = std::hypot(pose->x - last_pose_->x, pose->y - last_pose_->y);
      const double turned = std::abs(angleDifference(pose->yaw, last_pose_->yaw));
      take = (parameters_.distance > 0.0 && moved >= parameters_.distance) ||
             (parameters_.angle > 0.0 && turned >= parameters_.angle);
    }
    else if (pose && uses_motion)
      take = true;  // the first image with odometry: motion is measured from here on
    if (parameters_.interval > 0.0 && stamp - last_stamp_ >= parameters_.interval) take = true;
    // No odometry and no interval: nothing else can decide, every image is a keyframe.
    if ((!pose || !uses_motion) && parameters_.interval <= 0.0) take = stamp > last_stamp_;
  }
  if (!take) return false;
  has_last_ = true;
  last_stamp_ = stamp;
  if (pose) last_pose_ = pose;
  return true;
}

}  // namespace appearance
}  // namespace wifi_map_merge
