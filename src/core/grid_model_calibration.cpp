// GridModel's calibration on the grid map itself: what a vertex just outside the map's log
// looks like (signal distance, deficit, dispersion and excess of the map's own scans scored
// against the scans farther than boundary_radius), turned into thresholds and spreads.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <tuple>
#include <utility>

#include "wifi_map_merge/core/grid_model.h"
#include "wifi_map_merge/core/parallel.h"

namespace wifi_map_merge
{
namespace
{

double median(std::vector<double> values)
{
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

double quantile(std::vector<double> values, double q)
{
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const std::size_t low = static_cast<std::size_t>(std::floor(position));
  const std::size_t high = std::min(low + 1, values.size() - 1);
  return values[low] + (position - static_cast<double>(low)) * (values[high] - values[low]);
}

/// A calibrated threshold (the q-quantile of what the map's boundary looks like) and spread
/// (the values' median absolute deviation from it, at least `floor`).
std::pair<double, double> thresholdAndSpread(const std::vector<double>& values, double q,
                                             double floor)
{
  const double threshold = quantile(values, q);
  std::vector<double> deviations;
  for (const double v : values) deviations.push_back(std::abs(v - threshold));
  return {threshold, std::max(median(deviations), floor)};
}

}  // namespace

void GridModel::calibrate(const ProgressSink* progress)
{
  // What a vertex at the boundary of the map looks like: a scan of the map scored against
  // the scans farther than boundary_radius from it. The threshold is a quantile of those
  // scores, the spread their median absolute deviation.
  const int k = options_.overlap.neighbours;
  const std::size_t count = positions_.size();
  const std::size_t stride = std::max<std::size_t>(1, count / 250);
  std::vector<std::size_t> samples;
  for (std::size_t i = 0; i < count; i += stride) samples.push_back(i);
  ProgressStage stage(progress, "train " + name_ + ": calibration", 2 * samples.size());
  calibrateExcess(samples, stage);
  std::vector<BoundarySample> boundary(samples.size());
  parallelFor(samples.size(),
              [&](std::size_t s)
              {
                boundary[s] = boundarySample(samples[s]);
                stage.advance();
              });
  std::vector<double> scores, deficits, dispersions;
  for (const BoundarySample& sample : boundary)
    if (sample.score >= 0.0)
    {
      scores.push_back(sample.score);
      deficits.push_back(sample.deficit);
      dispersions.push_back(sample.dispersion);
    }
  if (dispersions.empty())
    dispersion_threshold_ = std::numeric_limits<double>::infinity();  // no boundary to learn
  else
  {
    // Scans within the boundary radius of each other are one place, however they scatter.
    std::tie(dispersion_threshold_, dispersion_spread_) =
        thresholdAndSpread(dispersions, options_.overlap.dispersion_quantile, 1.0);
    dispersion_threshold_ = std::max(dispersion_threshold_, options_.overlap.boundary_radius);
  }
  if (scores.empty())
  {
    // A map smaller than the boundary disc: fall back to the plain nearest scans but itself.
    for (std::size_t i = 0; i < count; i += stride)
    {
      const SparseQuery query = feature_index_.queryOfRow(static_cast<int>(i));
      const Neighbours nearest = feature_index_.nearest(query, 0.0f, k + 1);
      scores.push_back(2.0 * distanceScore(nearest));
      std::vector<int> others;
      for (const int scan : nearest.scans)
        if (scan != static_cast<int>(i)) others.push_back(scan);
      deficits.push_back(deficitOf(rssi_index_.row(static_cast<int>(i)), others));
    }
  }
  std::tie(threshold_, spread_) =
      thresholdAndSpread(scores, options_.overlap.boundary_quantile, 1e-6);
  std::tie(deficit_threshold_, deficit_spread_) =
      thresholdAndSpread(deficits, options_.overlap.deficit_quantile, 1.0);
  stage.finish();
}

GridModel::BoundarySample GridModel::boundarySample(std::size_t i) const
{
  const double radius2 = options_.overlap.boundary_radius * options_.overlap.boundary_radius;
  const int k = options_.overlap.neighbours;
  const std::size_t scattered = static_cast<std::size_t>(options_.overlap.dispersion_neighbours);
  std::vector<float> d2;
  feature_index_.squaredDistances(feature_index_.queryOfRow(static_cast<int>(i)), 0.0f, d2);
  std::vector<std::pair<float, int>> far;
  for (std::size_t j = 0; j < positions_.size(); ++j)
    if ((positions_[j] - positions_[i]).squaredNorm() >= radius2)
      far.emplace_back(d2[j], static_cast<int>(j));
  BoundarySample sample;
  if (static_cast<int>(far.size()) < k) return sample;
  const std::size_t sorted = std::min(far.size(), std::max(static_cast<std::size_t>(k), scattered));
  std::partial_sort(far.begin(), far.begin() + static_cast<long>(sorted), far.end());
  double sum = 0.0;
  std::vector<int> nearest_far;
  for (int j = 0; j < k; ++j)
  {
    sum += std::sqrt(far[static_cast<std::size_t>(j)].first);
    nearest_far.push_back(far[static_cast<std::size_t>(j)].second);
  }
  sample.score = sum / k;
  sample.deficit = deficitOf(rssi_index_.row(static_cast<int>(i)), nearest_far);
  std::vector<int> scatter;
  for (std::size_t j = 0; j < std::min(sorted, scattered); ++j) scatter.push_back(far[j].second);
  sample.dispersion = dispersionOf(scatter);
  return sample;
}

namespace
{
/// Of each access point's readings, the loudest kept by loudestReadings(): the loudest reading
/// far from a scan is nearly always among them, so most scans need not walk all of its readings.
constexpr std::size_t kLoudestKept = 32;

/// The loudest reading of `postings` (shifted: 0 is unheard) among the scans marked `far`;
/// `loudest` is its kLoudestKept loudest readings, loudest first.
float loudestFar(const std::vector<std::pair<float, int>>& loudest,
                 const std::vector<std::pair<int, float>>& postings, const std::vector<char>& far)
{
  for (const auto& [value, scan] : loudest)
    if (far[static_cast<std::size_t>(scan)]) return std::max(0.0f, value);
  if (loudest.size() == postings.size()) return 0.0f;  // every reading was near
  float loudest_far = 0.0f;
  for (const auto& [j, other] : postings)
    if (far[static_cast<std::size_t>(j)]) loudest_far = std::max(loudest_far, other);
  return loudest_far;
}

/// Of each access point the `samples` heard, its kLoudestKept loudest readings (shifted value,
/// scan), loudest first.
std::vector<std::vector<std::pair<float, int>>> loudestReadings(
    const SignalIndex& rssi_index, const std::vector<std::size_t>& samples)
{
  std::vector<char> heard(static_cast<std::size_t>(rssi_index.columns()), 0);
  for (const std::size_t i : samples)
    for (const auto& entry : rssi_index.row(static_cast<int>(i)))
      heard[static_cast<std::size_t>(entry.first)] = 1;
  std::vector<std::vector<std::pair<float, int>>> loudest(heard.size());
  parallelFor(heard.size(),
              [&](std::size_t c)
              {
                if (!heard[c]) return;
                std::vector<std::pair<float, int>>& kept = loudest[c];
                for (const auto& [scan, value] : rssi_index.postings(static_cast<int>(c)))
                  kept.emplace_back(value, scan);
                const std::size_t count = std::min(kLoudestKept, kept.size());
                std::partial_sort(kept.begin(), kept.begin() + static_cast<long>(count), kept.end(),
                                  std::greater<>());
                kept.resize(count);
              });
  return loudest;
}
}  // namespace

void GridModel::calibrateExcess(const std::vector<std::size_t>& samples, ProgressStage& progress)
{
  // As for the distance: a scan of the map against the loudest readings of the scans farther
  // than boundary_radius from it is what a vertex just outside the map's log looks like.
  const double radius2 = options_.overlap.boundary_radius * options_.overlap.boundary_radius;
  const std::vector<std::vector<std::pair<float, int>>> loudest =
      loudestReadings(rssi_index_, samples);
  std::vector<double> sample_excesses(samples.size(), -1.0);  // -1: no scan that far
  parallelFor(samples.size(),
              [&](std::size_t s)
              {
                progress.advance();
                const std::size_t i = samples[s];
                std::vector<char> far(positions_.size());
                bool any_far = false;
                for (std::size_t j = 0; j < positions_.size(); ++j)
                  any_far |= far[j] = (positions_[j] - positions_[i]).squaredNorm() >= radius2;
                if (!any_far) return;
                double excess = 0.0;
                for (const auto& [column, value] : rssi_index_.row(static_cast<int>(i)))
                  excess += excessTerm(static_cast<double>(
                      value - loudestFar(loudest[static_cast<std::size_t>(column)],
                                         rssi_index_.postings(column), far)));
                sample_excesses[s] = excess;
              });
  std::vector<double> excesses;
  for (const double excess : sample_excesses)
    if (excess >= 0.0) excesses.push_back(excess);
  if (excesses.empty()) excesses.push_back(1.0);  // a map smaller than the boundary disc
  std::tie(excess_threshold_, excess_spread_) =
      thresholdAndSpread(excesses, options_.overlap.excess_quantile, 1.0);
}

}  // namespace wifi_map_merge
