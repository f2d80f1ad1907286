// Private to the grid alignment (src/core/grid_alignment*.cpp): the correspondence, the
// same-place calibration and the search for a heading on the grids at a small shared place.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "wifi_map_merge/core/features.h"
#include "wifi_map_merge/core/grid_alignment.h"
#include "wifi_map_merge/core/signal_index.h"

namespace wifi_map_merge
{
namespace detail
{
/// A scan of `map` at `from` whose signal resembles a scan of `parent` at `to`.
struct Correspondence
{
  Eigen::Vector2d from;  ///< map's frame
  Eigen::Vector2d to;    ///< parent's frame
  std::size_t scan = 0;  ///< the map scan it came from (one vote per scan)
  double weight = 1.0;
};

/// The median distance from a scan of `map` to its nearest scan taken elsewhere (more than
/// 5 cm away; at most 300 scans, evenly strided, so no random draw is taken): a survey of
/// reference points 5 m apart puts no scan within a metre or two of another.
double scanSpacing(const GridWifiMap& map);

/// Squared signal distances between scans of one map taken within `radius` of each other:
/// what "the same place" looks like in signal space, in this map's own log.
std::vector<float> samePlaceDistances(const GridWifiMap& map, const SignalIndex& index,
                                      double radius, std::size_t max_anchors, std::mt19937_64& rng);

float quantile(std::vector<float> values, double q);

/// Whether two poses of a map are more than a metre or 10 degrees apart: one pose to the
/// search for a heading on the grids, which tries them from several starts.
inline bool distinctPoses(const Pose2D& a, const Pose2D& b)
{
  return std::hypot(a.x - b.x, a.y - b.y) > 1.0 || std::abs(wrapAngle(a.yaw - b.yaw)) > 0.17;
}

/// The parent map's scans in signal space, built once per pair and shared by the matching, the
/// positioning error and the consistency checks.
struct ParentSignals
{
  explicit ParentSignals(const GridWifiMap& parent);
  const GridWifiMap& map;
  FeatureOptions features;
  AccessPointIndex access_points;
  SignalIndex index;
};

/// Whether a pose keeps the two WiFi logs consistent: the map's scans that it puts next to a
/// parent scan should hear alike there. A self-similar building folded onto itself by the
/// grids puts scans next to parent scans that hear differently.
class SignalConsistency
{
 public:
  /// `max_spacing`: metres, the farthest apart two scans still count as one place.
  SignalConsistency(const ParentSignals& parent, const GridWifiMap& map, double max_spacing,
                    std::mt19937_64& rng);
  /// The share of the sampled map scans put within `near` metres of a parent scan (or within
  /// the parent's scan spacing, when its scans lie farther apart) whose signal is within the
  /// parent's same-place distance of one of those; `predicted` receives how many were put next
  /// to one.
  double agreement(const Pose2D& pose, double near, std::size_t& predicted) const;

 private:
  const GridWifiMap& parent_;
  double spacing_ = 0.0;  ///< metres: scanSpacing of the parent, at most max_spacing
  std::vector<Eigen::Vector2d> positions_;     ///< the sampled map scans, map's frame
  std::vector<std::vector<float>> distances_;  ///< per sampled scan: to every parent scan
  float threshold_ = 0.0f;
};

/// A pair whose shared ground is too small for RANSAC's heading: the heading from the grids
/// (`refine`) at the shared place, kept when the WiFi logs agree with it and no other pose
/// scores nearly as well. Fills `result` when it succeeds.
void alignOnSharedPlace(PairAlignment& result, const ParentSignals& parent, const GridWifiMap& map,
                        const std::vector<Correspondence>& all, double radius,
                        const GridAlignmentOptions& options, const GridRefinement& refine);

}  // namespace detail
}  // namespace wifi_map_merge
