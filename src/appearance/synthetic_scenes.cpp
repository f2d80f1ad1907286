#include "wifi_map_merge/appearance/synthetic_scenes.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <string>

namespace wifi_map_merge
{
namespace appearance
{
namespace
{
cv::Scalar randomColour(cv::RNG& rng)
{
  return cv::Scalar(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
}

void drawRandomShape(cv::Mat& canvas, cv::RNG& rng)
{
  const cv::Point centre(rng.uniform(0, canvas.cols), rng.uniform(0, canvas.rows));
  const cv::Scalar colour = randomColour(rng);
  switch (rng.uniform(0, 5))
  {
    case 0:
      cv::circle(canvas, centre, rng.uniform(2, 14), colour, rng.uniform(0, 2) ? -1 : 2,
                 cv::LINE_AA);
      break;
    case 1:
    {
      const cv::RotatedRect box(centre, cv::Size2f(rng.uniform(4, 28), rng.uniform(4, 28)),
                                rng.uniform(0.f, 180.f));
      cv::Point2f corners[4];
      box.points(corners);
      std::vector<cv::Point> polygon(corners, corners + 4);
      cv::fillConvexPoly(canvas, polygon, colour, cv::LINE_AA);
      break;
    }
    case 2:
    {
      std::vector<cv::Point> triangle;
      for (int i = 0; i < 3; ++i)
        triangle.push_back(centre + cv::Point(rng.uniform(-14, 15), rng.uniform(-14, 15)));
      cv::fillConvexPoly(canvas, triangle, colour, cv::LINE_AA);
      break;
    }
    case 3:
      cv::line(canvas, centre, centre + cv::Point(rng.uniform(-25, 26), rng.uniform(-25, 26)),
               colour, rng.uniform(1, 4), cv::LINE_AA);
      break;
    default:
    {
      const std::string letter(1, static_cast<char>('A' + rng.uniform(0, 26)));
      cv::putText(canvas, letter, centre, cv::FONT_HERSHEY_SIMPLEX, rng.uniform(0.3, 1.0), colour,
                  rng.uniform(1, 3), cv::LINE_AA);
    }
  }
}
}  // namespace

SyntheticWorld::SyntheticWorld(std::uint32_t seed, int width, int height)
{
  cv::RNG rng(0x9e3779b9u ^ seed);
  cv::Mat coarse(height / 16 + 2, width / 16 + 2, CV_8UC3);
  rng.fill(coarse, cv::RNG::UNIFORM, 60, 200);
  cv::resize(coarse, canvas_, cv::Size(width, height), 0, 0, cv::INTER_CUBIC);
  const int shapes = width * height / 250;
  for (int i = 0; i < shapes; ++i) drawRandomShape(canvas_, rng);
  cv::GaussianBlur(canvas_, canvas_, cv::Size(3, 3), 0.8);
}

double SyntheticWorld::maxOffset(cv::Size size) const
{
  return std::max(0.0, canvas_.cols - size.width - 20.0);
}

cv::Mat SyntheticWorld::view(double x, std::uint32_t view_seed, cv::Size size, double jitter) const
{
  cv::RNG rng(0x85ebca6bu ^ (view_seed * 2654435761u) ^ static_cast<std::uint32_t>(x * 7.0));
  const double top = std::max(0.0, (canvas_.rows - size.height) / 2.0);
  const std::vector<cv::Point2f> output = {{0.f, 0.f},
                                           {float(size.width), 0.f},
                                           {float(size.width), float(size.height)},
                                           {0.f, float(size.height)}};
  std::vector<cv::Point2f> source;
  for (const cv::Point2f& corner : output)
    source.emplace_back(float(x + 10.0 + corner.x + rng.uniform(-jitter, jitter)),
                        float(top + corner.y + rng.uniform(-jitter, jitter)));
  cv::Mat warped;
  cv::warpPerspective(canvas_, warped, cv::getPerspectiveTransform(output, source), size,
                      cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT);
  cv::Mat noisy;
  warped.convertTo(noisy, CV_16SC3, rng.uniform(0.9, 1.1), rng.uniform(-10.0, 10.0));
  cv::Mat noise(size, CV_16SC3);
  rng.fill(noise, cv::RNG::NORMAL, 0, 3);
  noisy += noise;
  cv::Mat view;
  noisy.convertTo(view, CV_8UC3);
  return view;
}

std::vector<cv::Mat> SyntheticWorld::sequence(int count, double step, double start,
                                              std::uint32_t view_seed) const
{
  std::vector<cv::Mat> frames;
  for (int i = 0; i < count; ++i)
    frames.push_back(view(std::min(start + i * step, maxOffset()), view_seed + i));
  return frames;
}

SyntheticRoute::SyntheticRoute(std::uint32_t seed, double step)
    : seed_(seed),
      step_(step),
      frames_per_pass_(static_cast<std::size_t>(SyntheticWorld(0, 2400, 16).maxOffset() / step) + 1)
{
}

const SyntheticRoute::Pass& SyntheticRoute::passOf(std::size_t index,
                                                   std::size_t* frame_in_pass) const
{
  const std::size_t pass = index / frames_per_pass_;
  *frame_in_pass = index % frames_per_pass_;
  while (passes_.size() <= pass)
  {
    const std::uint32_t number = static_cast<std::uint32_t>(passes_.size());
    const std::uint32_t new_worlds = number - number / 3;  // new-world passes before this one
    if (number % 3 == 2)  // revisit one of the last two new worlds, half a step aside
      passes_.push_back(Pass{seed_ * 1000u + new_worlds - 1 - (number / 3) % 2, step_ / 2.0});
    else
      passes_.push_back(Pass{seed_ * 1000u + new_worlds, 0.0});
  }
  return passes_[pass];
}

std::uint32_t SyntheticRoute::worldOf(std::size_t index) const
{
  std::size_t frame_in_pass = 0;
  return passOf(index, &frame_in_pass).world;
}

const SyntheticWorld& SyntheticRoute::world(std::uint32_t id)
{
  auto& slot = worlds_[id];
  if (!slot) slot = std::make_unique<SyntheticWorld>(id);
  return *slot;
}

cv::Mat SyntheticRoute::frame(std::size_t index)
{
  std::size_t frame_in_pass = 0;
  const Pass pass = passOf(index, &frame_in_pass);
  const SyntheticWorld& shown = world(pass.world);
  return shown.view(std::min(pass.start + frame_in_pass * step_, shown.maxOffset()),
                    static_cast<std::uint32_t>(index) + 1);
}

}  // namespace appearance
}  // namespace wifi_map_merge
