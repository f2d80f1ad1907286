// Grid-to-grid alignment through WiFi: two grid robots that covered common ground logged
// scans with matching fingerprints there. Pairs of scans close in signal space are putative
// correspondences between the two maps' frames; a robust rigid fit over them (RANSAC, then
// Cauchy-weighted least squares) gives the transform and its covariance, or "no common
// ground" when the consensus is no larger than look-alike places give by chance. With three
// or more maps every pair is estimated and a spanning tree of the most confident pairs puts
// every aligned map in the root's frame. ROS-free; a refinement on the occupancy grids
// themselves (MRPT's ICP, grid_mapper/grid_refinement.h) is injected by the caller.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wifi_map_merge/core/pose2.h"
#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
struct GridAlignmentOptions
{
  /// Correspondences from the engine's overlap decision and placement (the map's scans as
  /// appearance vertices); false: from the signal-space nearest scans below.
  bool engine_correspondences = true;
  int neighbours = 3;  ///< signal-space nearest scans of the other map per scan
  /// A match counts when its signal distance is within this quantile of the distances between
  /// the parent's own scans taken within same_place_radius of each other.
  double same_place_radius = 1.0;  ///< metres
  double same_place_quantile = 0.9;
  int ransac_iterations = 2000;
  /// Metres: a correspondence's residual to count as an inlier; 0: inlier_scale times the
  /// parent's own WiFi positioning error, within [min_inlier_distance, max_inlier_distance].
  double inlier_distance = 0.0;
  double inlier_scale = 2.5;
  double min_inlier_distance = 3.0;
  double max_inlier_distance = 10.0;
  double fit_scale = 0.5;  ///< the Cauchy loss's scale, as a share of the inlier distance
  /// Metres: after the fit, the inlier distance is halved down to this while at least
  /// min_inliers matches stay within it, and the pose refit on those; 0: no narrowing.
  double fine_inlier_distance = 0.75;
  double min_sample_span = 4.0;  ///< metres between a RANSAC sample's two scans (for a heading)
  std::size_t min_inliers = 12;  ///< fewer consistent correspondences: no common ground
  /// Below: no common ground, never published. Chosen on the tuning set, where estimates at
  /// 0.6-0.8 were right 85 % of the time and those at 0.4-0.6 only 36 %.
  double min_confidence = 0.7;
  /// The confidence: a logistic of log(1 + inliers), the inliers' share of the matches, the
  /// signal agreement and log(1 + scans put together), fit on the alignment bench's tuning
  /// part (bench/fit_alignment_confidence.py) as the probability that the WiFi estimate is
  /// within 3 m and 5 degrees of the truth.
  double confidence_bias = -10.115;
  double confidence_log_inliers = -0.282;
  double confidence_inlier_share = 0.699;
  double confidence_agreement = 6.75;
  double confidence_log_together = 1.273;
  /// Where the shared ground is too small for a heading (RANSAC finds no pair of matches far
  /// enough apart) and grids exist: this many headings tried on the grids around the shared
  /// place, the best kept when its score is this many times any other pose's. 24 (15 degrees
  /// apart), chosen on the alignment bench's tuning seeds: the grid match converges from
  /// within about 10 degrees, and with 12 it missed the heading of a third of the pairs at
  /// 5-15 % overlap (office at 15 %: 15 of 16 pairs right against 10; 18 headings 14).
  int heading_candidates = 24;
  /// Matches at that one place needed to try the headings there. 12, as min_inliers: 3 gained
  /// office teams at 5 % overlap on the bench's tuning seeds (15 of 16 right against 12), but
  /// on its reporting seeds it published two two-wing teams at 0 % overlap 2.8 m off with
  /// confidences of 0.87 and 0.89 (4 and 8 false matches; the grids matched at that pose and
  /// the 7 and 8 scans it put together heard alike) and gained one office team of 8.
  std::size_t min_place_matches = 12;
  /// The grid score (GridMatch::score) that confirms a pose; below it the grids contradict it.
  double min_grid_agreement = 0.5;
  /// Metres: matches whose spread across their main direction is smaller (one corridor) take
  /// their heading from the grids too, when they exist.
  double min_spread = 1.5;
  double heading_score_ratio = 1.3;
  /// Metres: a map scan this close to a parent scan under a candidate pose should hear alike;
  /// a heading whose scans put together agree less often than min_agreement is dropped.
  /// Where the parent's scans lie farther apart (a survey of reference points), its scan
  /// spacing, at most max_inlier_distance, takes the place of this distance.
  double consistency_distance = 1.5;
  double min_agreement = 0.5;
  /// A map of more scans is aligned on every k-th of them (alignmentSample), k the least that
  /// keeps at most this many: the pair's cost and a live merger's copy of each map stay those
  /// of a large floor's survey when a building's map has 100,000 scans. 0: all of them.
  std::size_t max_scans = 20000;
  std::uint64_t seed = 1;
};

/// The pose of `map`'s frame in `parent`'s frame, or why there is none.
struct PairAlignment
{
  std::string parent;
  std::string map;
  bool aligned = false;
  Pose2D pose;  ///< a point p of map's frame is pose.apply(p) in parent's frame
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of (x, y, yaw)
  double confidence = 0.0;                               ///< in [0, 1]
  std::size_t correspondences = 0;                       ///< putative, before the fit
  std::size_t inliers = 0;
  double inlier_distance = 0.0;  ///< metres: the inlier radius used
  /// Of the map's scans the pose puts next to a parent scan (predicted_overlap of a sample of
  /// at most 300), the share that hear alike there.
  double signal_agreement = 0.0;
  std::size_t predicted_overlap = 0;
  bool refined = false;  ///< the grid refinement accepted and moved the pose
  std::string reason;    ///< when not aligned: what was missing ("no common ground: ...")
};

/// One row of transforms.csv: `map`'s frame in `parent`'s; an empty parent is unaligned.
struct MapTransform
{
  std::string map;
  std::string parent;
  Pose2D pose;
  double confidence = 0.0;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  bool aligned() const { return !parent.empty(); }
};

/// A pose of one map's frame in another's found on their occupancy grids.
struct GridMatch
{
  Pose2D pose;
  double score = 0.0;  ///< in [0, 1]: the share of the map's occupied cells that matched
};

/// Moves an estimate of `map` in `parent` onto the occupancy grids (for example MRPT's ICP);
/// returns nothing when the grids are missing or do not confirm it. Called from several
/// threads at once.
using GridRefinement = std::function<std::optional<GridMatch>(
    const std::string& parent, const std::string& map, const Pose2D& initial)>;

/// The confidence of a pair fitted by RANSAC (GridAlignmentOptions::confidence_*).
double alignmentConfidence(const PairAlignment& pair, const GridAlignmentOptions& options);

/// The k of alignmentSample: 1 when `scans` is at most `max_scans` or `max_scans` is 0.
std::size_t alignmentStride(std::size_t scans, std::size_t max_scans);
/// Every alignmentStride-th scan of `map`, from its first, in their order (a robot's log is a
/// walk, so the sample still covers all the ground it covers): at most `max_scans` scans.
GridWifiMap alignmentSample(const GridWifiMap& map, std::size_t max_scans);

PairAlignment alignPair(const GridWifiMap& parent, const GridWifiMap& map,
                        const GridAlignmentOptions& options,
                        const GridRefinement& refine = nullptr);

/// Every pair of maps, then the spanning tree of the most confident aligned pairs rooted at
/// `root` (the first map in name order when empty). One row per map except the root.
/// `pairs` (optional) receives every pair's estimate, with the reason of those not aligned.
/// Maps of more than options.max_scans scans are aligned on their alignmentSample.
std::vector<MapTransform> alignGridMaps(const std::vector<GridWifiMap>& maps,
                                        const GridAlignmentOptions& options,
                                        const std::string& root = "",
                                        const GridRefinement& refine = nullptr,
                                        std::vector<PairAlignment>* pairs = nullptr);
/// The same over maps held elsewhere (a live merger's, not copied for each run).
std::vector<MapTransform> alignGridMaps(const std::vector<const GridWifiMap*>& maps,
                                        const GridAlignmentOptions& options,
                                        const std::string& root = "",
                                        const GridRefinement& refine = nullptr,
                                        std::vector<PairAlignment>* pairs = nullptr);

/// The pose of every aligned map's frame in the root's frame, following parents (the root
/// itself: identity). Maps whose chain does not reach `root` are left out.
std::map<std::string, Pose2D> posesInRoot(const std::vector<MapTransform>& transforms,
                                          const std::string& root);

/// transforms.csv (docs/formats.md): map,parent,x,y,yaw,confidence,cov_xx,cov_xy,cov_xt,cov_yy,
/// cov_yt,cov_tt. Written whole through a temporary file; the reader throws InputError naming
/// the file, the line and the reason.
void writeTransformsCsv(const std::vector<MapTransform>& transforms, const std::string& path);
std::vector<MapTransform> readTransformsCsv(const std::string& path);

}  // namespace wifi_map_merge
