// The baseline that WiFi alignment is measured against: aligning two occupancy grids by their
// images alone, as m-explore's map_merge does (ORB keypoints, ratio-tested matches, a
// RANSAC similarity fit, refused below a confidence). ROS-free; OpenCV only.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/core/pose2.h"

namespace wifi_map_merge
{
namespace tools
{
struct FeatureAlignmentOptions
{
  int features = 3000;        ///< ORB keypoints per grid
  double ratio = 0.7;         ///< Lowe's ratio test (m-explore: match_conf 0.3 = 1 - 0.7)
  double ransac_cells = 3.0;  ///< RANSAC reprojection threshold, in cells
  /// m-explore's estimation_confidence: inliers / (8 + 0.3 matches), OpenCV stitching's own
  /// pair confidence; 1.0 is map_merge's default and stitching's "same panorama" bar.
  double min_confidence = 1.0;
  std::size_t min_inliers = 12;   ///< and never fewer consistent matches than this
  double max_scale_error = 0.05;  ///< grids of one resolution: a fit scaling them is wrong
};

struct FeatureAlignment
{
  std::optional<Pose2D> pose;  ///< second's frame in first's: p_first = pose.apply(p_second)
  std::size_t keypoints_first = 0;
  std::size_t keypoints_second = 0;
  std::size_t matches = 0;  ///< after the ratio test
  std::size_t inliers = 0;  ///< of the RANSAC fit
  double confidence = 0.0;  ///< inliers / (8 + 0.3 matches)
  std::string reason;       ///< when refused: why
};

/// Aligns `second` to `first` from their occupied cells; the second grid is resampled to the
/// first's resolution when they differ. Throws std::invalid_argument naming the grid when one
/// is malformed (OccupancyGrid::check).
FeatureAlignment alignGridsByFeatures(const OccupancyGrid& first, const OccupancyGrid& second,
                                      const FeatureAlignmentOptions& options = {});

}  // namespace tools
}  // namespace wifi_map_merge
