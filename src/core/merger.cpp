#include "wifi_map_merge/core/merger.h"

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/parallel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <limits>
#include <set>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace wifi_map_merge
{
namespace
{
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double medianOf(std::vector<double> values)
{
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

constexpr double kMarginClip = 3.0;
}  // namespace

/// One vertex's evidence in one grid map.
struct MapEvidence
{
  FeatureVector row;
  float outside_energy = 0.0f;
  OverlapParts parts;
  double margin = -std::numeric_limits<double>::infinity();
  VertexEvidence placement;
};

struct Merger::AppearanceState
{
  std::string name;
  std::vector<AppearanceVertex> vertices;
  std::unordered_map<VertexId, int> index_of;
  std::vector<std::vector<std::pair<int, double>>> adjacency;  ///< raw similarity weights
  std::vector<std::vector<MapEvidence>> evidence;              ///< [vertex][grid map]
  std::vector<char> evaluated;
  std::vector<int> label;  ///< -1: the null label; else an index into grid_models_
  std::vector<double> confidence;
  std::vector<double> gap;  ///< cost of the best other label less that of the chosen one
  std::vector<PlacementResult> placement;
  std::vector<char> placement_stale;
  std::vector<double> offsets;  ///< per grid map: dB added to this robot's readings
  std::vector<double> distance_weights;  ///< per grid map: GridModel::distanceWeight
  /// per grid map: access points it never heard that this robot hears where the two overlap
  std::vector<std::unordered_set<std::string>> new_access_points;
  std::size_t offsets_vertex_count = 0;
  bool offsets_stale = true;
  std::vector<int> unsettled;  ///< added or re-read vertices and ends of new edges since the last decision

  void markStale(int v)
  {
    placement_stale[static_cast<std::size_t>(v)] = 1;
    for (const auto& [n, w] : adjacency[static_cast<std::size_t>(v)]) placement_stale[static_cast<std::size_t>(n)] = 1;
  }
  void invalidateAll()
  {
    std::fill(evaluated.begin(), evaluated.end(), 0);
    std::fill(placement_stale.begin(), placement_stale.end(), 1);
    offsets_stale = true;
  }
};

Merger::Merger(const EngineOptions& options) : options_(options) { options_.validate(); }
Merger::~Merger() = default;

void Merger::setGridMap(const GridWifiMap& map)
{
  const auto start = Clock::now();
  const auto model = GridModel::train(map, options_);
  setGridModel(model);
  times_.train += secondsSince(start);
  times_.training += model->trainingTimes();
}

void Merger::setGridModel(std::shared_ptr<const GridModel> model)
{
  if (!model) throw std::invalid_argument("setGridModel: null model");
  if (!isValidMapName(model->name()))
    throw std::invalid_argument("grid map name '" + model->name() + "' is not [a-z0-9_]+");
  const auto same = std::find_if(grid_models_.begin(), grid_models_.end(),
                                 [&](const auto& m) { return m->name() == model->name(); });
  if (same != grid_models_.end())
    *same = std::move(model);
  else
    grid_models_.push_back(std::move(model));
  for (auto& [name, state] : appearance_) state->invalidateAll();
}

void Merger::removeGridMap(const std::string& name)
{
  const auto before = grid_models_.size();
  grid_models_.erase(std::remove_if(grid_models_.begin(), grid_models_.end(),
                                    [&](const auto& m) { return m->name() == name; }),
                     grid_models_.end());
  if (grid_models_.size() == before) return;
  for (auto& [appearance, state] : appearance_)
  {
    state->invalidateAll();
    std::fill(state->label.begin(), state->label.end(), -1);
  }
}

void Merger::addVertices(const std::string& appearance_map, const std::vector<AppearanceVertex>& vertices,
                         const std::vector<AppearanceEdge>& edges)
{
  auto& slot = appearance_[appearance_map];
  if (!slot)
  {
    slot = std::make_unique<AppearanceState>();
    slot->name = appearance_map;
  }
  AppearanceState& state = *slot;
  // Validate the whole call first so a bad edge adds nothing.
  std::set<VertexId> known;
  for (const auto& v : vertices) known.insert(v.id);
  for (const AppearanceEdge& e : edges)
  {
    for (const VertexId end : {e.source, e.target})
      if (!known.count(end) && !state.index_of.count(end))
        throw std::invalid_argument("appearance map '" + appearance_map + "': edge " +
                                    std::to_string(e.source) + "-" + std::to_string(e.target) +
                                    " names unknown vertex " + std::to_string(end));
    if (!(e.weight > 0.0) || !std::isfinite(e.weight))
      throw std::invalid_argument("appearance map '" + appearance_map + "': edge " +
                                  std::to_string(e.source) + "-" + std::to_string(e.target) +
                                  " has weight <= 0");
    if (e.source == e.target)
      throw std::invalid_argument("appearance map '" + appearance_map + "': edge joins vertex " +
                                  std::to_string(e.source) + " to itself");
  }
  for (const AppearanceVertex& vertex : vertices)
  {
    const auto found = state.index_of.find(vertex.id);
    int index = 0;
    if (found != state.index_of.end())
    {
      index = found->second;
      state.vertices[static_cast<std::size_t>(index)] = vertex;
      state.evaluated[static_cast<std::size_t>(index)] = 0;
    }
    else
    {
      index = static_cast<int>(state.vertices.size());
      state.index_of.emplace(vertex.id, index);
      state.vertices.push_back(vertex);
      state.adjacency.emplace_back();
      state.evidence.emplace_back();
      state.evaluated.push_back(0);
      state.label.push_back(-1);
      state.confidence.push_back(0.0);
      state.gap.push_back(0.0);
      state.placement.emplace_back();
      state.placement_stale.push_back(1);
    }
    state.markStale(index);
    state.unsettled.push_back(index);
  }
  for (const AppearanceEdge& e : edges)
  {
    const int a = state.index_of.at(e.source);
    const int b = state.index_of.at(e.target);
    state.unsettled.push_back(a);
    state.unsettled.push_back(b);
    auto& edges_of_a = state.adjacency[static_cast<std::size_t>(a)];
    const auto existing = std::find_if(edges_of_a.begin(), edges_of_a.end(), [&](const auto& p) { return p.first == b; });
    if (existing != edges_of_a.end())
    {
      existing->second = e.weight;
      auto& edges_of_b = state.adjacency[static_cast<std::size_t>(b)];
      std::find_if(edges_of_b.begin(), edges_of_b.end(), [&](const auto& p) { return p.first == a; })->second = e.weight;
    }
    else
    {
      edges_of_a.emplace_back(b, e.weight);
      state.adjacency[static_cast<std::size_t>(b)].emplace_back(a, e.weight);
    }
    state.markStale(a);
    state.markStale(b);
  }
}

void Merger::estimateCardOffsets(AppearanceState& state)
{
  // Cards differ by a few dB (Sec. II's hardware differences); a constant shift moves every
  // reading of one robot and defeats distance-based overlap tests. Estimate it from the
  // differences between the robot's readings and those of the grid scans nearest in signal
  // space, over the access points both heard. Only vertices that match one place of the map
  // vote: those whose differences are most alike (smallest spread about their median). The
  // spread does not depend on the offset, so a robot mostly outside the map, which hears the
  // map's access points weaker by amounts that vary with the access point, does not drag the
  // offset towards its own weakness (a median over all vertices would, and outside vertices
  // would then look inside).
  state.offsets.assign(grid_models_.size(), 0.0);
  state.offsets_vertex_count = state.vertices.size();
  state.offsets_stale = false;
  if (!options_.overlap.estimate_card_offset) return;
  constexpr std::size_t kMinShared = 4;  // differences a vertex needs to vote
  constexpr std::size_t kMinVoters = 5;
  constexpr double kVotingShare = 0.25;  // of the vertices with enough shared access points
  const std::size_t stride = std::max<std::size_t>(1, state.vertices.size() / 300);
  // A sampled vertex's vote: the spread of its differences about their median, and the median.
  struct Vote
  {
    double spread = std::nan("");
    double median = 0.0;
  };
  for (std::size_t m = 0; m < grid_models_.size(); ++m)
  {
    const GridModel& model = *grid_models_[m];
    FeatureOptions features = model.options().features;
    double offset = 0.0;
    for (int iteration = 0; iteration < 3; ++iteration)
    {
      features.rssi_offset_db = offset;
      const std::size_t sampled = (state.vertices.size() + stride - 1) / stride;
      std::vector<Vote> votes(sampled);
      parallelFor(sampled, [&](std::size_t s) {
        const auto& readings = state.vertices[s * stride].readings;
        float outside = 0.0f;
        const FeatureVector row = featureRow(readings, model.accessPoints(), features, &outside);
        const Neighbours nearest = model.nearest(row, outside, 3);
        std::vector<double> differences;
        for (const WifiReading& reading : readings)
        {
          const int column = model.accessPoints().find(reading.bssid);
          if (column < 0) continue;
          for (const int scan : nearest.scans)
          {
            const float heard = model.rssiAt(scan, column);
            if (heard > static_cast<float>(kUnheardRssi)) differences.push_back(reading.rssi + offset - heard);
          }
        }
        if (differences.size() < kMinShared * nearest.scans.size()) return;
        Vote& vote = votes[s];
        vote.median = medianOf(differences);
        for (double& d : differences) d = std::abs(d - vote.median);
        vote.spread = medianOf(differences);
      });
      std::vector<std::pair<double, double>> candidates;
      for (const Vote& vote : votes)
        if (!std::isnan(vote.spread)) candidates.emplace_back(vote.spread, vote.median);
      const std::size_t voters =
          std::max(kMinVoters,
                   static_cast<std::size_t>(kVotingShare * static_cast<double>(candidates.size())));
      if (candidates.size() < voters) break;
      std::nth_element(candidates.begin(), candidates.begin() + static_cast<long>(voters - 1),
                       candidates.end());
      std::vector<double> residuals;
      for (std::size_t i = 0; i < voters; ++i) residuals.push_back(candidates[i].second);
      offset -= medianOf(residuals);
    }
    state.offsets[m] = offset;
  }
}

void Merger::estimateNewAccessPoints(AppearanceState& state) const
{
  // A grid map is a survey of its day: access points installed since (or filtered out by the
  // grid robot's scanner) are heard by the camera robot wherever the two overlap, and would
  // count as excess on every vertex. An access point of an area the map does not cover is
  // heard only near that area, by few of the vertices the map's own access points call inside.
  constexpr std::size_t kMinQuiet = 20;
  constexpr double kNewShare = 0.3;
  state.new_access_points.assign(grid_models_.size(), {});
  if (!options_.overlap.ignore_new_access_points) return;
  const std::size_t stride = std::max<std::size_t>(1, state.vertices.size() / 300);
  for (std::size_t m = 0; m < grid_models_.size(); ++m)
  {
    const GridModel& model = *grid_models_[m];
    if (model.usesClassifier()) continue;
    std::size_t quiet = 0;
    std::unordered_map<std::string, std::size_t> heard_when_quiet;
    for (std::size_t v = 0; v < state.vertices.size(); v += stride)
    {
      std::vector<WifiReading> known, unknown;
      for (const WifiReading& reading : state.vertices[v].readings)
        (model.accessPoints().find(reading.bssid) >= 0 ? known : unknown).push_back(reading);
      // Far from the map a vertex hears few of its access points, all faint: "quiet" also
      // needs most of what it hears to be known to the map.
      if (known.size() <= unknown.size() || model.excessMargin(known, state.offsets[m]) <= 0.0)
        continue;
      ++quiet;
      for (const WifiReading& reading : unknown) ++heard_when_quiet[reading.bssid];
    }
    if (quiet < kMinQuiet) continue;
    for (const auto& [bssid, count] : heard_when_quiet)
      if (static_cast<double>(count) >= kNewShare * static_cast<double>(quiet))
        state.new_access_points[m].insert(bssid);
  }
}

const std::vector<WifiReading>& Merger::readingsFor(const AppearanceState& state, std::size_t v,
                                                    std::size_t m,
                                                    std::vector<WifiReading>& buffer) const
{
  const std::vector<WifiReading>& readings = state.vertices[v].readings;
  if (m >= state.new_access_points.size() || state.new_access_points[m].empty()) return readings;
  buffer.clear();
  for (const WifiReading& reading : readings)
    if (!state.new_access_points[m].count(reading.bssid)) buffer.push_back(reading);
  return buffer;
}

void Merger::estimateDistanceWeights(AppearanceState& state) const
{
  // Signal distance and excess strength are two views of one question. On a robot whose
  // readings differ from the grid robot's (another phone, another day, access points gone)
  // they disagree on many of the vertices either calls inside: distance is the one that
  // breaks (it counts every difference; excess only readings louder than the map ever heard).
  // Excess is blind where a robot hears the map's access points only weaker (behind walls, in
  // rooms without access points of their own): such a vertex, called inside by excess alone,
  // whose graph neighbours both parts call outside is that blind spot, not a broken distance.
  state.distance_weights.assign(grid_models_.size(), 1.0);
  if (!options_.overlap.adapt_distance_weight || options_.overlap.score != "combined") return;
  constexpr std::size_t kMinContested = 10;
  const std::size_t count = state.vertices.size();
  const std::size_t stride = std::max<std::size_t>(1, count / 300);
  for (std::size_t m = 0; m < grid_models_.size(); ++m)
  {
    const GridModel& model = *grid_models_[m];
    if (model.usesClassifier()) continue;
    FeatureOptions features = model.options().features;
    features.rssi_offset_db = state.offsets[m];
    // Per vertex: bit 0 the distance calls it inside, bit 1 the excess does; -1 not yet read.
    std::vector<signed char> parts(count, -1);
    auto readParts = [&](const std::vector<std::size_t>& vertices) {
      parallelFor(vertices.size(), [&](std::size_t i) {
        const std::size_t v = vertices[i];
        std::vector<WifiReading> buffer;
        const auto& readings = readingsFor(state, v, m, buffer);
        float outside = 0.0f;
        const FeatureVector row = featureRow(readings, model.accessPoints(), features, &outside);
        const bool near =
            model.distanceMargin(model.nearest(row, outside, options_.overlap.neighbours)) > 0.0;
        const bool quiet = model.excessMargin(readings, state.offsets[m]) > 0.0;
        parts[v] = static_cast<signed char>((near ? 1 : 0) | (quiet ? 2 : 0));
      });
    };
    constexpr signed char kNeither = 0, kNearOnly = 1, kQuietOnly = 2, kBoth = 3;
    std::vector<std::size_t> sampled, unread_neighbours;
    for (std::size_t v = 0; v < count; v += stride) sampled.push_back(v);
    readParts(sampled);
    for (const std::size_t v : sampled)
      if (parts[v] == kQuietOnly)
        for (const auto& [n, w] : state.adjacency[v])
          if (parts[static_cast<std::size_t>(n)] < 0)
          {
            parts[static_cast<std::size_t>(n)] = kNeither;  // placeholder: read just below
            unread_neighbours.push_back(static_cast<std::size_t>(n));
          }
    readParts(unread_neighbours);
    std::size_t contested = 0, disagreeing = 0;
    for (const std::size_t v : sampled)
    {
      if (parts[v] == kQuietOnly)
      {
        std::size_t inside = 0, outside = 0;
        for (const auto& [n, w] : state.adjacency[v])
        {
          inside += parts[static_cast<std::size_t>(n)] == kBoth;
          outside += parts[static_cast<std::size_t>(n)] == kNeither;
        }
        if (outside > inside) continue;  // the excess's blind spot
      }
      contested += parts[v] != kNeither;
      disagreeing += parts[v] == kNearOnly || parts[v] == kQuietOnly;
    }
    if (contested >= kMinContested)
      state.distance_weights[m] = GridModel::distanceWeight(static_cast<double>(disagreeing) / static_cast<double>(contested));
  }
}

bool Merger::evaluate(AppearanceState& state)
{
  const std::size_t count = state.vertices.size();
  const bool grew = count >= state.offsets_vertex_count + std::max<std::size_t>(8, state.offsets_vertex_count / 2);
  if (state.offsets_stale || grew || state.offsets.size() != grid_models_.size())
  {
    estimateCardOffsets(state);
    estimateNewAccessPoints(state);
    estimateDistanceWeights(state);
    std::fill(state.evaluated.begin(), state.evaluated.end(), 0);
  }
  std::vector<std::size_t> pending;
  for (std::size_t v = 0; v < count; ++v)
    if (!state.evaluated[v]) pending.push_back(v);
  parallelFor(pending.size(), [&](std::size_t i) { evaluateVertex(state, pending[i]); });
  for (const std::size_t v : pending)
  {
    state.evaluated[v] = 1;
    state.markStale(static_cast<int>(v));
  }
  return pending.size() == count;
}

void Merger::evaluateVertex(AppearanceState& state, std::size_t v) const
{
  state.evidence[v].assign(grid_models_.size(), MapEvidence());
  for (std::size_t m = 0; m < grid_models_.size(); ++m)
  {
    const GridModel& model = *grid_models_[m];
    FeatureOptions features = model.options().features;
    features.rssi_offset_db = state.offsets[m];
    MapEvidence& e = state.evidence[v][m];
    std::vector<WifiReading> buffer;
    const std::vector<WifiReading>& readings = readingsFor(state, v, m, buffer);
    e.row = featureRow(readings, model.accessPoints(), features, &e.outside_energy);
    // One k-NN search serves the overlap score and the regression.
    Neighbours nearest =
        model.nearest(e.row, e.outside_energy,
                      std::max({options_.regression_neighbours, options_.overlap.neighbours,
                                options_.overlap.dispersion_neighbours}));
    e.margin = model.usesClassifier() ? model.classifierDecision(e.row)
                                      : model.overlapMargin(nearest, readings, state.offsets[m],
                                                            state.distance_weights[m]);
    if (!model.usesClassifier()) e.parts = model.overlapParts(nearest, readings, state.offsets[m]);
    nearest.scans.resize(std::min<std::size_t>(nearest.scans.size(), static_cast<std::size_t>(options_.regression_neighbours)));
    nearest.distances.resize(nearest.scans.size());
    if (options_.dbm_neighbours_on_mismatch && state.distance_weights[m] < 0.5)
    {
      FeatureOptions dbm;
      dbm.representation = Representation::kDbm;
      dbm.rssi_offset_db = state.offsets[m];
      const FeatureVector dbm_row = featureRow(readings, model.accessPoints(), dbm);
      nearest = unionOfNeighbours(nearest, model.nearestInDbm(dbm_row, options_.regression_neighbours));
    }
    e.placement.neighbours = std::move(nearest);
    FeatureMatrix one(1, e.row.size());
    one.row(0) = e.row;
    const Eigen::MatrixXf votes = model.forest().voteDistribution(one);
    e.placement.gmm = buildGmm(votes.row(0).transpose(), model.centroids(), model.gmmSigma());
    e.placement.own.reset();
    if (options_.refine_method !=
        "mixture")  // cached: adding a vertex then costs its neighbourhood
      e.placement.own = ownEstimate(e.placement, model, options_.regression_distance_power);
  }
}

namespace
{
/// Each vertex's smoothing weights sum to one: an image similar to ten others (repeated
/// textures, long corridors) must not be outvoted ten times over, so disagreeing with all of
/// its neighbours costs at most smoothing_strength, whatever its degree.
std::vector<PlacementEdge> smoothingEdges(const std::vector<std::pair<int, double>>& raw, double median)
{
  std::vector<PlacementEdge> edges = scaledEdges(raw, median, 1.0);
  double total = 0.0;
  for (const PlacementEdge& edge : edges) total += edge.weight;
  for (PlacementEdge& edge : edges) edge.weight /= std::max(total, 1e-12);
  return edges;
}
}  // namespace

void Merger::smoothLabels(AppearanceState& state, bool everything)
{
  const std::size_t count = state.vertices.size();
  const int maps = static_cast<int>(grid_models_.size());
  // Unary cost of each label: the negated, clipped margin; the null label costs 0.
  auto unary = [&](std::size_t v, int label) {
    return label < 0 ? 0.0 : -std::clamp(state.evidence[v][static_cast<std::size_t>(label)].margin, -kMarginClip, kMarginClip);
  };
  auto bestUnary = [&](std::size_t v) {
    int best = -1;
    for (int m = 0; m < maps; ++m)
      if (unary(v, m) < unary(v, best)) best = m;
    return best;
  };
  const double median = medianEdgeWeight(state.adjacency);
  std::vector<std::vector<PlacementEdge>> weights(count);  // filled when first needed
  std::vector<char> weighed(count, 0);
  auto edgesOf = [&](std::size_t v) -> const std::vector<PlacementEdge>& {
    if (!weighed[v]) weights[v] = smoothingEdges(state.adjacency[v], median);
    weighed[v] = 1;
    return weights[v];
  };
  const double lambda = options_.overlap.graph_smoothing ? options_.overlap.smoothing_strength : 0.0;
  auto cost = [&](std::size_t v, int label, const std::vector<int>& labels) {
    double c = unary(v, label);
    for (const PlacementEdge& edge : edgesOf(v)) c += lambda * edge.weight * (labels[static_cast<std::size_t>(edge.neighbour)] != label);
    return c;
  };
  auto bestLabel = [&](std::size_t v, const std::vector<int>& labels) {
    int best = labels[v];
    for (int l = -1; l < maps; ++l)
      if (cost(v, l, labels) < cost(v, best, labels) - 1e-12) best = l;
    return best;
  };
  double inside_share = 0.0;  // of the labels being settled: the calibration's context
  auto measureInsideShare = [&](const std::vector<int>& labels)
  {
    std::size_t inside = 0;
    for (const int label : labels) inside += label >= 0;
    inside_share = count ? static_cast<double>(inside) / static_cast<double>(count) : 0.0;
  };
  auto settle = [&](std::size_t v, const std::vector<int>& labels) {
    double alternative = std::numeric_limits<double>::infinity();
    for (int l = -1; l < maps; ++l)
      if (l != labels[v]) alternative = std::min(alternative, cost(v, l, labels));
    const double gap = std::isfinite(alternative) ? alternative - cost(v, labels[v], labels) : kMarginClip;
    state.gap[v] = gap;
    state.confidence[v] = options_.overlap.confidence.probability(gap, inside_share);
    if (labels[v] != state.label[v])
    {
      state.label[v] = labels[v];
      state.markStale(static_cast<int>(v));
    }
  };

  // Iterated conditional modes: neighbouring images tend to lie on the same side of a map's
  // boundary; a weighted Potts term pulls each vertex towards its neighbours' label.
  if (everything)
  {
    std::vector<int> labels(count);
    for (std::size_t v = 0; v < count; ++v) labels[v] = bestUnary(v);
    for (int sweep = 0; sweep < 20 && lambda > 0.0; ++sweep)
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
    measureInsideShare(labels);
    for (std::size_t v = 0; v < count; ++v) settle(v, labels);
  }
  else
  {
    // Vertices added or re-read since the last decision, and the ends of new edges, start from
    // their own evidence; the rest keep their labels. Changes spread through a work list, so
    // adding a vertex costs its neighbourhood, not the map (a full merge sweeps everything).
    std::vector<int> labels = state.label;
    std::vector<char> queued(count, 0), touched(count, 0);
    std::deque<std::size_t> work;
    auto enqueue = [&](std::size_t v) {
      if (!queued[v]) work.push_back(v);
      queued[v] = 1;
    };
    for (const int d : state.unsettled)
    {
      const std::size_t v = static_cast<std::size_t>(d);
      labels[v] = bestUnary(v);
      enqueue(v);
      for (const auto& [n, w] : state.adjacency[v]) enqueue(static_cast<std::size_t>(n));
    }
    std::size_t budget = 20 * work.size();
    while (!work.empty() && lambda > 0.0 && budget-- > 0)
    {
      const std::size_t v = work.front();
      work.pop_front();
      queued[v] = 0;
      touched[v] = 1;
      const int best = bestLabel(v, labels);
      if (best == labels[v]) continue;
      labels[v] = best;
      for (const auto& [n, w] : state.adjacency[v]) enqueue(static_cast<std::size_t>(n));
    }
    for (const int d : state.unsettled) touched[static_cast<std::size_t>(d)] = 1;
    measureInsideShare(labels);
    for (std::size_t v = 0; v < count; ++v)
      if (touched[v])
      {
        settle(v, labels);
        for (const auto& [n, w] : state.adjacency[v]) settle(static_cast<std::size_t>(n), labels);
      }
  }
  state.unsettled.clear();
}

void Merger::decideOverlap()
{
  auto start = Clock::now();
  std::map<std::string, bool> everything;
  for (auto& [name, state] : appearance_) everything[name] = evaluate(*state);
  times_.evaluate += secondsSince(start);
  start = Clock::now();
  for (auto& [name, state] : appearance_)
    if (!grid_models_.empty()) smoothLabels(*state, everything[name]);
  times_.overlap += secondsSince(start);
}

void Merger::placeInMap(AppearanceState& state, std::size_t map)
{
  std::vector<int> members;  // vertices of the appearance map placed in this grid map
  std::vector<int> local(state.vertices.size(), -1);
  for (std::size_t v = 0; v < state.vertices.size(); ++v)
    if (state.label[v] == static_cast<int>(map))
    {
      local[v] = static_cast<int>(members.size());
      members.push_back(static_cast<int>(v));
    }
  if (members.empty()) return;
  // The members' evidence is moved out of the state and back when done (copying every
  // member's mixture made adding one vertex to a large map cost milliseconds); the guard
  // moves it back on every way out.
  struct Borrowed
  {
    AppearanceState& state;
    const std::vector<int>& members;
    std::size_t map;
    std::vector<VertexEvidence> evidence;
    ~Borrowed()
    {
      for (std::size_t i = 0; i < evidence.size(); ++i)
        state.evidence[static_cast<std::size_t>(members[i])][map].placement = std::move(evidence[i]);
    }
  } borrowed{state, members, map, {}};
  std::vector<std::vector<std::pair<int, double>>> raw(members.size());
  std::vector<PlacementResult> previous;
  std::vector<int> active;
  borrowed.evidence.reserve(members.size());
  previous.reserve(members.size());
  for (std::size_t i = 0; i < members.size(); ++i)
  {
    const std::size_t v = static_cast<std::size_t>(members[i]);
    borrowed.evidence.push_back(std::move(state.evidence[v][map].placement));
    previous.push_back(state.placement[v]);
    if (state.placement_stale[v]) active.push_back(static_cast<int>(i));
    for (const auto& [n, w] : state.adjacency[v])
      if (local[static_cast<std::size_t>(n)] >= 0) raw[i].emplace_back(local[static_cast<std::size_t>(n)], w);
  }
  if (active.empty()) return;
  if (options_.placement == "knn")
  {
    placeByFingerprinting(state, members, map);
    return;
  }
  RefinementOptions refinement;
  refinement.use_edges = options_.refine;
  refinement.method = options_.refine_method == "graph"    ? RefinementMethod::kGraph
                      : options_.refine_method == "fusion" ? RefinementMethod::kFusion
                                                           : RefinementMethod::kMixture;
  refinement.epsilon = options_.refine_epsilon;
  refinement.max_iterations = options_.refine_max_iterations;
  refinement.distance_power = options_.regression_distance_power;
  const auto adjacency = capNeighbourWeight(aggregationWeights(raw, options_.neighbour_weight), options_.neighbour_weight);
  const bool everything = active.size() == members.size();
  const auto results = placeVertices(borrowed.evidence, adjacency, *grid_models_[map], refinement,
                                     std::move(previous), everything ? nullptr : &active);
  for (std::size_t i = 0; i < members.size(); ++i) state.placement[static_cast<std::size_t>(members[i])] = results[i];
}

void Merger::placeByFingerprinting(AppearanceState& state, const std::vector<int>& members, std::size_t map)
{
  const GridModel& model = *grid_models_[map];
  FeatureOptions dbm;
  dbm.representation = Representation::kDbm;
  for (const int v : members)
  {
    const FeatureVector row = featureRow(state.vertices[static_cast<std::size_t>(v)].readings, model.accessPoints(), dbm);
    const Gmm empty;  // no mixture: regressPosition falls back to inverse-distance weights
    state.placement[static_cast<std::size_t>(v)] = regressPosition(empty, model.nearestInDbm(row, options_.baseline_neighbours), model);
  }
}

void Merger::place()
{
  const auto start = Clock::now();
  for (auto& [name, state] : appearance_)
  {
    for (std::size_t m = 0; m < grid_models_.size(); ++m) placeInMap(*state, m);
    std::fill(state->placement_stale.begin(), state->placement_stale.end(), 0);
  }
  times_.place += secondsSince(start);
}

std::vector<VertexPlacement> Merger::placements() const
{
  std::vector<VertexPlacement> result;
  for (const auto& [name, state] : appearance_)
    for (std::size_t v = 0; v < state->vertices.size(); ++v)
    {
      VertexPlacement p;
      p.appearance_map = name;
      p.id = state->vertices[v].id;
      p.overlap_confidence = state->confidence[v];
      const int label = state->label[v];
      if (label >= 0 && static_cast<std::size_t>(label) < grid_models_.size())
      {
        p.grid_map = grid_models_[static_cast<std::size_t>(label)]->name();
        p.position = state->placement[v].position;
        p.position_sigma = state->placement[v].sigma;
      }
      result.push_back(p);
    }
  return result;
}

std::vector<OverlapSummary> Merger::overlapSummaries() const
{
  std::vector<OverlapSummary> summaries;
  for (const auto& [name, state] : appearance_)
  {
    OverlapSummary s;
    s.appearance_map = name;
    s.vertices = state->vertices.size();
    for (const auto& model : grid_models_) s.vertices_in[model->name()] = 0;
    double confidence = 0.0;
    for (std::size_t v = 0; v < state->vertices.size(); ++v)
    {
      const int label = state->label[v];
      if (label >= 0 && static_cast<std::size_t>(label) < grid_models_.size())
        ++s.vertices_in[grid_models_[static_cast<std::size_t>(label)]->name()];
      else
        ++s.vertices_outside;
      confidence += state->confidence[v];
    }
    for (std::size_t m = 0; m < state->offsets.size() && m < grid_models_.size(); ++m)
      s.card_offset_db[grid_models_[m]->name()] = state->offsets[m];
    for (std::size_t m = 0; m < state->distance_weights.size() && m < grid_models_.size(); ++m)
      s.distance_weight[grid_models_[m]->name()] = state->distance_weights[m];
    for (std::size_t m = 0; m < state->new_access_points.size() && m < grid_models_.size(); ++m)
      s.new_access_points[grid_models_[m]->name()] = state->new_access_points[m].size();
    s.mean_confidence = s.vertices ? confidence / static_cast<double>(s.vertices) : 0.0;
    summaries.push_back(s);
  }
  return summaries;
}

std::string OverlapSummary::verdict() const
{
  if (tooFewToDecide()) return "too few vertices to decide";
  char accuracy[48];
  std::snprintf(accuracy, sizeof accuracy, "expected accuracy %.2f", mean_confidence);
  return uncertain() ? "uncertain (" + std::string(accuracy) + ")" : std::string(accuracy);
}

std::vector<EvidenceRow> Merger::evidenceRows() const
{
  std::vector<EvidenceRow> rows;
  for (const auto& [name, state] : appearance_)
    for (std::size_t v = 0; v < state->vertices.size(); ++v)
      for (std::size_t m = 0; m < state->evidence[v].size() && m < grid_models_.size(); ++m)
      {
        if (!state->evaluated[v] || grid_models_[m]->usesClassifier()) continue;
        EvidenceRow row;
        row.appearance_map = name;
        row.id = state->vertices[v].id;
        row.grid_map = grid_models_[m]->name();
        row.parts = state->evidence[v][m].parts;
        row.margin = state->evidence[v][m].margin;
        row.offset_db = m < state->offsets.size() ? state->offsets[m] : 0.0;
        row.gap = state->gap[v];
        row.label = state->label[v] >= 0
                        ? grid_models_[static_cast<std::size_t>(state->label[v])]->name()
                        : "";
        rows.push_back(row);
      }
  return rows;
}

std::vector<std::string> Merger::gridMapNames() const
{
  std::vector<std::string> names;
  for (const auto& model : grid_models_) names.push_back(model->name());
  return names;
}

std::shared_ptr<const GridModel> Merger::gridModel(const std::string& name) const
{
  for (const auto& model : grid_models_)
    if (model->name() == name) return model;
  return nullptr;
}

}  // namespace wifi_map_merge
