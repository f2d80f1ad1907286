#include "wifi_map_merge/core/clustering.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace wifi_map_merge
{
namespace
{
Eigen::Vector2d centroidOf(const std::vector<Eigen::Vector2d>& points,
                           const std::vector<std::size_t>& members)
{
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const std::size_t i : members) sum += points[i];
  return sum / static_cast<double>(std::max<std::size_t>(members.size(), 1));
}

/// k-means with k = 2 on the members (OpenCV's), returning the two halves.
std::pair<std::vector<std::size_t>, std::vector<std::size_t>> bisect(
    const std::vector<Eigen::Vector2d>& points, const std::vector<std::size_t>& members)
{
  cv::Mat samples(static_cast<int>(members.size()), 2, CV_32F);
  for (int row = 0; row < samples.rows; ++row)
  {
    samples.at<float>(row, 0) = static_cast<float>(points[members[row]].x());
    samples.at<float>(row, 1) = static_cast<float>(points[members[row]].y());
  }
  cv::Mat labels;
  cv::kmeans(samples, 2, labels,
             cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-4), 3,
             cv::KMEANS_PP_CENTERS);
  std::pair<std::vector<std::size_t>, std::vector<std::size_t>> halves;
  for (int row = 0; row < samples.rows; ++row)
    (labels.at<int>(row) == 0 ? halves.first : halves.second).push_back(members[row]);
  return halves;
}
}  // namespace

double clusterDiameter(const std::vector<Eigen::Vector2d>& points,
                       const std::vector<std::size_t>& members)
{
  // The diameter is attained between convex-hull vertices: O(n log n + h^2), not O(n^2).
  std::vector<cv::Point2f> cloud;
  cloud.reserve(members.size());
  for (const std::size_t i : members)
    cloud.emplace_back(static_cast<float>(points[i].x()), static_cast<float>(points[i].y()));
  std::vector<cv::Point2f> hull;
  if (cloud.size() > 3)
    cv::convexHull(cloud, hull);
  else
    hull = cloud;
  double largest = 0.0;
  for (std::size_t a = 0; a < hull.size(); ++a)
    for (std::size_t b = a + 1; b < hull.size(); ++b)
    {
      const cv::Point2f d = hull[a] - hull[b];
      largest = std::max(largest, static_cast<double>(d.dot(d)));
    }
  return std::sqrt(largest);
}

std::vector<PositionCluster> binarySplitClustering(const std::vector<Eigen::Vector2d>& points,
                                                   const ClusteringOptions& params)
{
  if (!(params.max_diameter > 0.0))
    throw std::invalid_argument("clustering: max_diameter (d_max) must be > 0");
  if (params.min_size == 0)
    throw std::invalid_argument("clustering: min_size (s_min) must be >= 1");

  std::vector<PositionCluster> finished;
  if (points.empty()) return finished;
  cv::setRNGSeed(static_cast<int>(params.seed));

  // The paper splits the cluster of largest distortion first; since every branch is split
  // until its own stopping rule holds, the order does not change the result, so a plain
  // work list suffices.
  std::vector<std::vector<std::size_t>> pending(1);
  pending[0].resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) pending[0][i] = i;

  while (!pending.empty())
  {
    std::vector<std::size_t> members = std::move(pending.back());
    pending.pop_back();
    if (members.size() >= 2 * params.min_size &&
        clusterDiameter(points, members) > params.max_diameter)
    {
      auto halves = bisect(points, members);
      if (halves.first.size() >= params.min_size && halves.second.size() >= params.min_size)
      {
        pending.push_back(std::move(halves.first));
        pending.push_back(std::move(halves.second));
        continue;
      }
    }
    std::sort(members.begin(), members.end());
    finished.push_back(PositionCluster{centroidOf(points, members), std::move(members)});
  }
  // Deterministic order: by first member.
  std::sort(finished.begin(), finished.end(),
            [](const PositionCluster& a, const PositionCluster& b)
            { return a.members[0] < b.members[0]; });
  return finished;
}

std::vector<int> spatialOrder(const std::vector<Eigen::Vector2d>& points)
{
  std::vector<int> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  // An explicit stack of ranges: a log of a corridor walked end to end is deep recursion.
  std::vector<std::pair<std::size_t, std::size_t>> ranges{{0, order.size()}};
  constexpr std::size_t kLeaf = 32;
  while (!ranges.empty())
  {
    const auto [begin, end] = ranges.back();
    ranges.pop_back();
    if (end - begin <= kLeaf) continue;
    Eigen::Vector2d low = points[static_cast<std::size_t>(order[begin])], high = low;
    for (std::size_t i = begin; i < end; ++i)
    {
      low = low.cwiseMin(points[static_cast<std::size_t>(order[i])]);
      high = high.cwiseMax(points[static_cast<std::size_t>(order[i])]);
    }
    const int axis = high.x() - low.x() >= high.y() - low.y() ? 0 : 1;
    const std::size_t middle = begin + (end - begin) / 2;
    std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(begin),
                     order.begin() + static_cast<std::ptrdiff_t>(middle),
                     order.begin() + static_cast<std::ptrdiff_t>(end),
                     [&](int a, int b)
                     {
                       const double pa = points[static_cast<std::size_t>(a)][axis];
                       const double pb = points[static_cast<std::size_t>(b)][axis];
                       return pa < pb || (pa == pb && a < b);
                     });
    ranges.push_back({begin, middle});
    ranges.push_back({middle, end});
  }
  return order;
}

}  // namespace wifi_map_merge
