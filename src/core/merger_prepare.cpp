// A retrained grid model evaluated away from the merger (core/merger.h: PreparedGridModel):
// the live merger's merge thread hands a snapshot of its appearance maps to a worker, keeps
// merging with the old model, and swaps the new one in with its column already evaluated, so
// a retraining no longer stalls the vertices that arrive meanwhile.
#include <algorithm>

#include "merger_state.h"

namespace wifi_map_merge
{
PreparedGridModel::PreparedGridModel() = default;
PreparedGridModel::PreparedGridModel(PreparedGridModel&&) noexcept = default;
PreparedGridModel& PreparedGridModel::operator=(PreparedGridModel&&) noexcept = default;
PreparedGridModel::~PreparedGridModel() = default;

namespace
{
/// The same vertex (as it was at the snapshot, not replaced since) or one with the same readings.
bool sameReadings(const SharedVertex& a, const SharedVertex& b)
{
  return a == b || (a->readings.size() == b->readings.size() &&
                    std::equal(a->readings.begin(), a->readings.end(), b->readings.begin(),
                               [](const WifiReading& x, const WifiReading& y)
                               { return x.bssid == y.bssid && x.rssi == y.rssi; }));
}
}  // namespace

std::vector<AppearanceSnapshot> Merger::snapshot() const
{
  std::vector<AppearanceSnapshot> maps;
  for (const auto& [name, state] : appearance_)
  {
    AppearanceSnapshot& map = maps.emplace_back();
    map.name = name;
    map.vertices = state->vertices;
    for (const int label : state->label)
      map.placed_in.push_back(label >= 0 && static_cast<std::size_t>(label) < grid_models_.size()
                                  ? grid_models_[static_cast<std::size_t>(label)]->name()
                                  : std::string());
    for (std::size_t v = 0; v < state->adjacency.size(); ++v)
      for (const auto& [n, weight] : state->adjacency[v])
        if (static_cast<std::size_t>(n) > v)
          map.edges.push_back({state->ids[v], state->ids[static_cast<std::size_t>(n)], weight});
  }
  return maps;
}

PreparedGridModel Merger::prepareGridModel(std::shared_ptr<const GridModel> model,
                                           const std::vector<AppearanceSnapshot>& maps,
                                           const EngineOptions& options)
{
  PreparedGridModel prepared;
  prepared.model_ = model;
  prepared.evaluated_ = std::make_unique<Merger>(options);
  Merger& merger = *prepared.evaluated_;
  merger.setGridModel(std::move(model));
  for (const AppearanceSnapshot& map : maps)
    merger.addSharedVertices(map.name, map.vertices, map.edges);
  for (const AppearanceSnapshot& map : maps)
  {
    AppearanceState& state = *merger.appearance_.at(map.name);
    merger.evaluate(state);
    // Those placed in this map with its old model are likely placed in it again.
    std::vector<int> placed;
    for (std::size_t v = 0; v < map.placed_in.size() && v < map.vertices.size(); ++v)
      if (map.placed_in[v] == prepared.model_->name())
        placed.push_back(state.index_of.at(map.vertices[v]->id));
    if (options.placement != "knn") merger.readPlacementEvidence(state, placed, 0);
  }
  return prepared;
}

void Merger::setGridModel(PreparedGridModel&& prepared)
{
  if (!prepared.evaluated_) throw std::invalid_argument("setGridModel: an empty prepared model");
  const std::shared_ptr<const GridModel> model = prepared.model_;
  setGridModel(model);  // checks it and marks its estimates stale everywhere
  const auto at = std::find(grid_models_.begin(), grid_models_.end(), model);
  const auto m = static_cast<std::size_t>(at - grid_models_.begin());
  for (auto& [name, state] : appearance_)
  {
    const auto found = prepared.evaluated_->appearance_.find(name);
    if (found == prepared.evaluated_->appearance_.end()) continue;  // new since: read it all
    AppearanceState& from = *found->second;
    state->syncColumns(grid_models_.size());
    state->setEstimates(m, from.estimates(0));
    state->estimates_stale[m] = 0;
    state->estimated_at_count[m] = from.estimated_at_count[0];
    state->invalidateColumn(m);
    // The card-offset votes too were read against this model: the next re-read keeps them.
    auto& votes = state->offset_votes[m];
    votes.assign(state->vertices.size(), {});
    state->offset_votes_model[m] = model;
    const bool with_votes = !from.offset_votes[0].empty();
    for (std::size_t v = 0; v < state->vertices.size(); ++v)
    {
      const auto index = from.index_of.find(state->ids[v]);
      if (index == from.index_of.end()) continue;
      const auto w = static_cast<std::size_t>(index->second);
      if (!sameReadings(from.vertices[w], state->vertices[v])) continue;
      if (with_votes) votes[v] = std::move(from.offset_votes[0][w]);
      if (from.evidence[w][0].evaluated) state->evidence[v][m] = std::move(from.evidence[w][0]);
    }
  }
}

}  // namespace wifi_map_merge
