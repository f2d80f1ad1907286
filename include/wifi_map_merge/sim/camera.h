// A grayscale camera in the floor plan: a column raycaster that paints each wall with a
// procedural texture chosen by the wall's texture id, so SIFT finds features on walls, and
// walls sharing a texture (repeated corridors, alike rooms) give look-alike images. ROS-free.
#pragma once

#include <opencv2/core.hpp>

#include "wifi_map_merge/sim/trajectory.h"
#include "wifi_map_merge/sim/world.h"

namespace wifi_map_merge
{
namespace sim
{
class Rng;

struct CameraOptions
{
  int width = 320;
  int height = 240;
  double horizontal_fov = 70.0 * M_PI / 180.0;
  double mount_height = 1.0;  ///< metres above the floor
  double wall_height = 2.6;
  double max_range = 25.0;
  double pixel_noise = 2.0;  ///< gray levels
  double fx() const { return 0.5 * width / std::tan(0.5 * horizontal_fov); }
  double cx() const { return 0.5 * (width - 1); }
  double cy() const { return 0.5 * (height - 1); }
};

/// The image seen from `camera` (its pose in the world; it looks along the heading). CV_8UC1.
cv::Mat renderView(const World& world, const Pose2& camera, const CameraOptions& params, Rng& rng);

/// Gray level of a wall texture at `along` metres from the wall's first end and `up` metres
/// above the floor.
double wallTexture(int texture, double along, double up);

}  // namespace sim
}  // namespace wifi_map_merge
