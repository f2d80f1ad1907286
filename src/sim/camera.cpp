#include "wifi_map_merge/sim/camera.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "wifi_map_merge/sim/rng.h"

namespace wifi_map_merge
{
namespace sim
{
namespace
{
std::uint64_t mix(std::uint64_t x)
{
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// A repeatable number in [0, 1) for a texture and an integer cell.
double cellNoise(int texture, long u, long v, int layer)
{
  std::uint64_t h =
      mix(static_cast<std::uint64_t>(texture) * 0x9e3779b97f4a7c15ULL + 0x632be59bd9b4e019ULL);
  h = mix(h ^ static_cast<std::uint64_t>(u + 0x10000));
  h = mix(h ^ (static_cast<std::uint64_t>(v + 0x10000) << 20) ^ static_cast<std::uint64_t>(layer));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

constexpr double kPanelWidth = 0.8;  // posters and panels sit on a 0.8 m grid along a wall
constexpr double kMinTile = 0.06;    // poster mosaics have tiles of 6..14 cm
constexpr double kTileRange = 0.08;
}  // namespace

double wallTexture(int texture, double along, double up)
{
  const double base = 90.0 + 80.0 * cellNoise(texture, 0, 0, 0);
  const long panel = static_cast<long>(std::floor(along / kPanelWidth));
  const double in_panel = along - panel * kPanelWidth;
  // Skirting board and a darker band near the ceiling: structure every wall shares.
  if (up < 0.12) return 40.0;
  if (up > 2.3) return base * 0.7;
  // About half the panels carry a poster: a mosaic of random tiles with sharp corners.
  if (cellNoise(texture, panel, 0, 1) < 0.55 && in_panel > 0.1 && in_panel < kPanelWidth - 0.1 &&
      up > 0.9 && up < 1.9)
  {
    // Each poster has its own tile size, so posters differ in scale as well as in pattern.
    const double tile = kMinTile + kTileRange * cellNoise(texture, panel, 0, 3);
    const long u = static_cast<long>(std::floor(in_panel / tile));
    const long v = static_cast<long>(std::floor(up / tile));
    return 20.0 + 215.0 * cellNoise(texture * 7919 + static_cast<int>(panel), u, v, 2);
  }
  // Door-frame-like vertical stripes between panels.
  if (in_panel < 0.04) return base * 0.55;
  return base;
}

cv::Mat renderView(const World& world, const Pose2& camera, const CameraOptions& params, Rng& rng)
{
  cv::Mat image(params.height, params.width, CV_8UC1);
  const double fx = params.fx();
  for (int column = 0; column < params.width; ++column)
  {
    // Image columns run left to right, that is from +angle to -angle about the heading.
    const double offset = std::atan2(params.cx() - column, fx);
    RayHit hit;
    const bool has_wall =
        world.castRay(camera.position, camera.heading + offset, params.max_range, &hit);
    const double depth = has_wall ? hit.range * std::cos(offset) : params.max_range;
    const double shade = 1.0 / (1.0 + 0.04 * depth);
    for (int row = 0; row < params.height; ++row)
    {
      // The height of the wall point this pixel sees; floor below 0, ceiling above wall_height.
      const double up = params.mount_height + (params.cy() - row) * depth / fx;
      double value;
      if (up < 0.0 || !has_wall)
        value = row > params.cy() ? 70.0 : 215.0;
      else if (up > params.wall_height)
        value = 215.0;
      else
        value = wallTexture(world.walls[hit.wall].texture, hit.along, up) * (0.45 + 0.55 * shade);
      value += rng.normal(0.0, params.pixel_noise);
      image.at<std::uint8_t>(row, column) =
          static_cast<std::uint8_t>(std::clamp(value, 0.0, 255.0));
    }
  }
  return image;
}

}  // namespace sim
}  // namespace wifi_map_merge
