// Physics of the simulated sensors: laser ranges against the floor plan, odometry drift, and
// images whose SIFT features match where places are the same.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/features2d.hpp>

#include "wifi_map_merge/sim/camera.h"
#include "wifi_map_merge/sim/rng.h"
#include "wifi_map_merge/sim/sensors.h"
#include "wifi_map_merge/sim/world.h"

using namespace wifi_map_merge::sim;
using Eigen::Vector2d;

namespace
{
/// Matches of Lowe's ratio test between the SIFT features of two images.
int siftMatches(const cv::Mat& a, const cv::Mat& b)
{
  const cv::Ptr<cv::SIFT> sift = cv::SIFT::create();
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  sift->detectAndCompute(a, cv::noArray(), ka, da);
  sift->detectAndCompute(b, cv::noArray(), kb, db);
  if (da.empty() || db.empty()) return 0;
  cv::BFMatcher matcher(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(da, db, knn, 2);
  int good = 0;
  for (const auto& m : knn)
    if (m.size() == 2 && m[0].distance < 0.7 * m[1].distance) ++good;
  return good;
}

cv::Mat view(const World& world, double x, double y, double heading, std::uint64_t seed)
{
  Rng rng(seed);
  return renderView(world, Pose2{{x, y}, heading}, CameraOptions{}, rng);
}
}  // namespace

TEST(SimLaser, RangesMatchTheFloorPlan)
{
  const World office = makeWorld("office");
  LaserOptions params;
  params.range_sigma = 0.0;
  Rng rng(1);
  // In the corridor (y in [4, 6]) looking along +x from x = 10.5: the side walls are 1 m away.
  const Pose2 laser{{10.5, 5.0}, 0.0};
  const std::vector<float> ranges = simulateLaser(office, laser, params, rng);
  ASSERT_EQ(ranges.size(), 541u);
  const auto beam = [&](double angle)
  {
    return static_cast<std::size_t>(
        std::lround((angle - params.angle_min) / params.angleIncrement()));
  };
  EXPECT_NEAR(ranges[beam(0.0)], 19.5, 1e-4) << "the end wall at x = 30 is 19.5 m away";
  EXPECT_NEAR(ranges[beam(M_PI / 2)], 1.0, 1e-4);
  EXPECT_NEAR(ranges[beam(-M_PI / 2)], 1.0, 1e-4);
  EXPECT_NEAR(ranges[beam(M_PI / 4)], std::sqrt(2.0), 1e-3);
  // Through the door of room n1 (door at x = 9, y = 6; room up to y = 10): 5 m to its far wall.
  const Pose2 at_door{{9.0, 5.0}, 0.0};
  EXPECT_NEAR(simulateLaser(office, at_door, params, rng)[beam(M_PI / 2)], 5.0, 1e-4);
  // Every finite range ends on a wall: the point lies on a wall segment.
  for (std::size_t i = 0; i < ranges.size(); ++i)
  {
    if (!std::isfinite(ranges[i])) continue;
    const double angle = params.angle_min + i * params.angleIncrement();
    const Vector2d end = laser.position + ranges[i] * Vector2d(std::cos(angle), std::sin(angle));
    double nearest = 1e9;
    for (const Wall& wall : office.walls)
    {
      const Vector2d ab = wall.b - wall.a;
      const double t = std::clamp((end - wall.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      nearest = std::min(nearest, (wall.a + t * ab - end).norm());
    }
    EXPECT_LT(nearest, 1e-3) << "beam " << i;
  }
}

TEST(SimLaser, NoiseAndMaximumRange)
{
  const World hall = makeWorld("hall");
  LaserOptions params;
  params.range_max = 5.0;
  Rng rng(2);
  const std::vector<float> ranges = simulateLaser(hall, Pose2{{10.0, 10.0}, 0.0}, params, rng);
  int infinite = 0;
  for (const float r : ranges) infinite += std::isinf(r) ? 1 : 0;
  EXPECT_GT(infinite, 300) << "most of an open hall is beyond 5 m";
  params.range_max = 40.0;
  LaserOptions exact = params;
  exact.range_sigma = 0.0;
  Rng a(3), b(3);
  const auto noisy = simulateLaser(hall, Pose2{{10.0, 10.0}, 0.3}, params, a);
  const auto clean = simulateLaser(hall, Pose2{{10.0, 10.0}, 0.3}, exact, b);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < noisy.size(); ++i) sum_sq += std::pow(noisy[i] - clean[i], 2);
  const double sigma = std::sqrt(sum_sq / noisy.size());
  EXPECT_GT(sigma, 0.5 * params.range_sigma);
  EXPECT_LT(sigma, 2.0 * params.range_sigma);
}

TEST(SimOdometry, DriftsSlowlyFromTheTruth)
{
  const World office = makeWorld("office");
  const Path path(office.camera_route);
  Rng rng(4);
  WheelOdometry odometry(path.at(0.0), OdometryOptions{}, rng);
  double worst_step = 0.0;
  Pose2 previous_estimate = odometry.estimate();
  Pose2 previous_truth = path.at(0.0);
  for (double s = 0.05; s <= path.length(); s += 0.05)
  {
    const Pose2 truth = path.at(s);
    const Pose2& estimate = odometry.update(truth, rng);
    const double true_step = (truth.position - previous_truth.position).norm();
    const double odom_step = (estimate.position - previous_estimate.position).norm();
    worst_step = std::max(worst_step, std::abs(odom_step - true_step));
    previous_estimate = estimate;
    previous_truth = truth;
  }
  const double error = (odometry.estimate().position - path.at(path.length()).position).norm();
  EXPECT_GT(error, 0.01) << "odometry that never drifts is not wheel odometry";
  EXPECT_LT(error, 0.15 * path.length());
  EXPECT_LT(worst_step, 0.01) << "each 5 cm step is measured to within a centimetre";
}

TEST(SimCamera, SamePlaceMatchesDifferentPlacesDoNot)
{
  const World office = makeWorld("office");
  // In room s1 (x in [6, 12], y in [0, 4]) looking at its south wall, twice with small moves.
  const cv::Mat here = view(office, 9.0, 3.0, -M_PI / 2, 1);
  const cv::Mat again = view(office, 9.1, 2.9, -M_PI / 2 + 0.03, 2);
  // Room n3 (x in [18, 24], y in [6, 10]) looking at its east wall: another place.
  const cv::Mat elsewhere = view(office, 21.0, 8.0, 0.0, 3);
  const int same = siftMatches(here, again);
  const int different = siftMatches(here, elsewhere);
  EXPECT_GE(same, 40) << "different places: " << different;
  EXPECT_LE(different, 20) << "same place: " << same;
  EXPECT_GT(same, 4 * std::max(different, 1));
}

TEST(SimCamera, RepeatedCorridorsLookAlike)
{
  const World office = makeWorld("office");
  // Corridor wall segments repeat their textures every three rooms (18 m): looking at the
  // south corridor wall from x = 4.5 and from x = 22.5 shows the same wall.
  const cv::Mat first = view(office, 4.5, 5.5, -M_PI / 2, 4);
  const cv::Mat repeated = view(office, 22.5, 5.5, -M_PI / 2, 5);
  const cv::Mat other = view(office, 10.5, 5.5, -M_PI / 2, 6);
  const int alias = siftMatches(first, repeated);
  const int distinct = siftMatches(first, other);
  EXPECT_GE(alias, 20) << "distinct stretch: " << distinct;
  EXPECT_GT(alias, 3 * std::max(distinct, 1));
}

TEST(SimCamera, SameSeedSameImage)
{
  const World hall = makeWorld("hall");
  const cv::Mat a = view(hall, 10.0, 10.0, 1.0, 7);
  const cv::Mat b = view(hall, 10.0, 10.0, 1.0, 7);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_L1), 0.0);
  const cv::Mat c = view(hall, 10.0, 10.0, 1.0, 8);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0) << "pixel noise follows the seed";
}
