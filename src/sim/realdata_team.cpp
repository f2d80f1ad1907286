// The grid part of a real database dealt between several grid robots (sim/realdata.h).
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "wifi_map_merge/sim/realdata.h"
#include "wifi_map_merge/sim/rng.h"

namespace wifi_map_merge
{
namespace sim
{
namespace
{
constexpr int kBisections = 40;

/// The assignment for bands of half-width `w` (quantiles) around the boundaries k / robots.
RecordSplit deal(const std::vector<double>& coordinates, const std::vector<double>& sorted,
                 const std::vector<double>& draws, int robots, double w)
{
  const auto at = [&](double q)
  {
    const double clamped = std::clamp(q, 0.0, 1.0);
    return sorted[static_cast<std::size_t>(std::lround(clamped * (sorted.size() - 1)))];
  };
  RecordSplit split;
  split.robot_of.assign(coordinates.size(), 0);
  std::vector<std::vector<int>> in_band(robots - 1, std::vector<int>(robots, 0));
  std::vector<int> totals(robots, 0);
  for (std::size_t i = 0; i < coordinates.size(); ++i)
  {
    const double c = coordinates[i];
    int robot = 0;
    for (int k = 1; k < robots; ++k) robot += c >= at(static_cast<double>(k) / robots);
    for (int k = 1; k < robots && w > 0.0; ++k)
    {
      const double q = static_cast<double>(k) / robots;
      if (c < at(q - w) || c > at(q + w)) continue;
      robot = draws[i] < 0.5 ? k - 1 : k;
      ++in_band[k - 1][robot];
      break;
    }
    split.robot_of[i] = robot;
    ++totals[robot];
  }
  for (int k = 1; k < robots; ++k)
  {
    const auto share = [&](int r)
    { return totals[r] ? double(in_band[k - 1][r]) / totals[r] : 0.0; };
    split.common_area.push_back(std::max(share(k - 1), share(k)));
  }
  return split;
}

double meanCommon(const RecordSplit& split)
{
  return std::accumulate(split.common_area.begin(), split.common_area.end(), 0.0) /
         static_cast<double>(split.common_area.size());
}
}  // namespace

RecordSplit splitRecords(const std::vector<double>& coordinates, int robots, double common,
                         Rng& rng)
{
  if (robots < 2 || robots > 3)
    throw std::invalid_argument("realdata: grid-robots must be 2 or 3, got " +
                                std::to_string(robots));
  if (!(common >= 0.0 && common <= 0.9))
    throw std::invalid_argument("realdata: common-area must be in [0, 0.9], got " +
                                std::to_string(common));
  if (coordinates.size() < static_cast<std::size_t>(2 * robots))
    throw std::invalid_argument("realdata: " + std::to_string(coordinates.size()) +
                                " grid records are too few for " + std::to_string(robots) +
                                " robots");
  std::vector<double> sorted = coordinates;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> draws;  // one per record, fixed, so the bisection sees one deal
  for (std::size_t i = 0; i < coordinates.size(); ++i) draws.push_back(rng.uniform());
  if (common == 0.0) return deal(coordinates, sorted, draws, robots, 0.0);
  // Bands may touch (3 robots) beyond 1 / (2 robots); a record then goes to the first band.
  double lo = 0.0, hi = 0.5 / (robots - 1);
  RecordSplit best = deal(coordinates, sorted, draws, robots, hi);
  if (meanCommon(best) < common)
    throw std::invalid_argument("realdata: common area " + std::to_string(common) +
                                " is beyond reach (at most " + std::to_string(meanCommon(best)) +
                                ")");
  for (int i = 0; i < kBisections; ++i)
  {
    const double w = 0.5 * (lo + hi);
    RecordSplit split = deal(coordinates, sorted, draws, robots, w);
    const double value = meanCommon(split);
    if (std::abs(value - common) < std::abs(meanCommon(best) - common)) best = split;
    (value > common ? hi : lo) = w;
  }
  return best;
}

}  // namespace sim
}  // namespace wifi_map_merge
