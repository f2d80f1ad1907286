// Which camera images become appearance-graph vertices: the first one, then one whenever the
// robot moved or turned enough since the last keyframe, or when `interval` seconds passed.
// Without odometry only the interval applies (and, with interval 0, every image is taken).
// No ROS here.
#pragma once

#include <optional>
#include <string>

#include "wifi_map_merge/core/pose2.h"

namespace wifi_map_merge
{
namespace appearance
{
using ::wifi_map_merge::Pose2D;  // the package's one planar pose (core/pose2.h)

struct KeyframeOptions
{
  double distance = 0.5;  ///< metres moved since the last keyframe (<= 0: not used)
  double angle = 0.35;    ///< radians turned since the last keyframe (<= 0: not used)
  double interval = 5.0;  ///< seconds since the last keyframe (0: not used)
};

/// Throws std::invalid_argument naming the parameter (prefixed with `prefix`) to fix.
void validate(const KeyframeOptions& parameters, const std::string& prefix);

class KeyframeSelector
{
 public:
  explicit KeyframeSelector(const KeyframeOptions& parameters);
  /// True when the image at `stamp` (seen at `pose`, if known) is a keyframe; the selector
  /// then remembers it as the last keyframe. An image older than the last keyframe is refused.
  bool offer(double stamp, const std::optional<Pose2D>& pose);

 private:
  KeyframeOptions parameters_;
  bool has_last_ = false;
  double last_stamp_ = 0.0;
  std::optional<Pose2D> last_pose_;
};

/// Smallest signed difference of two angles, in (-pi, pi].
double angleDifference(double a, double b);

}  // namespace appearance
}  // namespace wifi_map_merge
