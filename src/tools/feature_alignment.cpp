#include "wifi_map_merge/tools/feature_alignment.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <stdexcept>
#include <vector>

namespace wifi_map_merge
{
namespace tools
{
namespace
{
/// The grid as an image for keypoints: walls black on white, image row 0 the grid's last row.
/// Unknown is drawn as free: where one robot's view ends is not a feature of the building.
/// Walls are thickened and blurred a little so FAST finds corners on 1-cell lines.
cv::Mat wallImage(const OccupancyGrid& grid, double scale)
{
  cv::Mat image(grid.height, grid.width, CV_8UC1, cv::Scalar(255));
  for (int row = 0; row < grid.height; ++row)
    for (int col = 0; col < grid.width; ++col)
      if (grid.at(col, row) >= 100.0 * kOccupiedThresh)
        image.at<std::uint8_t>(grid.height - 1 - row, col) = 0;
  if (std::abs(scale - 1.0) > 1e-9)
    cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::erode(image, image, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  cv::GaussianBlur(image, image, cv::Size(5, 5), 1.0);
  return image;
}

/// A keypoint of an image of `grid` drawn at `resolution` per pixel, in the grid's frame.
cv::Point2f toFrame(const OccupancyGrid& grid, double resolution, int image_rows,
                    const cv::Point2f& pixel)
{
  const double lx = (pixel.x + 0.5) * resolution;
  const double ly = (image_rows - 1 - pixel.y + 0.5) * resolution;
  const double c = std::cos(grid.origin_yaw), s = std::sin(grid.origin_yaw);
  return {static_cast<float>(grid.origin.x() + c * lx - s * ly),
          static_cast<float>(grid.origin.y() + s * lx + c * ly)};
}

void checkGrid(const OccupancyGrid& grid, const char* which)
{
  const std::string why = grid.check();
  if (!why.empty())
    throw std::invalid_argument(std::string("feature alignment: ") + which + " grid '" + grid.name +
                                "': " + why);
}

struct Keypoints
{
  std::vector<cv::KeyPoint> points;
  cv::Mat descriptors;
  int rows = 0;
};

/// ORB finds one corner again at several pyramid levels; many keypoints on one spot let
/// RANSAC prefer a fit that shrinks a map onto that spot. One keypoint (the strongest) per
/// `bucket` pixels.
std::vector<cv::KeyPoint> oncePerSpot(std::vector<cv::KeyPoint> points, int bucket)
{
  std::sort(points.begin(), points.end(),
            [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  std::set<std::pair<int, int>> taken;
  std::vector<cv::KeyPoint> kept;
  for (const cv::KeyPoint& k : points)
    if (taken.insert({static_cast<int>(k.pt.x) / bucket, static_cast<int>(k.pt.y) / bucket}).second)
      kept.push_back(k);
  return kept;
}

Keypoints detect(const cv::Mat& image, int features, int bucket)
{
  Keypoints k;
  k.rows = image.rows;
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(features);
  orb->detect(image, k.points);
  k.points = oncePerSpot(std::move(k.points), bucket);
  orb->compute(image, k.points, k.descriptors);
  return k;
}
/// sigma^2 (J'J)^-1 of the rigid pose over the inliers, sigma from their residuals but never
/// below a cell's quantisation (identical images would claim certainty).
Eigen::Matrix3d rigidCovariance(const Pose2D& pose, const std::vector<cv::Point2f>& from,
                                const std::vector<cv::Point2f>& to,
                                const std::vector<std::uint8_t>& inliers, double resolution)
{
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  double squared = 0.0;
  std::size_t n = 0;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  for (std::size_t i = 0; i < from.size(); ++i)
  {
    if (!inliers[i]) continue;
    const Eigen::Vector2d p(from[i].x, from[i].y);
    squared += (pose.apply(p) - Eigen::Vector2d(to[i].x, to[i].y)).squaredNorm();
    Eigen::Matrix<double, 2, 3> jacobian;
    jacobian << 1.0, 0.0, -s * p.x() - c * p.y(), 0.0, 1.0, c * p.x() - s * p.y();
    normal += jacobian.transpose() * jacobian;
    ++n;
  }
  const double floor = resolution * resolution / 12.0;
  const double variance = std::max(floor, n > 2 ? squared / (2.0 * n - 3.0) : floor);
  return variance * normal.inverse();
}
}  // namespace

FeatureAlignment alignGridsByFeatures(const OccupancyGrid& first, const OccupancyGrid& second,
                                      const FeatureAlignmentOptions& o)
{
  checkGrid(first, "first");
  checkGrid(second, "second");
  FeatureAlignment result;
  const double resolution = first.resolution;
  const Keypoints a = detect(wallImage(first, 1.0), o.features, o.spot_cells);
  const Keypoints b =
      detect(wallImage(second, second.resolution / resolution), o.features, o.spot_cells);
  result.keypoints_first = a.points.size();
  result.keypoints_second = b.points.size();
  if (a.points.size() < 2 || b.points.size() < 2)
  {
    result.reason = "too few keypoints";
    return result;
  }
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_HAMMING).knnMatch(b.descriptors, a.descriptors, knn, 2);
  // Mutual: the first grid's keypoint must also prefer this one (no spot matched twice).
  std::vector<cv::DMatch> back;
  cv::BFMatcher(cv::NORM_HAMMING).match(a.descriptors, b.descriptors, back);
  std::vector<cv::Point2f> from, to;
  for (const auto& pair : knn)
    if (pair.size() == 2 && pair[0].distance < o.ratio * pair[1].distance &&
        back[pair[0].trainIdx].trainIdx == pair[0].queryIdx)
    {
      from.push_back(toFrame(second, resolution, b.rows, b.points[pair[0].queryIdx].pt));
      to.push_back(toFrame(first, resolution, a.rows, a.points[pair[0].trainIdx].pt));
    }
  result.matches = from.size();
  if (from.size() < 3)
  {
    result.reason = "too few matches (" + std::to_string(from.size()) + ")";
    return result;
  }
  std::vector<std::uint8_t> inlier_mask;
  const cv::Mat fit = cv::estimateAffinePartial2D(from, to, inlier_mask, cv::RANSAC,
                                                  o.ransac_cells * resolution, 2000, 0.99, 10);
  for (const std::uint8_t in : inlier_mask) result.inliers += in ? 1 : 0;
  result.confidence = result.inliers / (8.0 + 0.3 * static_cast<double>(result.matches));
  if (fit.empty())
  {
    result.reason = "no consistent fit";
    return result;
  }
  const double scale = std::hypot(fit.at<double>(0, 0), fit.at<double>(1, 0));
  if (result.inliers < o.min_inliers || result.confidence < o.min_confidence)
    result.reason = "too few inliers (" + std::to_string(result.inliers) + " of " +
                    std::to_string(result.matches) + " matches, confidence " +
                    std::to_string(result.confidence) + ")";
  else if (std::abs(scale - 1.0) > o.max_scale_error)
    result.reason = "the fit scales the map by " + std::to_string(scale);
  else
  {
    result.pose = Pose2D{fit.at<double>(0, 2), fit.at<double>(1, 2),
                         std::atan2(fit.at<double>(1, 0), fit.at<double>(0, 0))};
    result.covariance = rigidCovariance(*result.pose, from, to, inlier_mask, resolution);
  }
  return result;
}

std::vector<MapTransform> alignGridMapsByFeatures(std::vector<OccupancyGrid> grids,
                                                  const std::string& root,
                                                  const FeatureAlignmentOptions& options)
{
  std::sort(grids.begin(), grids.end(),
            [](const OccupancyGrid& a, const OccupancyGrid& b) { return a.name < b.name; });
  for (std::size_t i = 1; i < grids.size(); ++i)
    if (grids[i].name == grids[i - 1].name)
      throw std::invalid_argument("feature alignment: two grids are named '" + grids[i].name + "'");
  if (grids.empty()) return {};
  const auto root_it = root.empty()
                           ? grids.begin()
                           : std::find_if(grids.begin(), grids.end(),
                                          [&](const OccupancyGrid& g) { return g.name == root; });
  if (root_it == grids.end())
    throw std::invalid_argument("feature alignment: root '" + root + "' is not a grid map");
  std::iter_swap(grids.begin(), root_it);
  std::vector<const OccupancyGrid*> attached = {&grids.front()};
  std::vector<const OccupancyGrid*> waiting;
  for (std::size_t i = 1; i < grids.size(); ++i) waiting.push_back(&grids[i]);
  std::vector<MapTransform> rows;
  // Each round attaches the waiting grid with the most confident pair to an attached one.
  while (!waiting.empty())
  {
    std::size_t best_waiting = 0;
    MapTransform best;
    double best_confidence = -1.0;
    for (std::size_t w = 0; w < waiting.size(); ++w)
      for (const OccupancyGrid* parent : attached)
      {
        const FeatureAlignment pair = alignGridsByFeatures(*parent, *waiting[w], options);
        if (!pair.pose || pair.confidence <= best_confidence) continue;
        best_confidence = pair.confidence;
        best_waiting = w;
        best = MapTransform{waiting[w]->name, parent->name, *pair.pose,
                            pair.confidence / (1.0 + pair.confidence), pair.covariance};
      }
    if (best_confidence < 0.0) break;
    rows.push_back(best);
    attached.push_back(waiting[best_waiting]);
    waiting.erase(waiting.begin() + static_cast<std::ptrdiff_t>(best_waiting));
  }
  for (const OccupancyGrid* grid : waiting) rows.push_back(MapTransform{grid->name, "", {}, 0.0});
  std::sort(rows.begin(), rows.end(),
            [](const MapTransform& a, const MapTransform& b) { return a.map < b.map; });
  return rows;
}

}  // namespace tools
}  // namespace wifi_map_merge
