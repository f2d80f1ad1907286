// Known answers for the binary-split clustering of scan positions.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "wifi_map_merge/core/clustering.h"

using namespace wifi_map_merge;

namespace
{
std::vector<Eigen::Vector2d> blob(const Eigen::Vector2d& centre, double radius, int count,
                                  unsigned seed)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> u(-radius, radius);
  std::vector<Eigen::Vector2d> points;
  while (static_cast<int>(points.size()) < count)
  {
    const Eigen::Vector2d offset(u(random), u(random));
    if (offset.norm() <= radius) points.push_back(centre + offset);
  }
  return points;
}
}  // namespace

TEST(Clustering, PartitionsThePointsWithCentroidsAtTheMembersMean)
{
  auto points = blob({0, 0}, 5.0, 300, 1);
  const auto clusters = binarySplitClustering(points, {1.0, 3, 0});
  std::vector<int> seen(points.size(), 0);
  for (const auto& c : clusters)
  {
    ASSERT_FALSE(c.members.empty());
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto m : c.members)
    {
      ++seen[m];
      mean += points[m];
    }
    mean /= static_cast<double>(c.members.size());
    EXPECT_NEAR((mean - c.centroid).norm(), 0.0, 1e-9);
  }
  for (const int s : seen) EXPECT_EQ(s, 1);
}

TEST(Clustering, SplitsOnlyWhatIsWiderThanDmaxAndKeepsHalvesOfAtLeastSmin)
{
  auto points = blob({0, 0}, 5.0, 300, 2);
  const ClusteringOptions params{1.0, 3, 0};
  const auto clusters = binarySplitClustering(points, params);
  EXPECT_GT(clusters.size(), 20u);  // a 10 m disc in ~1 m pieces
  for (const auto& c : clusters)
    EXPECT_GE(c.members.size(), params.min_size) << "a split left a half below s_min";
  // A larger s_min keeps clusters larger; a larger d_max splits less.
  EXPECT_LT(binarySplitClustering(points, {1.0, 20, 0}).size(), clusters.size());
  EXPECT_LT(binarySplitClustering(points, {3.0, 3, 0}).size(), clusters.size());
}

TEST(Clustering, ATightBlobStaysOneClusterAndSeparateBlobsNeverMix)
{
  const auto tight = blob({3, 3}, 0.4, 50, 3);
  EXPECT_EQ(binarySplitClustering(tight, {1.0, 3, 0}).size(), 1u);

  auto points = blob({0, 0}, 0.3, 40, 4);
  const auto far = blob({30, 0}, 0.3, 40, 5);
  points.insert(points.end(), far.begin(), far.end());
  const auto clusters = binarySplitClustering(points, {1.0, 3, 0});
  ASSERT_EQ(clusters.size(), 2u);
  for (const auto& c : clusters)
  {
    std::set<bool> sides;
    for (const auto m : c.members) sides.insert(points[m].x() > 15.0);
    EXPECT_EQ(sides.size(), 1u);
  }
}

TEST(Clustering, RefusesParametersOutOfRange)
{
  const auto points = blob({0, 0}, 1.0, 10, 6);
  EXPECT_THROW(binarySplitClustering(points, {0.0, 3, 0}), std::invalid_argument);
  EXPECT_THROW(binarySplitClustering(points, {1.0, 0, 0}), std::invalid_argument);
}

// spatialOrder: every index once, and near points near: a walk back and forth along a
// corridor (a log that revisits every place ten times) comes out with each 5 m stretch's scans
// in one window of the order, at most a leaf (32 points) wider at each end than their count,
// where in log order they span nearly the whole log.
TEST(SpatialOrder, EveryPointOnceAndEachPlaceInOneWindow)
{
  std::vector<Eigen::Vector2d> walk;
  for (int pass = 0; pass < 10; ++pass)
    for (int i = 0; i < 500; ++i)
      walk.emplace_back(pass % 2 ? 100.0 - 0.2 * i : 0.2 * i, 0.1 * (pass % 3));
  const std::vector<int> order = wifi_map_merge::spatialOrder(walk);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], static_cast<int>(i));
  auto windowOfStretch = [&](const std::vector<int>& rows, int stretch, int& count)
  {
    int first = -1, last = -1;
    count = 0;
    for (int k = 0; k < static_cast<int>(rows.size()); ++k)
      if (static_cast<int>(walk[static_cast<std::size_t>(rows[k])].x() / 5.0) == stretch)
      {
        if (first < 0) first = k;
        last = k;
        ++count;
      }
    return last - first + 1;
  };
  std::vector<int> log_order(walk.size());
  std::iota(log_order.begin(), log_order.end(), 0);
  for (int stretch = 1; stretch < 19; ++stretch)
  {
    int count = 0;
    EXPECT_GT(windowOfStretch(log_order, stretch, count), 4000);
    EXPECT_LE(windowOfStretch(order, stretch, count), count + 64) << "stretch " << stretch;
  }
  EXPECT_TRUE(wifi_map_merge::spatialOrder({}).empty());
}
