// The image-feature baseline (m-explore's way): known transforms recovered, strangers refused.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "wifi_map_merge/tools/feature_alignment.h"

using namespace wifi_map_merge;
using wifi_map_merge::tools::alignGridsByFeatures;

namespace
{
/// A 20 m x 15 m floor at 5 cm: outer walls, random inner walls and furniture (a floor
/// without clutter repeats itself and no matcher could tell its places apart).
OccupancyGrid randomFloor(unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> col(20, 380), row(20, 280), size(6, 40);
  cv::Mat image(300, 400, CV_8SC1, cv::Scalar(0));
  cv::rectangle(image, {10, 10}, {390, 290}, cv::Scalar(100), 2);
  for (int i = 0; i < 10; ++i)
  {
    const cv::Point a(col(rng), row(rng));
    const cv::Point b = i % 2 ? cv::Point(a.x, row(rng)) : cv::Point(col(rng), a.y);
    cv::line(image, a, b, cv::Scalar(100), 2);
  }
  for (int i = 0; i < 25; ++i)
  {
    const cv::Point a(col(rng), row(rng));
    cv::rectangle(image, a, a + cv::Point(size(rng), size(rng) / 2), cv::Scalar(100), 1);
  }
  OccupancyGrid grid;
  grid.name = "floor" + std::to_string(seed);
  grid.width = image.cols;
  grid.height = image.rows;
  grid.resolution = 0.05;
  grid.origin = {-3.0, 2.0};
  grid.cells.assign(static_cast<std::size_t>(grid.width) * grid.height, -1);
  for (int r = 0; r < grid.height; ++r)
    for (int c = 0; c < grid.width; ++c)
      if (r >= 10 && r <= 290 && c >= 10 && c <= 390)
        grid.cells[static_cast<std::size_t>(r) * grid.width + c] = image.at<std::int8_t>(r, c);
  return grid;
}

/// What a robot whose frame is `pose` in `grid`'s frame would have mapped of the part
/// of `grid` within `keep` (first's frame, x range).
OccupancyGrid seenFrom(const OccupancyGrid& grid, const Pose2D& pose, double keep_min_x = -1e9,
                       double keep_max_x = 1e9)
{
  OccupancyGrid seen;
  seen.name = "seen";
  seen.resolution = grid.resolution;
  seen.width = seen.height = 600;
  seen.origin = {-15.0, -15.0};
  seen.cells.assign(static_cast<std::size_t>(seen.width) * seen.height, -1);
  const Eigen::Vector2d centre =
      inverse(pose).apply(grid.cellCentre(grid.width / 2, grid.height / 2));
  seen.origin += centre;
  for (int r = 0; r < seen.height; ++r)
    for (int c = 0; c < seen.width; ++c)
    {
      const Eigen::Vector2d p = pose.apply(seen.cellCentre(c, r));
      const int gc = static_cast<int>(std::floor((p.x() - grid.origin.x()) / grid.resolution));
      const int gr = static_cast<int>(std::floor((p.y() - grid.origin.y()) / grid.resolution));
      if (gc < 0 || gr < 0 || gc >= grid.width || gr >= grid.height) continue;
      if (p.x() < keep_min_x || p.x() > keep_max_x) continue;
      seen.cells[static_cast<std::size_t>(r) * seen.width + c] = grid.at(gc, gr);
    }
  return seen;
}
}  // namespace

TEST(FeatureAlignment, RecoversAKnownRotationAndTranslation)
{
  const OccupancyGrid first = randomFloor(1);
  const Pose2D truth{4.2, -2.5, 0.6};
  const auto result = alignGridsByFeatures(first, seenFrom(first, truth));
  ASSERT_TRUE(result.pose) << result.reason;
  EXPECT_NEAR(result.pose->x, truth.x, 0.1);
  EXPECT_NEAR(result.pose->y, truth.y, 0.1);
  EXPECT_NEAR(result.pose->yaw, truth.yaw, 0.5 * M_PI / 180.0);
  EXPECT_GE(result.inliers, 12u);
  EXPECT_GE(result.confidence, 1.0);
}

TEST(FeatureAlignment, RecoversAPartialViewTurnedHalfway)
{
  const OccupancyGrid first = randomFloor(2);
  const Pose2D truth{-6.0, 3.0, -2.8};
  // The second robot saw only the east 60 % of the floor.
  const auto result = alignGridsByFeatures(first, seenFrom(first, truth, 4.6, 1e9));
  ASSERT_TRUE(result.pose) << result.reason;
  EXPECT_NEAR(result.pose->x, truth.x, 0.1);
  EXPECT_NEAR(result.pose->y, truth.y, 0.1);
  EXPECT_NEAR(wrapAngle(result.pose->yaw - truth.yaw), 0.0, 0.5 * M_PI / 180.0);
}

TEST(FeatureAlignment, RefusesTwoDifferentFloors)
{
  const auto result = alignGridsByFeatures(randomFloor(3), seenFrom(randomFloor(4), {1, 2, 0.3}));
  EXPECT_FALSE(result.pose) << "inliers " << result.inliers << " of " << result.matches;
  EXPECT_FALSE(result.reason.empty());
}

TEST(FeatureAlignment, RefusesAMalformedGridNamingIt)
{
  OccupancyGrid bad = randomFloor(5);
  bad.name = "broken";
  bad.cells.pop_back();
  try
  {
    alignGridsByFeatures(randomFloor(5), bad);
    FAIL() << "a grid with a missing cell was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("second grid 'broken'"), std::string::npos) << e.what();
  }
}
