// Merger::rereadGrownColumn: a grid map whose model grew by a few scans (GridModel::extend)
// is read again only where those scans can change a vertex's evidence.
#include "merger_state.h"
#include "wifi_map_merge/core/parallel.h"

namespace wifi_map_merge
{
namespace
{
/// Whether the new scans of `growth` can change `e`, the evidence of a vertex with
/// `readings` in the grown model `model`.
/// `offset_db`: the card offset the vertex was read with.
bool changedByGrowth(const MapEvidence& e, const std::vector<WifiReading>& readings,
                     double offset_db, const GridModel& model, const GridModelGrowth& growth)
{
  // An access point new to the map changes the vertex's row. One the new scans heard louder
  // than the map did before changes the excess of a reading that was above the old loudest
  // (beyond the tolerance; below it the term was 0 and stays 0).
  const double tolerance = model.options().overlap.excess_tolerance_db;
  for (const WifiReading& reading : readings)
  {
    const int column = model.accessPoints().find(reading.bssid);
    if (column >= growth.base_columns) return true;
    if (column >= 0 &&
        reading.rssi + offset_db - tolerance > growth.louder_than[static_cast<std::size_t>(column)])
      return true;
  }
  // Otherwise its row and distances to the old scans are as they were; a new scan changes
  // its neighbours (overlap score, deficit, dispersion, regression) only if nearer than the
  // farthest of them.
  SparseQuery query;
  for (const auto& [column, value] : e.row.entries)
  {
    const float shifted = value - e.row.fill;
    query.entries.emplace_back(column, shifted);
    query.squared_norm += shifted * shifted;
  }
  const Neighbours nearest = growth.added.nearest(query, e.outside_energy, 1);
  // The two indexes may sum in another order (dense columns): a margin for rounding, so a tie
  // is always read again.
  constexpr float kRounding = 1e-4f;
  return nearest.distances.empty() ||
         !(nearest.distances[0] > e.reach * (1.0f + kRounding) + kRounding);
}
}  // namespace

void Merger::rereadGrownColumn(AppearanceState& state, std::size_t m)
{
  if (m >= state.estimates_stale.size() || state.estimates_stale[m]) return;  // read whole anyway
  const GridModel& model = *grid_models_[m];
  const GridModelGrowth& growth = *model.growth();
  // k-NN placement and the dBm neighbours of a mismatched card search the dBm index anew for
  // each placement: those are read whole.
  if (options_.placement == "knn" ||
      (options_.dbm_neighbours_on_mismatch && state.distance_weights[m] < 0.5))
  {
    state.invalidateColumn(m);
    return;
  }
  // The estimates stay those read against the base model until the column is next due.
  std::vector<char> changed(state.vertices.size(), 0);
  parallelFor(state.vertices.size(),
              [&](std::size_t v)
              {
                const MapEvidence& e = state.evidence[v][m];
                changed[v] = e.evaluated && changedByGrowth(e, state.vertices[v]->readings,
                                                            state.offsets[m], model, growth);
              });
  for (std::size_t v = 0; v < changed.size(); ++v)
    if (changed[v])
    {
      state.evidence[v][m].evaluated = false;
      state.row_pending[v] = 1;
      state.unsettled.push_back(static_cast<int>(v));
    }
  times_.grown_rereads += static_cast<std::size_t>(std::count(changed.begin(), changed.end(), 1));
}

}  // namespace wifi_map_merge
