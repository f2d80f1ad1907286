// The heading of a pair whose shared ground is one small place (core/grid_alignment.h): tried
// on the grids all the way round, checked against both WiFi logs.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "grid_alignment_detail.h"
#include "wifi_map_merge/core/features.h"
#include "wifi_map_merge/core/parallel.h"

namespace wifi_map_merge
{
namespace detail
{
SignalConsistency::SignalConsistency(const ParentSignals& parent, const GridWifiMap& map,
                                     double max_spacing, std::mt19937_64& rng)
    : parent_(parent.map), spacing_(std::min(scanSpacing(parent.map), max_spacing))
{
  // Where the parent's scans lie farther apart than two metres (a survey of reference points),
  // one place is its scans one spacing apart: both how alike they hear and which scans are
  // put together then follow the spacing, or no scan would ever be put next to another.
  threshold_ = quantile(
      samePlaceDistances(parent.map, parent.index, std::max(2.0, spacing_), 300, rng), 0.95);
  std::vector<std::size_t> sample(map.scans.size());
  std::iota(sample.begin(), sample.end(), 0);
  std::shuffle(sample.begin(), sample.end(), rng);
  sample.resize(std::min<std::size_t>(sample.size(), 300));
  for (std::size_t i : sample)
  {
    float outside = 0.0f;
    const FeatureVector row =
        featureRow(map.scans[i].readings, parent.access_points, parent.features, &outside);
    positions_.push_back(map.scans[i].position);
    distances_.emplace_back();
    parent.index.squaredDistances(parent.index.query(row), outside, distances_.back());
  }
}

double SignalConsistency::agreement(const Pose2D& pose, double near, std::size_t& predicted) const
{
  predicted = 0;
  near = std::max(near, spacing_);
  std::size_t agree = 0;
  for (std::size_t i = 0; i < positions_.size(); ++i)
  {
    const Eigen::Vector2d p = pose.apply(positions_[i]);
    bool next_to = false, alike = false;
    for (std::size_t j = 0; j < parent_.scans.size() && !alike; ++j)
      if ((parent_.scans[j].position - p).norm() <= near)
      {
        next_to = true;
        alike = distances_[i][j] <= threshold_;
      }
    predicted += next_to;
    agree += alike;
  }
  return predicted ? static_cast<double>(agree) / static_cast<double>(predicted) : 0.0;
}

namespace
{
/// The place both maps share, when it is too small for a heading (one stretch of corridor, a
/// doorway): the medians of the matched scans on both sides, if at least `min_matches` of
/// them lie within `radius` of them.
std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> sharedPlace(
    const std::vector<Correspondence>& all, double radius, std::size_t min_matches)
{
  const auto median = [&](bool to, int axis)
  {
    std::vector<double> v;
    for (const Correspondence& c : all) v.push_back(to ? c.to[axis] : c.from[axis]);
    std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  if (all.size() < min_matches) return std::nullopt;
  const Eigen::Vector2d from(median(false, 0), median(false, 1)),
      to(median(true, 0), median(true, 1));
  std::set<std::size_t> near;
  for (const Correspondence& c : all)
    if ((c.from - from).norm() <= radius && (c.to - to).norm() <= radius) near.insert(c.scan);
  if (near.size() < min_matches) return std::nullopt;
  return std::make_pair(from, to);
}

/// Every heading tried on the grids with the shared place held fixed; the best-matched one
/// if it is clearly better than any other pose (a corridor's two directions match alike).
std::optional<GridMatch> headingOnGrids(const std::string& parent, const std::string& map,
                                        const std::pair<Eigen::Vector2d, Eigen::Vector2d>& place,
                                        double radius, const SignalConsistency& consistency,
                                        const GridAlignmentOptions& options,
                                        const GridRefinement& refine)
{
  const auto tryHeading = [&](std::size_t k) -> std::optional<GridMatch>
  {
    const double yaw = wrapAngle(2.0 * M_PI * static_cast<double>(k) /
                                 static_cast<double>(options.heading_candidates));
    Pose2D start{0.0, 0.0, yaw};
    const Eigen::Vector2d t = place.second - start.apply(place.first);
    // The grids may fold a self-similar building onto itself far from where the WiFi logs
    // meet: only poses that keep the shared place where the WiFi put it count.
    std::optional<GridMatch> m = refine(parent, map, {t.x(), t.y(), yaw});
    if (!m || m->score < options.min_grid_agreement ||
        (m->pose.apply(place.first) - place.second).norm() > radius)
      return std::nullopt;
    std::size_t predicted = 0;
    const double agreement =
        consistency.agreement(m->pose, options.consistency_distance, predicted);
    if (agreement < options.min_agreement) return std::nullopt;
    m->score *= agreement;
    return m;
  };
  // Each heading is a match on the grids (MRPT's ICP, a tenth of a second or more): on every
  // core, kept in heading order so the choice is the same as one after the other.
  std::vector<std::optional<GridMatch>> tried(
      static_cast<std::size_t>(std::max(0, options.heading_candidates)));
  parallelFor(tried.size(), [&](std::size_t k) { tried[k] = tryHeading(k); });
  std::vector<GridMatch> matches;
  for (const std::optional<GridMatch>& m : tried)
    if (m) matches.push_back(*m);
  if (matches.empty()) return std::nullopt;
  const auto best =
      std::max_element(matches.begin(), matches.end(),
                       [](const GridMatch& a, const GridMatch& b) { return a.score < b.score; });
  double second = 0.0;
  for (const GridMatch& m : matches)
    if (distinctPoses(m.pose, best->pose)) second = std::max(second, m.score);
  if (best->score < options.heading_score_ratio * second) return std::nullopt;
  return *best;
}

}  // namespace

void alignOnSharedPlace(PairAlignment& result, const ParentSignals& parent, const GridWifiMap& map,
                        const std::vector<Correspondence>& all, double radius,
                        const GridAlignmentOptions& options, const GridRefinement& refine)
{
  const auto place = sharedPlace(all, radius, options.min_place_matches);
  if (!place || !refine) return;
  std::mt19937_64 rng(options.seed + 1);
  const SignalConsistency consistency(parent, map, options.max_inlier_distance, rng);
  const std::optional<GridMatch> match =
      headingOnGrids(result.parent, result.map, *place, radius, consistency, options, refine);
  if (!match)
  {
    result.reason =
        "no common ground: the grids do not tell the heading at the one place the "
        "WiFi logs share";
    return;
  }
  if (match->score < options.min_confidence)
  {
    result.reason = "no common ground: the best heading on the grids scores " +
                    std::to_string(match->score) + ", below " +
                    std::to_string(options.min_confidence);
    return;
  }
  result.aligned = true;
  result.refined = true;
  result.pose = match->pose;
  result.signal_agreement =
      consistency.agreement(match->pose, options.consistency_distance, result.predicted_overlap);
  result.confidence = match->score;
  result.covariance = Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal();
  result.reason.clear();
}

}  // namespace detail
}  // namespace wifi_map_merge
