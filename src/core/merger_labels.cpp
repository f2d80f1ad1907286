// Merger's labels: the per-vertex decision smoothed along the graph, and its confidence.
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "merger_state.h"

namespace wifi_map_merge
{
using merger_detail::kMarginClip;

namespace
{
/// Margins beyond it are as sure as it (bench/fit_confidence.py's STRENGTH_CAP): an infinite
/// margin must not give a certainty no data was fit on.
constexpr double kStrengthCap = 1000.0;

/// Each vertex's smoothing weights sum to one: an image similar to ten others (repeated
/// textures, long corridors) must not be outvoted ten times over, so disagreeing with all of
/// its neighbours costs at most smoothing_strength, whatever its degree.
std::vector<PlacementEdge> smoothingEdges(const std::vector<std::pair<int, double>>& raw,
                                          double median)
{
  std::vector<PlacementEdge> edges = scaledEdges(raw, median, 1.0);
  double total = 0.0;
  for (const PlacementEdge& edge : edges) total += edge.weight;
  for (PlacementEdge& edge : edges) edge.weight /= std::max(total, 1e-12);
  return edges;
}
}  // namespace

/// Iterated conditional modes over one appearance map's labels: neighbouring images tend to
/// lie on the same side of a map's boundary, so a weighted Potts term pulls each vertex towards
/// its neighbours' label. Unary cost of a label: the negated, clipped margin; the null label's
/// is 0.
class LabelSmoother
{
 public:
  LabelSmoother(Merger::AppearanceState& state, int maps, const OverlapOptions& options)
      : state_(state),
        maps_(maps),
        options_(options),
        lambda_(options.graph_smoothing ? options.smoothing_strength : 0.0),
        median_(medianEdgeWeight(state.adjacency)),
        weights_(state.vertices.size()),
        weighed_(state.vertices.size(), 0)
  {
  }

  /// Every vertex from its own evidence, swept until nothing changes.
  void sweepAll()
  {
    const std::size_t count = state_.vertices.size();
    std::vector<int> labels(count);
    for (std::size_t v = 0; v < count; ++v) labels[v] = bestUnary(v);
    for (int sweep = 0; sweep < 20 && lambda_ > 0.0; ++sweep)
    {
      bool changed = false;
      for (std::size_t v = 0; v < count; ++v)
      {
        const int best = bestLabel(v, labels);
        changed |= best != labels[v];
        labels[v] = best;
      }
      if (!changed) break;
    }
    for (std::size_t v = 0; v < count; ++v) settle(v, labels);
  }

  /// Vertices added or re-read since the last decision, and the ends of new edges, start from
  /// their own evidence; the rest keep their labels. Changes spread through a work list, so
  /// adding a vertex costs its neighbourhood, not the map.
  void spreadFromUnsettled()
  {
    const std::size_t count = state_.vertices.size();
    std::vector<int> labels = state_.label;
    std::vector<char> queued(count, 0), touched(count, 0);
    std::deque<std::size_t> work;
    auto enqueue = [&](std::size_t v)
    {
      if (!queued[v]) work.push_back(v);
      queued[v] = 1;
    };
    for (const int d : state_.unsettled)
    {
      const std::size_t v = static_cast<std::size_t>(d);
      labels[v] = bestUnary(v);
      enqueue(v);
      for (const auto& [n, w] : state_.adjacency[v]) enqueue(static_cast<std::size_t>(n));
    }
    std::size_t budget = 20 * work.size();
    while (!work.empty() && lambda_ > 0.0 && budget-- > 0)
    {
      const std::size_t v = work.front();
      work.pop_front();
      queued[v] = 0;
      touched[v] = 1;
      const int best = bestLabel(v, labels);
      if (best == labels[v]) continue;
      labels[v] = best;
      for (const auto& [n, w] : state_.adjacency[v]) enqueue(static_cast<std::size_t>(n));
    }
    for (const int d : state_.unsettled) touched[static_cast<std::size_t>(d)] = 1;
    for (std::size_t v = 0; v < count; ++v)
      if (touched[v])
      {
        settle(v, labels);
        for (const auto& [n, w] : state_.adjacency[v]) settle(static_cast<std::size_t>(n), labels);
      }
  }

 private:
  double unary(std::size_t v, int label) const
  {
    return label < 0 ? 0.0
                     : -std::clamp(state_.evidence[v][static_cast<std::size_t>(label)].margin,
                                   -kMarginClip, kMarginClip);
  }
  int bestUnary(std::size_t v) const
  {
    int best = -1;
    for (int m = 0; m < maps_; ++m)
      if (unary(v, m) < unary(v, best)) best = m;
    return best;
  }
  const std::vector<PlacementEdge>& edgesOf(std::size_t v)  // weighed when first needed
  {
    if (!weighed_[v]) weights_[v] = smoothingEdges(state_.adjacency[v], median_);
    weighed_[v] = 1;
    return weights_[v];
  }
  /// Every label's cost at v (label l at [l + 1]) in one pass over v's edges: each label's sum
  /// takes the same terms in the same order as when summed alone, so the costs are exact.
  const std::vector<double>& costs(std::size_t v, const std::vector<int>& labels)
  {
    costs_.resize(static_cast<std::size_t>(maps_) + 1);
    for (int l = -1; l < maps_; ++l) costs_[static_cast<std::size_t>(l + 1)] = unary(v, l);
    for (const PlacementEdge& edge : edgesOf(v))
    {
      const int theirs = labels[static_cast<std::size_t>(edge.neighbour)];
      for (int l = -1; l < maps_; ++l)
        costs_[static_cast<std::size_t>(l + 1)] += lambda_ * edge.weight * (theirs != l);
    }
    return costs_;
  }
  int bestLabel(std::size_t v, const std::vector<int>& labels)
  {
    const std::vector<double>& c = costs(v, labels);
    int best = labels[v];
    for (int l = -1; l < maps_; ++l)
      if (c[static_cast<std::size_t>(l + 1)] < c[static_cast<std::size_t>(best + 1)] - 1e-12)
        best = l;
    return best;
  }
  /// log(1 + |margin|) of the vertex's own margin in its label's grid map, or for a vertex
  /// outside, in the grid map it came closest to: the confidence's own-evidence term. Unclipped
  /// (the decision's clip at kMarginClip capped the confidence at 0.87 where nearly half of the
  /// vertices were right 93-97 % of the time); the log keeps a margin of -50 from counting
  /// seventeen times one of -3.
  double marginStrength(std::size_t v, int label) const
  {
    double margin = -kMarginClip;  // no grid map: as far as the clip
    if (label >= 0)
      margin = state_.evidence[v][static_cast<std::size_t>(label)].margin;
    else if (maps_ > 0)
    {
      margin = -std::numeric_limits<double>::infinity();
      for (int m = 0; m < maps_; ++m)
        margin = std::max(margin, state_.evidence[v][static_cast<std::size_t>(m)].margin);
    }
    return std::log1p(std::min(std::abs(margin), kStrengthCap));
  }
  /// Takes the vertex's label with its gap (the cost of the best other label less its own)
  /// and the calibrated confidence.
  void settle(std::size_t v, const std::vector<int>& labels)
  {
    const std::vector<double>& c = costs(v, labels);
    double alternative = std::numeric_limits<double>::infinity();
    for (int l = -1; l < maps_; ++l)
      if (l != labels[v]) alternative = std::min(alternative, c[static_cast<std::size_t>(l + 1)]);
    const double gap = std::isfinite(alternative)
                           ? alternative - c[static_cast<std::size_t>(labels[v] + 1)]
                           : kMarginClip;
    state_.gap[v] = gap;
    state_.confidence[v] = options_.confidence.probability(gap, marginStrength(v, labels[v]));
    if (labels[v] != state_.label[v])
    {
      state_.label[v] = labels[v];
      state_.markStale(static_cast<int>(v));
    }
  }

  Merger::AppearanceState& state_;
  const int maps_;
  const OverlapOptions& options_;
  const double lambda_;
  const double median_;
  std::vector<std::vector<PlacementEdge>> weights_;
  std::vector<char> weighed_;
  std::vector<double> costs_;  ///< costs()'s answer
};

void Merger::smoothLabels(AppearanceState& state, bool everything)
{
  // A map nothing new reached keeps its labels; building the smoother (the median edge weight
  // of the whole map) for it cost every merge the size of every appearance map.
  if (!everything && state.unsettled.empty()) return;
  LabelSmoother smoother(state, static_cast<int>(grid_models_.size()), options_.overlap);
  if (everything)
    smoother.sweepAll();
  else
    smoother.spreadFromUnsettled();
  state.unsettled.clear();
}

}  // namespace wifi_map_merge
