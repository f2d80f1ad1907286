#include "wifi_map_merge/core/merger.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>

#include "merger_state.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/parallel.h"

namespace wifi_map_merge
{
using merger_detail::Clock;
using merger_detail::secondsSince;

Merger::Merger(const EngineOptions& options) : options_(options)
{
  options_.validate();
}
Merger::~Merger() = default;

void Merger::setGridMap(const GridWifiMap& map)
{
  const auto start = Clock::now();
  auto model = GridModel::train(map, options_, &progress_);
  setTrainedGridModel(std::move(model), secondsSince(start));
}

void Merger::setGridMap(GridWifiMap&& map)
{
  const auto start = Clock::now();
  auto model = GridModel::train(std::move(map), options_, &progress_);
  setTrainedGridModel(std::move(model), secondsSince(start));
}

void Merger::setGridMap(const PackedWifiMap& map)
{
  const auto start = Clock::now();
  auto model = GridModel::train(map, options_, &progress_);
  setTrainedGridModel(std::move(model), secondsSince(start));
}

void Merger::setTrainedGridModel(std::shared_ptr<const GridModel> model, double seconds)
{
  times_.train += seconds;
  times_.training += model->trainingTimes();
  setGridModel(std::move(model));
}

namespace
{
/// Whether `b` hears the access points `a` does. An extension of `a` keeps a's columns and adds
/// any new ones after them, so there the counts tell.
bool sameAccessPoints(const GridModel& a, const GridModel& b)
{
  if (a.accessPoints().size() != b.accessPoints().size()) return false;
  if (b.growth() && b.growth()->base.lock().get() == &a) return true;
  std::vector<std::string> left = a.accessPoints().names(), right = b.accessPoints().names();
  std::sort(left.begin(), left.end());
  std::sort(right.begin(), right.end());
  return left == right;
}
}  // namespace

void Merger::setGridModel(std::shared_ptr<const GridModel> model)
{
  if (!model) throw std::invalid_argument("setGridModel: null model");
  if (!isValidMapName(model->name()))
    throw std::invalid_argument("grid map name '" + model->name() + "' is not [a-z0-9_]+");
  const auto same = std::find_if(grid_models_.begin(), grid_models_.end(),
                                 [&](const auto& m) { return m->name() == model->name(); });
  // Which access points no grid map heard changes only with a map's access points. Each
  // refresh reads every robot against every map: too much for every growth of a fleet's maps,
  // which mostly hear no access point new to them.
  if (same == grid_models_.end() || !sameAccessPoints(**same, *model))
    for (auto& [name, state] : appearance_) state->local_due = true;
  if (same == grid_models_.end())
  {
    grid_models_.push_back(std::move(model));  // each state appends its column (syncColumns)
    return;
  }
  const bool grown = model->growth() && model->growth()->base.lock() == *same;
  *same = std::move(model);
  const auto m = static_cast<std::size_t>(same - grid_models_.begin());
  for (auto& [name, state] : appearance_)
    if (grown)
      rereadGrownColumn(*state, m);  // merger_growth.cpp: only what the new scans can change
    else if (m < state->estimates_stale.size())
      state->estimates_stale[m] = 1;  // this grid map's estimates and column are read again
}

void Merger::removeGridMap(const std::string& name)
{
  const auto found = std::find_if(grid_models_.begin(), grid_models_.end(),
                                  [&](const auto& m) { return m->name() == name; });
  if (found == grid_models_.end()) return;
  const auto m = static_cast<std::size_t>(found - grid_models_.begin());
  grid_models_.erase(found);
  // The other grid maps' evidence stands (unless the access points it alone heard open or close
  // their unheard rule); their labels are decided again over everything.
  for (auto& [appearance, state] : appearance_)
  {
    state->eraseColumn(m);
    state->local_due = true;
  }
}

namespace
{
/// Throws std::invalid_argument naming the map and the edge: an end that is neither among
/// `vertices` nor already known, a weight that is not positive, or a loop.
void checkEdges(const std::string& appearance_map, const std::vector<SharedVertex>& vertices,
                const std::vector<AppearanceEdge>& edges,
                const std::unordered_map<VertexId, int>& index_of)
{
  std::set<VertexId> known;
  for (const auto& v : vertices) known.insert(v->id);
  for (const AppearanceEdge& e : edges)
  {
    for (const VertexId end : {e.source, e.target})
      if (!known.count(end) && !index_of.count(end))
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
}

}  // namespace

void Merger::addVertices(const std::string& appearance_map,
                         const std::vector<AppearanceVertex>& vertices,
                         const std::vector<AppearanceEdge>& edges)
{
  std::vector<SharedVertex> shared;
  shared.reserve(vertices.size());
  for (const AppearanceVertex& vertex : vertices)
    shared.push_back(std::make_shared<const AppearanceVertex>(vertex));
  addSharedVertices(appearance_map, shared, edges);
}

void Merger::addSharedVertices(const std::string& appearance_map,
                               const std::vector<SharedVertex>& vertices,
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
  checkEdges(appearance_map, vertices, edges, state.index_of);
  for (const SharedVertex& vertex : vertices)
  {
    const auto found = state.index_of.find(vertex->id);
    int index = 0;
    if (found != state.index_of.end())
    {
      index = found->second;
      state.vertices[static_cast<std::size_t>(index)] = vertex;
      state.invalidateRow(static_cast<std::size_t>(index));
    }
    else
    {
      index = static_cast<int>(state.vertices.size());
      state.index_of.emplace(vertex->id, index);
      state.ids.push_back(vertex->id);
      state.vertices.push_back(vertex);
      state.adjacency.emplace_back();
      state.evidence.emplace_back();
      state.row_pending.push_back(1);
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
    const auto existing = std::find_if(edges_of_a.begin(), edges_of_a.end(),
                                       [&](const auto& p) { return p.first == b; });
    if (existing != edges_of_a.end())
    {
      existing->second = e.weight;
      auto& edges_of_b = state.adjacency[static_cast<std::size_t>(b)];
      std::find_if(edges_of_b.begin(), edges_of_b.end(),
                   [&](const auto& p) { return p.first == a; })
          ->second = e.weight;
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

bool Merger::evaluate(AppearanceState& state)
{
  const std::size_t count = state.vertices.size();
  const std::size_t maps = grid_models_.size();
  state.syncColumns(maps);
  // A grid map new or replaced is read again whole; one whose vertex count grew by half since
  // its estimates were read is read again only where those estimates changed.
  for (std::size_t m = 0; m < maps; ++m)
  {
    if (!state.estimates_stale[m] && (!state.grown(m) || state.reread_deferred[m])) continue;
    MapEstimates fresh = estimateMap(state, m);
    if (state.estimates_stale[m] || !(fresh == state.estimates(m)))
    {
      state.setEstimates(m, std::move(fresh));
      state.invalidateColumn(m);
    }
    state.estimates_stale[m] = 0;
    state.estimated_at_count[m] = count;
  }
  refreshLocalAccessPoints(state);
  std::vector<std::pair<std::size_t, std::size_t>> pending;  // (vertex, grid map)
  std::vector<std::size_t> vertices;                         // those with a pending pair
  for (std::size_t v = 0; v < count; ++v)
  {
    if (!state.row_pending[v]) continue;
    state.row_pending[v] = 0;  // every unread pair of the row is in `pending`
    const std::size_t before = pending.size();
    for (std::size_t m = 0; m < maps; ++m)
      if (!state.evidence[v][m].evaluated) pending.emplace_back(v, m);
    if (pending.size() > before) vertices.push_back(v);
  }
  ProgressStage stage(&progress_, "evaluate " + state.name, vertices.size());
  parallelFor(pending.size(),
              [&](std::size_t i)
              {
                evaluateVertex(state, pending[i].first, pending[i].second);
                if (i + 1 == pending.size() || pending[i + 1].first != pending[i].first)
                  stage.advance();  // the vertex's last pair
              });
  stage.finish();
  for (const auto& [v, m] : pending) state.evidence[v][m].evaluated = true;
  times_.evaluations += pending.size();
  for (const std::size_t v : vertices) state.markStale(static_cast<int>(v));
  const bool everything = state.resmooth || vertices.size() == count;
  if (state.resmooth) std::fill(state.placement_stale.begin(), state.placement_stale.end(), 1);
  state.resmooth = false;
  return everything;
}

void Merger::evaluateVertex(AppearanceState& state, std::size_t v, std::size_t m) const
{
  const GridModel& model = *grid_models_[m];
  FeatureOptions features = model.options().features;
  features.rssi_offset_db = state.offsets[m];
  MapEvidence& e = state.evidence[v][m];
  e = MapEvidence();
  std::vector<WifiReading> buffer;
  const std::vector<WifiReading>& readings = readingsFor(state, v, m, buffer);
  const FeatureVector row = featureRow(readings, model.accessPoints(), features, &e.outside_energy);
  e.row = CompactRow::of(row, unheardFeatureValue(features));
  // One k-NN search serves the overlap score and the regression.
  const int searched = std::max({options_.regression_neighbours, options_.overlap.neighbours,
                                 options_.overlap.dispersion_neighbours});
  Neighbours nearest = model.nearest(row, e.outside_energy, searched);
  if (nearest.distances.size() >= static_cast<std::size_t>(searched))
    e.reach = nearest.distances.back();
  if (model.usesClassifier())
    e.margin = model.classifierDecision(row);
  else
  {
    e.parts = model.overlapParts(nearest, readings, state.offsets[m]);
    e.margin =
        model.combinedMargin(e.parts, state.distance_weights[m], state.local_access_points[m] != 0);
  }
  nearest.scans.resize(std::min<std::size_t>(
      nearest.scans.size(), static_cast<std::size_t>(options_.regression_neighbours)));
  nearest.distances.resize(nearest.scans.size());
  e.placement.neighbours = std::move(nearest);
}

void Merger::readPlacementEvidence(AppearanceState& state, const std::vector<int>& vertices,
                                   std::size_t m)
{
  std::vector<std::size_t> unread;
  for (const int v : vertices)
    if (!state.evidence[static_cast<std::size_t>(v)][m].placement_read)
      unread.push_back(static_cast<std::size_t>(v));
  parallelFor(unread.size(), [&](std::size_t i) { readPlacementEvidence(state, unread[i], m); });
  times_.placement_reads += unread.size();
}

void Merger::readPlacementEvidence(AppearanceState& state, std::size_t v, std::size_t m) const
{
  const GridModel& model = *grid_models_[m];
  MapEvidence& e = state.evidence[v][m];
  e.placement_read = true;
  if (options_.dbm_neighbours_on_mismatch && state.distance_weights[m] < 0.5)
  {
    FeatureOptions dbm;
    dbm.representation = Representation::kDbm;
    dbm.rssi_offset_db = state.offsets[m];
    std::vector<WifiReading> buffer;
    const FeatureVector dbm_row =
        featureRow(readingsFor(state, v, m, buffer), model.accessPoints(), dbm);
    e.placement.neighbours = unionOfNeighbours(
        e.placement.neighbours, model.nearestInDbm(dbm_row, options_.regression_neighbours));
  }
  const Eigen::MatrixXf votes = model.forest().voteDistribution(e.row.dense());
  e.placement.gmm = buildGmm(votes.row(0).transpose(), model.centroids(), model.gmmSigma());
  e.placement.own.reset();
  if (options_.refine_method != "mixture")  // cached: adding a vertex then costs its neighbourhood
    e.placement.own = ownEstimate(e.placement, model, options_.regression_distance_power);
}

void Merger::decideOverlap()
{
  auto start = Clock::now();
  deferGrowthRereads();
  std::map<std::string, bool> everything;
  for (auto& [name, state] : appearance_) everything[name] = evaluate(*state);
  times_.evaluate += secondsSince(start);
  start = Clock::now();
  for (auto& [name, state] : appearance_)
    if (!grid_models_.empty())
    {
      ProgressStage stage(&progress_, "overlap " + name, 1);
      smoothLabels(*state, everything[name]);
      stage.finish();
    }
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
  if (members.empty() ||
      std::none_of(members.begin(), members.end(),
                   [&](int v) { return state.placement_stale[static_cast<std::size_t>(v)]; }))
    return;
  if (options_.placement != "knn") readPlacementEvidence(state, members, map);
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
        state.evidence[static_cast<std::size_t>(members[i])][map].placement =
            std::move(evidence[i]);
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
      if (local[static_cast<std::size_t>(n)] >= 0)
        raw[i].emplace_back(local[static_cast<std::size_t>(n)], w);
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
  const auto adjacency = capNeighbourWeight(aggregationWeights(raw, options_.neighbour_weight),
                                            options_.neighbour_weight);
  const bool everything = active.size() == members.size();
  const auto results = placeVertices(borrowed.evidence, adjacency, *grid_models_[map], refinement,
                                     std::move(previous), everything ? nullptr : &active);
  for (std::size_t i = 0; i < members.size(); ++i)
    state.placement[static_cast<std::size_t>(members[i])] = results[i];
}

void Merger::placeByFingerprinting(AppearanceState& state, const std::vector<int>& members,
                                   std::size_t map)
{
  const GridModel& model = *grid_models_[map];
  FeatureOptions dbm;
  dbm.representation = Representation::kDbm;
  for (const int v : members)
  {
    const FeatureVector row = featureRow(state.vertices[static_cast<std::size_t>(v)]->readings,
                                         model.accessPoints(), dbm);
    const Gmm empty;  // no mixture: regressPosition falls back to inverse-distance weights
    state.placement[static_cast<std::size_t>(v)] =
        regressPosition(empty, model.nearestInDbm(row, options_.baseline_neighbours), model);
  }
}

void Merger::place()
{
  const auto start = Clock::now();
  for (auto& [name, state] : appearance_)
  {
    ProgressStage stage(&progress_, "place " + name, grid_models_.size());
    for (std::size_t m = 0; m < grid_models_.size(); ++m)
    {
      placeInMap(*state, m);
      stage.advance();
    }
    stage.finish();
    std::fill(state->placement_stale.begin(), state->placement_stale.end(), 0);
  }
  times_.place += secondsSince(start);
}

}  // namespace wifi_map_merge
