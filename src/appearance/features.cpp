#include "wifi_map_merge/appearance/features.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace wifi_map_merge
{
namespace appearance
{
GeometricModel parseGeometricModel(const std::string& text, const std::string& parameter)
{
  if (text == "fundamental") return GeometricModel::kFundamental;
  if (text == "homography") return GeometricModel::kHomography;
  throw std::invalid_argument("parameter " + parameter +
                              " must be 'fundamental' or 'homography', got '" + text + "'");
}

std::string toString(GeometricModel model)
{
  return model == GeometricModel::kFundamental ? "fundamental" : "homography";
}

namespace
{
void require(bool ok, const std::string& parameter, const std::string& rule, double value)
{
  if (!ok)
    throw std::invalid_argument("parameter " + parameter + " " + rule + ", got " +
                                std::to_string(value));
}

cv::Mat toGrey(const cv::Mat& image)
{
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, image.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return grey;
}

std::size_t minimalSample(GeometricModel model)
{
  return model == GeometricModel::kFundamental ? 8 : 4;
}
}  // namespace

void validate(const ImageFeatureOptions& p, const std::string& prefix)
{
  require(p.max_features >= 10, prefix + "max_features", "must be >= 10", p.max_features);
  require(p.contrast_threshold > 0.0, prefix + "contrast_threshold", "must be > 0",
          p.contrast_threshold);
  require(p.ratio > 0.0 && p.ratio < 1.0, prefix + "ratio", "must be in (0, 1)", p.ratio);
  require(p.ransac_threshold > 0.0, prefix + "ransac_threshold", "must be > 0 pixels",
          p.ransac_threshold);
  require(p.ransac_confidence > 0.0 && p.ransac_confidence < 1.0, prefix + "ransac_confidence",
          "must be in (0, 1)", p.ransac_confidence);
}

FeatureExtractor::FeatureExtractor(const ImageFeatureOptions& parameters)
    : sift_(cv::SIFT::create(parameters.max_features, 3, parameters.contrast_threshold, 10.0, 1.6,
                             CV_8U))
{
}

ImageFeatures FeatureExtractor::extract(const cv::Mat& image) const
{
  std::vector<cv::KeyPoint> keypoints;
  ImageFeatures features;
  sift_->detectAndCompute(toGrey(image), cv::noArray(), keypoints, features.descriptors);
  features.points.reserve(keypoints.size());
  for (const cv::KeyPoint& keypoint : keypoints) features.points.push_back(keypoint.pt);
  return features;
}

SimilarityMeasure::SimilarityMeasure(const ImageFeatureOptions& parameters)
    : parameters_(parameters)
{
}

std::vector<cv::DMatch> SimilarityMeasure::ratioMatches(const ImageFeatures& a,
                                                        const ImageFeatures& b) const
{
  if (a.size() < 2 || b.size() < 2) return {};
  cv::Mat query, train;
  a.descriptors.convertTo(query, CV_32F);
  b.descriptors.convertTo(train, CV_32F);
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(cv::NORM_L2).knnMatch(query, train, knn, 2);

  // Ratio test, then one match per feature of `b`: in repeated patterns several features of
  // `a` pass the test against the same feature of `b`, and counting all of them would inflate
  // the similarity.
  std::vector<int> best_for_train(b.size(), -1);
  std::vector<cv::DMatch> kept;
  for (const auto& pair : knn)
  {
    if (pair.size() < 2 || pair[0].distance >= parameters_.ratio * pair[1].distance) continue;
    const cv::DMatch& match = pair[0];
    int& slot = best_for_train[match.trainIdx];
    if (slot < 0)
    {
      slot = static_cast<int>(kept.size());
      kept.push_back(match);
    }
    else if (match.distance < kept[slot].distance)
      kept[slot] = match;
  }
  return kept;
}

int SimilarityMeasure::sharedFeatures(const ImageFeatures& a, const ImageFeatures& b) const
{
  const std::vector<cv::DMatch> matches = ratioMatches(a, b);
  if (matches.size() < minimalSample(parameters_.model)) return 0;
  std::vector<cv::Point2f> from, to;
  for (const cv::DMatch& match : matches)
  {
    from.push_back(a.points[match.queryIdx]);
    to.push_back(b.points[match.trainIdx]);
  }
  cv::Mat inliers;
  if (parameters_.model == GeometricModel::kFundamental)
    cv::findFundamentalMat(from, to, cv::FM_RANSAC, parameters_.ransac_threshold,
                           parameters_.ransac_confidence, inliers);
  else
    cv::findHomography(from, to, cv::RANSAC, parameters_.ransac_threshold, inliers, 2000,
                       parameters_.ransac_confidence);
  return inliers.empty() ? 0 : cv::countNonZero(inliers);
}

}  // namespace appearance
}  // namespace wifi_map_merge
