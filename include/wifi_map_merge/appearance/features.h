// SIFT features of one image and the similarity of two images (Erinc et al., Sec. III): the
// number of features both images share, counted as Lowe ratio-test matches that also agree
// with one epipolar geometry (RANSAC). No ROS here.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <string>
#include <vector>

namespace wifi_map_merge
{
namespace appearance
{
/// The geometric model a match must agree with to count as a shared feature.
enum class GeometricModel
{
  kFundamental,  ///< any static 3-D scene seen from two poses (cv::findFundamentalMat)
  kHomography,   ///< a planar scene or a pure rotation (cv::findHomography)
};

/// Parses "fundamental" / "homography"; throws std::invalid_argument naming `parameter`.
GeometricModel parseGeometricModel(const std::string& text, const std::string& parameter);
std::string toString(GeometricModel model);

struct ImageFeatureOptions
{
  int max_features = 500;            ///< SIFT keeps the strongest ones (cv::SIFT nfeatures)
  double contrast_threshold = 0.04;  ///< cv::SIFT contrastThreshold
  double ratio = 0.8;                ///< Lowe's ratio test: best / second-best distance
  GeometricModel model = GeometricModel::kFundamental;
  double ransac_threshold = 3.0;  ///< pixels
  double ransac_confidence = 0.99;
};

/// Throws std::invalid_argument naming the field (prefixed with `prefix`) that is out of range.
void validate(const ImageFeatureOptions& parameters, const std::string& prefix);

/// What is kept of one image: keypoint positions and SIFT descriptors (CV_8U, one row each;
/// bytes instead of floats keep 2,500 images in 160 MB instead of 640 MB).
struct ImageFeatures
{
  std::vector<cv::Point2f> points;
  cv::Mat descriptors;  ///< CV_8U, points.size() x 128
  std::size_t size() const { return points.size(); }
};

class FeatureExtractor
{
 public:
  explicit FeatureExtractor(const ImageFeatureOptions& parameters);
  /// `image` is CV_8UC1 (grey), CV_8UC3 (BGR) or CV_8UC4 (BGRA), non-empty; checked by the caller.
  ImageFeatures extract(const cv::Mat& image) const;

 private:
  cv::Ptr<cv::SIFT> sift_;
};

/// Similarity of two images: ratio-test matches (each feature used once) that are inliers of
/// the RANSAC model. Fewer candidate matches than the model needs (8 or 4) give 0.
class SimilarityMeasure
{
 public:
  explicit SimilarityMeasure(const ImageFeatureOptions& parameters);
  int sharedFeatures(const ImageFeatures& a, const ImageFeatures& b) const;
  /// The ratio-test matches only, before the geometric check (for diagnostics and tests).
  std::vector<cv::DMatch> ratioMatches(const ImageFeatures& a, const ImageFeatures& b) const;

 private:
  ImageFeatureOptions parameters_;
};

}  // namespace appearance
}  // namespace wifi_map_merge
