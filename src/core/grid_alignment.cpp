// The pair estimate of core/grid_alignment.h: putative correspondences from signal space,
// RANSAC over rigid 2-D transforms, a Cauchy-weighted least-squares fit with its covariance.
#include "wifi_map_merge/core/grid_alignment.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <random>

#include "grid_alignment_detail.h"
#include "wifi_map_merge/core/features.h"
#include "wifi_map_merge/core/merger.h"
#include "wifi_map_merge/core/signal_index.h"

namespace wifi_map_merge
{
namespace detail
{
std::vector<float> samePlaceDistances(const GridWifiMap& map, const SignalIndex& index,
                                      double radius, std::size_t max_anchors, std::mt19937_64& rng)
{
  std::vector<std::size_t> anchors(map.scans.size());
  std::iota(anchors.begin(), anchors.end(), 0);
  std::shuffle(anchors.begin(), anchors.end(), rng);
  anchors.resize(std::min(anchors.size(), max_anchors));
  std::vector<float> distances, all;
  for (std::size_t a : anchors)
  {
    index.squaredDistances(index.queryOfRow(static_cast<int>(a)), 0.0f, all);
    for (std::size_t b = 0; b < map.scans.size(); ++b)
      if (b != a && (map.scans[b].position - map.scans[a].position).norm() <= radius)
        distances.push_back(all[b]);
  }
  return distances;
}

double scanSpacing(const GridWifiMap& map)
{
  const std::size_t n = map.scans.size();
  const std::size_t stride = std::max<std::size_t>(1, n / 300);
  std::vector<double> nearest;
  for (std::size_t a = 0; a < n; a += stride)
  {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < n; ++b)
    {
      const double d = (map.scans[b].position - map.scans[a].position).norm();
      if (d > 0.05 && d < best) best = d;
    }
    if (std::isfinite(best)) nearest.push_back(best);
  }
  if (nearest.empty()) return 0.0;
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  return nearest[nearest.size() / 2];
}

ParentSignals::ParentSignals(const GridWifiMap& parent)
    : map(parent),
      access_points(indexAccessPoints(parent.scans)),
      index(featureMatrix(parent.scans, access_points, features), unheardFeatureValue(features))
{
}

float quantile(std::vector<float> values, double q)
{
  if (values.empty()) return 0.0f;
  const std::size_t k =
      std::min(values.size() - 1, static_cast<std::size_t>(q * static_cast<double>(values.size())));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}
}  // namespace detail

namespace
{
using detail::Correspondence;
using detail::ParentSignals;
using detail::quantile;
using detail::samePlaceDistances;

/// For each scan of `map`, its `neighbours` nearest scans of `parent` in signal space that lie
/// within the parent's own same-place distance.
std::vector<Correspondence> findCorrespondences(const ParentSignals& signals,
                                                const GridWifiMap& map,
                                                const GridAlignmentOptions& options,
                                                std::mt19937_64& rng)
{
  const GridWifiMap& parent = signals.map;
  const SignalIndex& index = signals.index;
  const float threshold =
      quantile(samePlaceDistances(parent, index, options.same_place_radius, 400, rng),
               options.same_place_quantile);
  std::vector<Correspondence> out;
  for (std::size_t i = 0; i < map.scans.size(); ++i)
  {
    float outside = 0.0f;
    const FeatureVector row =
        featureRow(map.scans[i].readings, signals.access_points, signals.features, &outside);
    const Neighbours near = index.nearest(index.query(row), outside, options.neighbours);
    for (std::size_t k = 0; k < near.scans.size(); ++k)
      if (near.distances[k] * near.distances[k] <= threshold)  // nearest() gives distances
        out.push_back({map.scans[i].position, parent.scans[near.scans[k]].position, i,
                       1.0 / static_cast<double>(k + 1)});
  }
  return out;
}

/// The engine's own decision (core/merger.h): the map's scans as appearance vertices (chained by
/// their order, as a camera robot's graph would be), judged inside the parent or not and
/// placed in it; each placed scan is one correspondence, weighted by its confidence.
std::vector<Correspondence> correspondencesFromEngine(const GridWifiMap& parent,
                                                      const GridWifiMap& map)
{
  AppearanceMap graph;
  graph.name = "scans";
  for (std::size_t i = 0; i < map.scans.size(); ++i)
  {
    graph.vertices.push_back({static_cast<VertexId>(i), map.scans[i].stamp, map.scans[i].readings});
    if (i > 0 && (map.scans[i].position - map.scans[i - 1].position).norm() <= 2.0)
      graph.edges.push_back({static_cast<VertexId>(i - 1), static_cast<VertexId>(i), 100.0});
  }
  Merger merger;
  merger.setGridMap(parent);
  merger.addAppearanceMap(graph);
  merger.merge();
  std::vector<Correspondence> out;
  for (const VertexPlacement& p : merger.placements())
    if (p.placed())
      out.push_back({map.scans[p.id].position, p.position, static_cast<std::size_t>(p.id),
                     p.overlap_confidence});
  std::sort(out.begin(), out.end(),
            [](const Correspondence& a, const Correspondence& b) { return a.scan < b.scan; });
  return out;
}

/// How far the parent's own scans are from where their nearest other scans in signal space
/// put them (the median over a sample): the map's WiFi positioning error, which sets how far
/// a right correspondence may lie from the transform (sub-metre on a dense survey, metres on a
/// sparse crowdsourced one).
double selfPositioningError(const ParentSignals& signals, std::mt19937_64& rng)
{
  const GridWifiMap& parent = signals.map;
  const SignalIndex& index = signals.index;
  std::vector<std::size_t> sample(parent.scans.size());
  std::iota(sample.begin(), sample.end(), 0);
  std::shuffle(sample.begin(), sample.end(), rng);
  sample.resize(std::min<std::size_t>(sample.size(), 300));
  std::vector<double> errors;
  for (std::size_t i : sample)
  {
    const Neighbours near = index.nearest(index.queryOfRow(static_cast<int>(i)), 0.0f, 4);
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int count = 0;
    for (int j : near.scans)
      if (static_cast<std::size_t>(j) != i && count < 3)
      {
        sum += parent.scans[static_cast<std::size_t>(j)].position;
        ++count;
      }
    if (count) errors.push_back((sum / count - parent.scans[i].position).norm());
  }
  if (errors.empty()) return 0.0;
  std::nth_element(errors.begin(), errors.begin() + static_cast<long>(errors.size() / 2),
                   errors.end());
  return errors[errors.size() / 2];
}

/// The rigid transform taking a to b through two pairs (a0 -> b0, a1 -> b1).
Pose2D fromTwoPairs(const Correspondence& c0, const Correspondence& c1)
{
  const Eigen::Vector2d da = c1.from - c0.from, db = c1.to - c0.to;
  const double yaw = wrapAngle(std::atan2(db.y(), db.x()) - std::atan2(da.y(), da.x()));
  Pose2D pose{0.0, 0.0, yaw};
  const Eigen::Vector2d mid_a = 0.5 * (c0.from + c1.from), mid_b = 0.5 * (c0.to + c1.to);
  const Eigen::Vector2d t = mid_b - pose.apply(mid_a);
  return {t.x(), t.y(), yaw};
}

/// Each map scan votes once: its best residual among its candidates, if within `radius`.
std::size_t countInliers(const std::vector<Correspondence>& all, const Pose2D& pose, double radius,
                         std::vector<std::size_t>* chosen = nullptr)
{
  std::size_t count = 0;
  for (std::size_t i = 0; i < all.size();)
  {
    std::size_t best = all.size();
    double best_residual = radius;
    std::size_t j = i;
    for (; j < all.size() && all[j].scan == all[i].scan; ++j)
    {
      const double r = (pose.apply(all[j].from) - all[j].to).norm();
      if (r <= best_residual)
      {
        best_residual = r;
        best = j;
      }
    }
    if (best < all.size())
    {
      ++count;
      if (chosen) chosen->push_back(best);
    }
    i = j;
  }
  return count;
}

struct RansacResult
{
  Pose2D pose;
  std::size_t inliers = 0;
};

RansacResult ransac(const std::vector<Correspondence>& all, const GridAlignmentOptions& options,
                    double radius, std::mt19937_64& rng)
{
  RansacResult best;
  if (all.size() < 2) return best;
  std::uniform_int_distribution<std::size_t> pick(0, all.size() - 1);
  const double min_span = options.min_sample_span;
  for (int iteration = 0; iteration < options.ransac_iterations; ++iteration)
  {
    const Correspondence& c0 = all[pick(rng)];
    const Correspondence& c1 = all[pick(rng)];
    const double span_a = (c1.from - c0.from).norm(), span_b = (c1.to - c0.to).norm();
    // Two scans too close give no heading; a pair whose lengths disagree is not rigid.
    if (span_a < min_span || std::abs(span_a - span_b) > radius) continue;
    const Pose2D pose = fromTwoPairs(c0, c1);
    const std::size_t inliers = countInliers(all, pose, radius);
    if (inliers > best.inliers) best = {pose, inliers};
  }
  return best;
}

/// Weighted least-squares rigid fit (closed form, Umeyama without scale) of the chosen pairs.
Pose2D weightedFit(const std::vector<Correspondence>& pairs, const std::vector<double>& weights)
{
  double total = 0.0;
  Eigen::Vector2d mean_a = Eigen::Vector2d::Zero(), mean_b = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < pairs.size(); ++i)
  {
    total += weights[i];
    mean_a += weights[i] * pairs[i].from;
    mean_b += weights[i] * pairs[i].to;
  }
  mean_a /= total;
  mean_b /= total;
  double sin_sum = 0.0, cos_sum = 0.0;
  for (std::size_t i = 0; i < pairs.size(); ++i)
  {
    const Eigen::Vector2d a = pairs[i].from - mean_a, b = pairs[i].to - mean_b;
    cos_sum += weights[i] * a.dot(b);
    sin_sum += weights[i] * (a.x() * b.y() - a.y() * b.x());
  }
  Pose2D pose{0.0, 0.0, std::atan2(sin_sum, cos_sum)};
  const Eigen::Vector2d t = mean_b - pose.apply(mean_a);
  return {t.x(), t.y(), pose.yaw};
}

/// Cauchy IRLS from the RANSAC pose: look-alike places far apart get little weight instead of
/// being cut by a hard threshold. Returns the pose and its covariance (sigma^2 (J'WJ)^-1).
std::pair<Pose2D, Eigen::Matrix3d> robustFit(const std::vector<Correspondence>& pairs, Pose2D pose,
                                             double scale)
{
  std::vector<double> weights(pairs.size(), 1.0);
  for (int iteration = 0; iteration < 10; ++iteration)
  {
    for (std::size_t i = 0; i < pairs.size(); ++i)
    {
      const double r = (pose.apply(pairs[i].from) - pairs[i].to).norm() / scale;
      weights[i] = pairs[i].weight / (1.0 + r * r);
    }
    pose = weightedFit(pairs, weights);
  }
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  double weighted_squares = 0.0, total = 0.0;
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  for (std::size_t i = 0; i < pairs.size(); ++i)
  {
    const Eigen::Vector2d a = pairs[i].from;
    Eigen::Matrix<double, 2, 3> jacobian;
    jacobian << 1.0, 0.0, -s * a.x() - c * a.y(), 0.0, 1.0, c * a.x() - s * a.y();
    information += weights[i] * jacobian.transpose() * jacobian;
    weighted_squares += weights[i] * (pose.apply(a) - pairs[i].to).squaredNorm();
    total += weights[i];
  }
  // Per-axis variance of one residual; the pairs are not independent (neighbouring scans hear
  // alike), so the covariance is a lower bound, which the confidence does not rely on.
  const double variance = weighted_squares / std::max(1e-9, 2.0 * total);
  return {pose, variance * information.inverse()};
}

/// The standard deviation of the matched map scans across their main direction: near zero
/// when they lie along one corridor.
double narrowestSpread(const std::vector<Correspondence>& pairs)
{
  if (pairs.size() < 2) return 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Correspondence& c : pairs) mean += c.from;
  mean /= static_cast<double>(pairs.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Correspondence& c : pairs) scatter += (c.from - mean) * (c.from - mean).transpose();
  scatter /= static_cast<double>(pairs.size());
  // The smaller eigenvalue of the symmetric 2x2 scatter, in closed form.
  const double half_trace = 0.5 * (scatter(0, 0) + scatter(1, 1));
  const double half_gap = 0.5 * (scatter(0, 0) - scatter(1, 1));
  const double smaller = half_trace - std::hypot(half_gap, scatter(0, 1));
  return std::sqrt(std::max(0.0, smaller));
}

/// The pairs that vote for a pose, one per map scan.
std::vector<Correspondence> inliersOf(const std::vector<Correspondence>& all, const Pose2D& pose,
                                      double radius)
{
  std::vector<std::size_t> chosen;
  countInliers(all, pose, radius, &chosen);
  std::vector<Correspondence> out;
  for (std::size_t i : chosen) out.push_back(all[i]);
  return out;
}

/// Where the data's inlier distance is wider than min_inlier_distance (WiFi positioning off by
/// metres), the consensus again at min_inlier_distance: the coarse count takes a match 9 m off
/// for as good as one 1 m off, and the matches of a map's scans beyond the common ground,
/// placed at its edge, outvote the exact ones. Kept when min_inliers agree that closely and
/// it keeps kFineKeptShare of the coarse consensus (a tight look-alike cluster elsewhere does
/// not).
std::optional<RansacResult> fineConsensus(const std::vector<Correspondence>& all,
                                          const RansacResult& coarse, double radius,
                                          const GridAlignmentOptions& options, std::mt19937_64& rng)
{
  constexpr double kFineKeptShare = 0.8;  // 0.5 and 0.8 alike on the tuning splits, 0.95 worse
  const double fine = options.min_inlier_distance;
  if (fine >= radius) return std::nullopt;
  const RansacResult tight = ransac(all, options, fine, rng);
  if (tight.inliers < options.min_inliers ||
      static_cast<double>(countInliers(all, tight.pose, radius)) <
          kFineKeptShare * static_cast<double>(coarse.inliers))
    return std::nullopt;
  return tight;
}

/// The fit narrowed: the inlier distance halved from `radius` down to `floor` while at least
/// min_inliers matches stay within it, refit on those each time.
std::pair<Pose2D, Eigen::Matrix3d> narrowedFit(const std::vector<Correspondence>& all,
                                               std::pair<Pose2D, Eigen::Matrix3d> fit,
                                               double radius, double floor,
                                               const GridAlignmentOptions& options)
{
  for (double r = 0.5 * radius; floor > 0.0 && r >= floor; r *= 0.5)
  {
    const std::vector<Correspondence> within = inliersOf(all, fit.first, r);
    if (within.size() < options.min_inliers) break;
    fit = robustFit(within, fit.first, options.fit_scale * r);
  }
  return fit;
}
}  // namespace

PairAlignment alignPair(const GridWifiMap& parent, const GridWifiMap& map,
                        const GridAlignmentOptions& options, const GridRefinement& refine)
{
  PairAlignment result;
  result.parent = parent.name;
  result.map = map.name;
  std::mt19937_64 rng(options.seed);
  const detail::ParentSignals signals(parent);
  const std::vector<Correspondence> all = options.engine_correspondences
                                              ? correspondencesFromEngine(parent, map)
                                              : findCorrespondences(signals, map, options, rng);
  result.correspondences = all.size();
  const double radius = options.inlier_distance > 0.0
                            ? options.inlier_distance
                            : std::clamp(options.inlier_scale * selfPositioningError(signals, rng),
                                         options.min_inlier_distance, options.max_inlier_distance);
  result.inlier_distance = radius;
  const RansacResult consensus = ransac(all, options, radius, rng);
  result.inliers = consensus.inliers;
  if (consensus.inliers < options.min_inliers)
  {
    result.reason = "no common ground: " + std::to_string(consensus.inliers) +
                    " consistent scan matches (at least " + std::to_string(options.min_inliers) +
                    " needed) of " + std::to_string(all.size());
    detail::alignOnSharedPlace(result, signals, map, all, radius, options, refine);
    return result;
  }
  const std::optional<RansacResult> fine = fineConsensus(all, consensus, radius, options, rng);
  const double fit_radius = fine ? options.min_inlier_distance : radius;
  const Pose2D start = fine ? fine->pose : consensus.pose;
  const auto [pose, covariance] = narrowedFit(
      all, robustFit(inliersOf(all, start, fit_radius), start, options.fit_scale * fit_radius),
      fit_radius, options.fine_inlier_distance, options);
  result.pose = pose;
  result.covariance = covariance;
  const std::vector<Correspondence> inliers = inliersOf(all, pose, radius);
  result.inliers = inliers.size();
  const std::optional<GridMatch> refined =
      refine ? refine(parent.name, map.name, result.pose) : std::nullopt;
  const bool grids_confirm = refined && refined->score >= options.min_grid_agreement;
  // Matches along one corridor fix the heading poorly, and grids that contradict the estimate
  // may know better: ask them, as for a pair sharing one place.
  if (refined && (!grids_confirm || narrowestSpread(inliers) < options.min_spread))
  {
    PairAlignment on_grids = result;
    detail::alignOnSharedPlace(on_grids, signals, map, inliers, radius, options, refine);
    // An estimate the grids confirm stands against a pose elsewhere that they match less
    // well: along one corridor a heading tried on the grids can slide down its length.
    const bool worse_elsewhere = grids_confirm && on_grids.confidence < refined->score &&
                                 detail::distinctPoses(on_grids.pose, refined->pose);
    if (on_grids.aligned && !worse_elsewhere) return on_grids;
  }
  if (refined && !grids_confirm)
  {
    result.reason = "no common ground: the occupancy grids contradict the WiFi estimate (" +
                    std::to_string(static_cast<int>(100.0 * refined->score)) +
                    " % of the walls on common ground meet)";
    return result;
  }
  if (grids_confirm)
  {
    result.pose = refined->pose;
    result.refined = true;
  }
  const detail::SignalConsistency consistency(signals, map, options.max_inlier_distance, rng);
  result.signal_agreement =
      consistency.agreement(result.pose, options.consistency_distance, result.predicted_overlap);
  result.confidence = alignmentConfidence(result, options);
  if (result.confidence < options.min_confidence)
  {
    result.reason = "no common ground: confidence " + std::to_string(result.confidence) +
                    " below " + std::to_string(options.min_confidence);
    return result;
  }
  result.aligned = true;
  return result;
}

}  // namespace wifi_map_merge
