#include "wifi_map_merge/core/placement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace wifi_map_merge
{
PlacementResult regressPosition(const Gmm& aggregated, const Neighbours& neighbours,
                                const GridModel& model, double distance_power)
{
  PlacementResult result;
  const auto& positions = model.positions();
  // A scan added since the forest was trained (GridModel::extend) lies where the forest may
  // never have voted: it gets the best density of the vertex's trained neighbours (1 if none),
  // as if the forest agreed with it, rather than the near-zero tail of clusters it never saw.
  constexpr double kUntrained = -1.0;
  const auto trained = static_cast<int>(model.scansInForest());
  std::vector<double> densities;
  double best_trained = 0.0;
  for (const int scan : neighbours.scans)
  {
    const bool untrained = scan >= trained && !aggregated.components.empty();
    densities.push_back(untrained ? kUntrained
                                  : aggregated.pdf(positions[static_cast<std::size_t>(scan)]));
    best_trained = std::max(best_trained, densities.back());
  }
  if (best_trained <= 0.0) best_trained = 1.0;  // read only for untrained scans
  std::vector<double> weights;
  double total = 0.0;
  for (std::size_t i = 0; i < neighbours.scans.size(); ++i)
  {
    const double density = densities[i] == kUntrained ? best_trained : densities[i];
    const double match =
        distance_power > 0.0 && i < neighbours.distances.size()
            ? std::pow(static_cast<double>(neighbours.distances[i]) + 1e-6, -distance_power)
            : 1.0;
    weights.push_back(density * match);
    total += weights.back();
  }
  if (!(total > 1e-300))
  {
    weights.clear();
    total = 0.0;
    for (const float d : neighbours.distances)
    {
      weights.push_back(1.0 / (static_cast<double>(d) + 1e-6));
      total += weights.back();
    }
  }
  if (!(total > 0.0)) return result;
  for (std::size_t i = 0; i < weights.size(); ++i)
    result.position +=
        weights[i] / total * positions[static_cast<std::size_t>(neighbours.scans[i])];
  double spread = 0.0;
  for (std::size_t i = 0; i < weights.size(); ++i)
    spread +=
        weights[i] / total *
        (positions[static_cast<std::size_t>(neighbours.scans[i])] - result.position).squaredNorm();
  result.sigma = std::sqrt(spread);
  return result;
}

PlacementResult ownEstimate(const VertexEvidence& evidence, const GridModel& model,
                            double distance_power)
{
  return evidence.own ? *evidence.own
                      : regressPosition(evidence.gmm, evidence.neighbours, model, distance_power);
}

double estimateVariance(const PlacementResult& own)
{
  const double sigma = std::max(own.sigma, kMinEstimateSigma);
  return sigma * sigma;
}

double neighbourOffsetVariance(const std::vector<PlacementResult>& own,
                               const std::vector<std::vector<PlacementEdge>>& adjacency)
{
  double squared_offsets = 0.0, variances = 0.0;
  std::size_t edges = 0;
  for (std::size_t v = 0; v < adjacency.size(); ++v)
    for (const PlacementEdge& edge : adjacency[v])
    {
      const std::size_t n = static_cast<std::size_t>(edge.neighbour);
      if (n <= v) continue;
      squared_offsets += (own[v].position - own[n].position).squaredNorm();
      variances += estimateVariance(own[v]) + estimateVariance(own[n]);
      ++edges;
    }
  if (edges == 0) return kMinNeighbourOffsetVariance;
  return std::max(kMinNeighbourOffsetVariance,
                  (squared_offsets - variances) / static_cast<double>(edges));
}

PlacementResult fuseWithNeighbours(int vertex, const std::vector<PlacementResult>& own,
                                   const std::vector<std::vector<PlacementEdge>>& adjacency,
                                   double offset_variance)
{
  // The neighbours' own estimates, not their fused ones: each is then an independent
  // measurement (iterating to a Gauss-Markov field lets one aliased edge drag whole chains).
  const std::size_t self = static_cast<std::size_t>(vertex);
  double precision = 1.0 / estimateVariance(own[self]);
  Eigen::Vector2d weighted = precision * own[self].position;
  for (const PlacementEdge& edge : adjacency[self])
  {
    const PlacementResult& neighbour = own[static_cast<std::size_t>(edge.neighbour)];
    const double w = edge.weight / (offset_variance + estimateVariance(neighbour));
    weighted += w * neighbour.position;
    precision += w;
  }
  PlacementResult fused;
  fused.position = weighted / precision;
  fused.sigma = std::sqrt(1.0 / precision);
  return fused;
}

void placeOnGraph(const std::vector<PlacementResult>& own,
                  const std::vector<std::vector<PlacementEdge>>& adjacency, double offset_variance,
                  const std::vector<int>& work, std::vector<PlacementResult>& results,
                  double epsilon, int max_iterations)
{
  // Cauchy weight of a squared residual in units of its scale: 1 / (1 + r^2 / c^2).
  const auto cauchy = [](double squared, double scale)
  { return 1.0 / (1.0 + squared / (scale * scale)); };
  for (int iteration = 0; iteration < std::max(1, max_iterations); ++iteration)
  {
    double moved = 0.0;
    for (const int v : work)
    {
      const std::size_t i = static_cast<std::size_t>(v);
      const double variance = estimateVariance(own[i]);
      const Eigen::Vector2d current = results[i].position;
      double precision =
          cauchy((current - own[i].position).squaredNorm() / variance, kGraphUnaryScale) / variance;
      Eigen::Vector2d weighted = precision * own[i].position;
      for (const PlacementEdge& edge : adjacency[i])
      {
        const Eigen::Vector2d& there = results[static_cast<std::size_t>(edge.neighbour)].position;
        const double w = edge.weight / offset_variance *
                         cauchy((current - there).squaredNorm() / offset_variance, kGraphEdgeScale);
        weighted += w * there;
        precision += w;
      }
      results[i].position = weighted / precision;
      results[i].sigma = std::sqrt(1.0 / precision);
      moved += (results[i].position - current).norm();
    }
    if (work.empty() || moved / static_cast<double>(work.size()) < epsilon) break;
  }
}

Neighbours unionOfNeighbours(const Neighbours& a, const Neighbours& b)
{
  Neighbours both;
  auto add = [&both](const Neighbours& list)
  {
    if (list.distances.empty()) return;
    const float nearest = list.distances.front() + 1e-6f;
    for (std::size_t i = 0; i < list.scans.size() && i < list.distances.size(); ++i)
    {
      const float relative = (list.distances[i] + 1e-6f) / nearest;
      const auto found = std::find(both.scans.begin(), both.scans.end(), list.scans[i]);
      if (found == both.scans.end())
      {
        both.scans.push_back(list.scans[i]);
        both.distances.push_back(relative);
      }
      else
      {
        float& distance = both.distances[static_cast<std::size_t>(found - both.scans.begin())];
        distance = std::min(distance, relative);
      }
    }
  };
  add(a);
  add(b);
  return both;
}

Gmm aggregateGmm(int vertex, const std::vector<VertexEvidence>& evidence,
                 const std::vector<std::vector<PlacementEdge>>& adjacency,
                 const std::vector<Eigen::Vector2d>* positions, double r_max)
{
  const std::size_t self = static_cast<std::size_t>(vertex);
  // Components of the vertex and its neighbours, summed per cluster below.
  std::vector<GmmComponent> weights;
  auto add = [&](const Gmm& gmm, double scale)
  {
    for (GmmComponent c : gmm.components)
    {
      c.weight *= scale;
      weights.push_back(c);
    }
  };
  add(evidence[self].gmm, 1.0);
  for (const PlacementEdge& edge : adjacency[self])
  {
    if (positions &&
        ((*positions)[self] - (*positions)[static_cast<std::size_t>(edge.neighbour)]).norm() >=
            r_max)
      continue;
    add(evidence[static_cast<std::size_t>(edge.neighbour)].gmm, edge.weight);
  }
  std::sort(weights.begin(), weights.end(),
            [](const auto& a, const auto& b) { return a.cluster < b.cluster; });
  Gmm aggregated;
  aggregated.sigma = evidence[self].gmm.sigma;
  for (std::size_t i = 0; i < weights.size();)
  {
    GmmComponent component = weights[i];
    component.weight = 0.0;
    for (; i < weights.size() && weights[i].cluster == component.cluster; ++i)
      component.weight += weights[i].weight;
    aggregated.components.push_back(component);
  }
  return aggregated;
}

double medianEdgeWeight(const std::vector<std::vector<std::pair<int, double>>>& raw)
{
  std::vector<double> all;
  std::size_t total = 0;
  for (const auto& edges : raw) total += edges.size();
  all.reserve(total);
  for (const auto& edges : raw)
    for (const auto& [neighbour, weight] : edges) all.push_back(weight);
  if (all.empty()) return 1.0;
  std::nth_element(all.begin(), all.begin() + static_cast<long>(all.size() / 2), all.end());
  return std::max(all[all.size() / 2], 1e-9);
}

std::vector<PlacementEdge> scaledEdges(const std::vector<std::pair<int, double>>& raw,
                                       double median, double neighbour_weight)
{
  std::vector<PlacementEdge> scaled;
  scaled.reserve(raw.size());
  for (const auto& [neighbour, weight] : raw)
    scaled.push_back(PlacementEdge{neighbour, neighbour_weight * std::min(1.0, weight / median)});
  return scaled;
}

std::vector<std::vector<PlacementEdge>> aggregationWeights(
    const std::vector<std::vector<std::pair<int, double>>>& raw, double neighbour_weight)
{
  const double median = medianEdgeWeight(raw);
  std::vector<std::vector<PlacementEdge>> scaled;
  scaled.reserve(raw.size());
  for (const auto& edges : raw) scaled.push_back(scaledEdges(edges, median, neighbour_weight));
  return scaled;
}

std::vector<std::vector<PlacementEdge>> capNeighbourWeight(
    std::vector<std::vector<PlacementEdge>> adjacency, double cap)
{
  for (auto& edges : adjacency)
  {
    double total = 0.0;
    for (const PlacementEdge& edge : edges) total += edge.weight;
    if (total > cap && total > 0.0)
      for (PlacementEdge& edge : edges) edge.weight *= cap / total;
  }
  return adjacency;
}

double maximumNeighbourDistance(const std::vector<Eigen::Vector2d>& positions,
                                const std::vector<std::vector<PlacementEdge>>& adjacency)
{
  std::vector<double> distances;
  for (std::size_t v = 0; v < adjacency.size(); ++v)
    for (const PlacementEdge& edge : adjacency[v])
      if (static_cast<std::size_t>(edge.neighbour) > v)
        distances.push_back(
            (positions[v] - positions[static_cast<std::size_t>(edge.neighbour)]).norm());
  if (distances.empty()) return std::numeric_limits<double>::infinity();
  const double mean = std::accumulate(distances.begin(), distances.end(), 0.0) / distances.size();
  double variance = 0.0;
  for (const double d : distances) variance += (d - mean) * (d - mean);
  variance /= static_cast<double>(distances.size());
  return mean + 3.0 * std::sqrt(variance);
}

namespace
{
/// Leaves out the components at r_max or more from the vertex's position; keeps the
/// mixture whole when that would leave nothing.
Gmm pruneFarComponents(const Gmm& gmm, const Eigen::Vector2d& position, double r_max)
{
  Gmm kept;
  kept.sigma = gmm.sigma;
  for (const GmmComponent& c : gmm.components)
    if ((c.mean - position).norm() < r_max) kept.components.push_back(c);
  return kept.components.empty() ? gmm : kept;
}

Gmm normalised(Gmm gmm)
{
  gmm.normalise();
  return gmm;
}
}  // namespace

std::vector<PlacementResult> placeVertices(const std::vector<VertexEvidence>& evidence,
                                           const std::vector<std::vector<PlacementEdge>>& adjacency,
                                           const GridModel& model, const RefinementOptions& options,
                                           std::vector<PlacementResult> previous,
                                           const std::vector<int>* active, double* r_max_used)
{
  const std::size_t count = evidence.size();
  const std::vector<std::vector<PlacementEdge>> no_edges(options.use_edges ? 0 : count);
  const auto& graph = options.use_edges ? adjacency : no_edges;

  std::vector<int> all(count);
  std::iota(all.begin(), all.end(), 0);
  const std::vector<int>& work = active ? *active : all;
  std::vector<PlacementResult> results =
      previous.size() == count ? std::move(previous) : std::vector<PlacementResult>(count);
  if (options.use_edges && options.method != RefinementMethod::kMixture)
  {
    std::vector<PlacementResult> own(count);
    for (std::size_t v = 0; v < count; ++v)
      own[v] = ownEstimate(evidence[v], model, options.distance_power);
    const double offset_variance = neighbourOffsetVariance(own, graph);
    if (options.method == RefinementMethod::kFusion)
    {
      for (const int v : work)
        results[static_cast<std::size_t>(v)] = fuseWithNeighbours(v, own, graph, offset_variance);
      return results;
    }
    // The whole graph: the work and its neighbours move, starting from their one-hop fusion
    // (new vertices) or where they were; the rest hold still.
    std::vector<char> moving(count, 0);
    std::vector<int> region;
    const auto join = [&](int v)
    {
      if (!moving[static_cast<std::size_t>(v)]) region.push_back(v);
      moving[static_cast<std::size_t>(v)] = 1;
    };
    for (const int v : work)
    {
      join(v);
      for (const PlacementEdge& edge : graph[static_cast<std::size_t>(v)]) join(edge.neighbour);
    }
    for (const int v : work)
      results[static_cast<std::size_t>(v)] = fuseWithNeighbours(v, own, graph, offset_variance);
    placeOnGraph(own, graph, offset_variance, region, results, options.epsilon,
                 options.max_iterations);
    return results;
  }
  // Initial estimate: the aggregated mixture without pruning (the paper's bootstrap).
  for (const int v : work)
    results[static_cast<std::size_t>(v)] = regressPosition(
        normalised(aggregateGmm(v, evidence, graph, nullptr, 0.0)),
        evidence[static_cast<std::size_t>(v)].neighbours, model, options.distance_power);
  if (!options.use_edges || !options.prune || work.empty()) return results;

  std::vector<Eigen::Vector2d> positions(count);
  for (std::size_t v = 0; v < count; ++v) positions[v] = results[v].position;
  const double r_max = maximumNeighbourDistance(positions, graph);
  if (r_max_used) *r_max_used = r_max;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration)
  {
    double moved = 0.0;
    std::vector<PlacementResult> next = results;
    for (const int v : work)
    {
      const std::size_t i = static_cast<std::size_t>(v);
      const Gmm aggregated = normalised(aggregateGmm(v, evidence, graph, &positions, r_max));
      next[i] = regressPosition(pruneFarComponents(aggregated, positions[i], r_max),
                                evidence[i].neighbours, model, options.distance_power);
      moved += (next[i].position - positions[i]).norm();
    }
    results = std::move(next);
    for (const int v : work)
      positions[static_cast<std::size_t>(v)] = results[static_cast<std::size_t>(v)].position;
    if (moved / static_cast<double>(work.size()) < options.epsilon) break;
  }
  return results;
}

}  // namespace wifi_map_merge
