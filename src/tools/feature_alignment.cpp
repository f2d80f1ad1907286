#include "wifi_map_merge/tools/feature_alignment.h"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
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

Keypoints detect(const cv::Mat& image, int features)
{
  Keypoints k;
  k.rows = image.rows;
  cv::ORB::create(features)->detectAndCompute(image, cv::noArray(), k.points, k.descriptors);
  return k;
}
}  // namespace

FeatureAlignment alignGridsByFeatures(const OccupancyGrid& first, const OccupancyGrid& second,
                                      const FeatureAlignmentOptions& o)
{
  checkGrid(first, "first");
  checkGrid(second, "second");
  FeatureAlignment result;
  const double resolution = first.resolution;
  const Keypoints a = detect(wallImage(first, 1.0), o.features);
  const Keypoints b = detect(wallImage(second, second.resolution / resolution), o.features);
  result.keypoints_first = a.points.size();
  result.keypoints_second = b.points.size();
  if (a.points.size() < 2 || b.points.size() < 2)
  {
    result.reason = "too few keypoints";
    return result;
  }
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_HAMMING).knnMatch(b.descriptors, a.descriptors, knn, 2);
  std::vector<cv::Point2f> from, to;
  for (const auto& pair : knn)
    if (pair.size() == 2 && pair[0].distance < o.ratio * pair[1].distance)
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
    result.pose = Pose2D{fit.at<double>(0, 2), fit.at<double>(1, 2),
                         std::atan2(fit.at<double>(1, 0), fit.at<double>(0, 0))};
  return result;
}

}  // namespace tools
}  // namespace wifi_map_merge
