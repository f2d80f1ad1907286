// Procedural camera images for tests and the benchmark: no data files. A world is a long wall
// of random textured shapes (circles, boxes, triangles, lines, letters on smooth noise); a view
// is a camera-sized crop of it at a horizontal offset, warped by a small random perspective
// change (the viewpoint shift between frames), with brightness change and pixel noise.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

namespace wifi_map_merge
{
namespace appearance
{
class SyntheticWorld
{
 public:
  explicit SyntheticWorld(std::uint32_t seed, int width = 2400, int height = 400);
  /// BGR view of `size` whose left edge is at `x` (0 .. maxOffset()); `view_seed` draws the
  /// perspective jitter (up to `jitter` pixels per corner), brightness and noise.
  cv::Mat view(double x, std::uint32_t view_seed, cv::Size size = cv::Size(320, 240),
               double jitter = 10.0) const;
  double maxOffset(cv::Size size = cv::Size(320, 240)) const;
  /// `count` views moving right by `step` pixels per frame, from `start`.
  std::vector<cv::Mat> sequence(int count, double step, double start = 0.0,
                                std::uint32_t view_seed = 1) const;

 private:
  cv::Mat canvas_;
};

/// A long camera route for the benchmark: passes along a series of worlds, every third pass
/// revisiting an earlier world (loop closures), rendered frame by frame to bound memory.
class SyntheticRoute
{
 public:
  explicit SyntheticRoute(std::uint32_t seed, double step = 30.0);
  cv::Mat frame(std::size_t index);
  /// The world a frame shows (frames of the same world may share features; others should not).
  std::uint32_t worldOf(std::size_t index) const;

 private:
  struct Pass
  {
    std::uint32_t world;
    double start;
  };
  const Pass& passOf(std::size_t index, std::size_t* frame_in_pass) const;
  const SyntheticWorld& world(std::uint32_t id);

  std::uint32_t seed_;
  double step_;
  std::size_t frames_per_pass_;
  mutable std::vector<Pass> passes_;
  std::map<std::uint32_t, std::unique_ptr<SyntheticWorld>> worlds_;
};

}  // namespace appearance
}  // namespace wifi_map_merge
