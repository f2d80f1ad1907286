// Merger's per-robot estimates against each grid map: the card offset, the access points new
// since the survey, the (optional) adaptive distance weight.
#include <algorithm>
#include <cmath>
#include <tuple>
#include <unordered_map>

#include "merger_state.h"
#include "wifi_map_merge/core/parallel.h"

namespace wifi_map_merge
{
using merger_detail::medianOf;

MapEstimates Merger::estimateMap(AppearanceState& state, std::size_t m)
{
  MapEstimates e;
  e.offset = estimateCardOffset(state, m);
  e.new_access_points = estimateNewAccessPoints(state, m, e.offset);
  e.distance_weight = estimateDistanceWeight(state, m, e.offset, e.new_access_points);
  e.local_access_points = estimateLocalAccessPoints(state, m, e.new_access_points);
  return e;
}

void Merger::refreshLocalAccessPoints(AppearanceState& state) const
{
  if (!state.local_due) return;
  state.local_due = false;
  for (std::size_t m = 0; m < grid_models_.size() && m < state.local_access_points.size(); ++m)
  {
    const bool local = estimateLocalAccessPoints(state, m, state.new_access_points[m]);
    if (local == (state.local_access_points[m] != 0)) continue;
    state.local_access_points[m] = local;
    state.invalidateColumn(m);
  }
}

bool Merger::estimateLocalAccessPoints(
    const AppearanceState& state, std::size_t m,
    const std::unordered_set<std::string>& new_access_points) const
{
  // The same sample of the vertices as the new access points' estimate. An access point that
  // another grid map heard says "in that map", which the choice between the maps decides: only
  // those no grid map heard say that the robot walks where this map's access points are not.
  const OverlapOptions& overlap = options_.overlap;
  const GridModel& model = *grid_models_[m];
  if (!overlap.unheard_rule || overlap.score != "combined" || model.usesClassifier()) return false;
  const auto heardByNone = [&](const std::string& bssid)
  {
    for (const auto& other : grid_models_)
      if (other->accessPoints().find(bssid) >= 0) return false;
    return true;
  };
  const std::size_t stride = std::max<std::size_t>(1, state.vertices.size() / 300);
  std::size_t sampled = 0, hearing_unheard = 0;
  for (std::size_t v = 0; v < state.vertices.size(); v += stride)
  {
    std::size_t heard = 0, unheard = 0;
    for (const WifiReading& reading : state.vertices[v]->readings)
    {
      if (new_access_points.count(reading.bssid)) continue;
      ++heard;
      unheard += heardByNone(reading.bssid);
    }
    ++sampled;
    hearing_unheard += heard > 0 && static_cast<double>(unheard) >
                                        (overlap.unheard_share + 1e-9) * static_cast<double>(heard);
  }
  return sampled > 0 && static_cast<double>(hearing_unheard) >=
                            overlap.unheard_vertices * static_cast<double>(sampled);
}

namespace
{
/// One vertex's vote (estimateCardOffset): the differences between its readings, shifted by
/// `offset`, and those of the 3 grid scans nearest to it, over the access points both heard.
CardOffsetVote readCardOffsetVote(const std::vector<WifiReading>& readings, const GridModel& model,
                                  double offset)
{
  constexpr std::size_t kMinShared = 4;  // differences a vertex needs to vote
  FeatureOptions features = model.options().features;
  features.rssi_offset_db = offset;
  CardOffsetVote vote;
  vote.offset = offset;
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
      if (heard > static_cast<float>(kUnheardRssi))
        differences.push_back(reading.rssi + offset - heard);
    }
  }
  if (differences.size() < kMinShared * nearest.scans.size()) return vote;
  vote.median = medianOf(differences);
  for (double& d : differences) d = std::abs(d - vote.median);
  vote.spread = medianOf(differences);
  return vote;
}

/// Keeps of each vertex's votes those read at one of `offsets` (the last estimate's passes).
void keepVotesAt(std::vector<std::vector<CardOffsetVote>>& votes,
                 const std::vector<double>& offsets)
{
  for (auto& of_vertex : votes)
    of_vertex.erase(std::remove_if(of_vertex.begin(), of_vertex.end(),
                                   [&](const CardOffsetVote& vote) {
                                     return std::find(offsets.begin(), offsets.end(),
                                                      vote.offset) == offsets.end();
                                   }),
                    of_vertex.end());
}
}  // namespace

double Merger::estimateCardOffset(AppearanceState& state, std::size_t m)
{
  // Cards differ by a few dB (Sec. II's hardware differences); a constant shift moves every
  // reading of one robot and defeats distance-based overlap tests. Estimate it from the
  // differences between the robot's readings and those of the grid scans nearest in signal
  // space, over the access points both heard. Only vertices that match one place of the map
  // vote: those whose differences are most alike (smallest spread about their median). The
  // spread does not depend on the offset, so a robot mostly outside the map, which hears the
  // map's access points weaker by amounts that vary with the access point, does not drag the
  // offset towards its own weakness (the median over the better-matching half of the vertices
  // did, and outside vertices then looked inside).
  if (!options_.overlap.estimate_card_offset) return 0.0;
  constexpr std::size_t kMinVoters = 5;
  constexpr double kVotingShare = 0.25;  // of the vertices with enough shared access points
  const std::size_t stride = std::max<std::size_t>(1, state.vertices.size() / 300);
  const auto& model = grid_models_[m];
  auto& kept = state.offset_votes[m];  // [vertex]: the votes of the last estimate
  if (state.offset_votes_model[m].lock() != model)
  {
    kept.clear();
    state.offset_votes_model[m] = model;
  }
  kept.resize(state.vertices.size());
  double offset = 0.0;
  std::vector<double> passes;  // the offsets read at
  for (int iteration = 0; iteration < 3; ++iteration)
  {
    passes.push_back(offset);
    const std::size_t sampled = (state.vertices.size() + stride - 1) / stride;
    std::vector<CardOffsetVote> votes(sampled);
    std::vector<char> read(sampled, 0);
    parallelFor(
        sampled,
        [&](std::size_t s)
        {
          auto& of_vertex = kept[s * stride];
          const auto found = std::find_if(of_vertex.begin(), of_vertex.end(),
                                          [&](const auto& v) { return v.offset == offset; });
          if (found != of_vertex.end())
            votes[s] = *found;
          else
          {
            votes[s] = readCardOffsetVote(state.vertices[s * stride]->readings, *model, offset);
            of_vertex.push_back(votes[s]);
            read[s] = 1;
          }
        });
    times_.offset_votes += static_cast<std::size_t>(std::count(read.begin(), read.end(), 1));
    std::vector<std::pair<double, double>> candidates;
    for (const CardOffsetVote& vote : votes)
      if (!std::isnan(vote.spread)) candidates.emplace_back(vote.spread, vote.median);
    const std::size_t voters =
        std::max(kMinVoters,
                 static_cast<std::size_t>(kVotingShare * static_cast<double>(candidates.size())));
    if (candidates.size() < voters) break;
    std::nth_element(candidates.begin(), candidates.begin() + static_cast<long>(voters - 1),
                     candidates.end());
    std::vector<double> residuals;
    for (std::size_t i = 0; i < voters; ++i) residuals.push_back(candidates[i].second);
    const double correction = medianOf(residuals);
    offset -= correction;
    // Unchanged, the next pass would find the same neighbours, votes and correction.
    if (correction == 0.0) break;
  }
  keepVotesAt(kept, passes);
  return offset;
}

std::unordered_set<std::string> Merger::estimateNewAccessPoints(const AppearanceState& state,
                                                                std::size_t m, double offset) const
{
  // A grid map is a survey of its day: access points installed since (or filtered out by the
  // grid robot's scanner) are heard by the camera robot wherever the two overlap, and would
  // count as excess on every vertex. An access point of an area the map does not cover is
  // heard only near that area, by few of the vertices the map's own access points call inside.
  constexpr std::size_t kMinQuiet = 20;
  constexpr double kNewShare = 0.3;
  std::unordered_set<std::string> fresh;
  const GridModel& model = *grid_models_[m];
  if (!options_.overlap.ignore_new_access_points || model.usesClassifier()) return fresh;
  const std::size_t stride = std::max<std::size_t>(1, state.vertices.size() / 300);
  std::size_t quiet = 0;
  std::unordered_map<std::string, std::size_t> heard_when_quiet;
  std::vector<const std::string*> unknown;  // the vertex's access points new to the map
  for (std::size_t v = 0; v < state.vertices.size(); v += stride)
  {
    const std::vector<WifiReading>& readings = state.vertices[v]->readings;
    unknown.clear();
    for (const WifiReading& reading : readings)
      if (model.accessPoints().find(reading.bssid) < 0) unknown.push_back(&reading.bssid);
    // Far from the map a vertex hears few of its access points, all faint: "quiet" also
    // needs most of what it hears to be known to the map. The excess is that of the known
    // readings alone (heard_only), without copying them out.
    if (readings.size() - unknown.size() <= unknown.size() ||
        model.excessMargin(readings, offset, true) <= 0.0)
      continue;
    ++quiet;
    for (const std::string* bssid : unknown) ++heard_when_quiet[*bssid];
  }
  if (quiet < kMinQuiet) return fresh;
  for (const auto& [bssid, count] : heard_when_quiet)
    if (static_cast<double>(count) >= kNewShare * static_cast<double>(quiet)) fresh.insert(bssid);
  return fresh;
}

namespace
{
const std::vector<WifiReading>& withoutNew(const std::vector<WifiReading>& readings,
                                           const std::unordered_set<std::string>& new_access_points,
                                           std::vector<WifiReading>& buffer)
{
  if (new_access_points.empty()) return readings;
  buffer.clear();
  for (const WifiReading& reading : readings)
    if (!new_access_points.count(reading.bssid)) buffer.push_back(reading);
  return buffer;
}
}  // namespace

const std::vector<WifiReading>& Merger::readingsFor(const AppearanceState& state, std::size_t v,
                                                    std::size_t m,
                                                    std::vector<WifiReading>& buffer) const
{
  const std::vector<WifiReading>& readings = state.vertices[v]->readings;
  if (m >= state.new_access_points.size()) return readings;
  return withoutNew(readings, state.new_access_points[m], buffer);
}

double Merger::estimateDistanceWeight(
    const AppearanceState& state, std::size_t m, double offset,
    const std::unordered_set<std::string>& new_access_points) const
{
  // Signal distance and excess strength are two views of one question. On a robot whose
  // readings differ from the grid robot's (another phone, another day, access points gone)
  // they disagree on many of the vertices either calls inside: distance is the one that
  // breaks (it counts every difference; excess only readings louder than the map ever heard).
  // Excess is blind where a robot hears the map's access points only weaker (behind walls, in
  // rooms without access points of their own): such a vertex, called inside by excess alone,
  // whose graph neighbours both parts call outside is that blind spot, not a broken distance.
  if (!options_.overlap.adapt_distance_weight || options_.overlap.score != "combined") return 1.0;
  const GridModel& model = *grid_models_[m];
  if (model.usesClassifier()) return 1.0;
  constexpr std::size_t kMinContested = 10;
  const std::size_t count = state.vertices.size();
  const std::size_t stride = std::max<std::size_t>(1, count / 300);
  FeatureOptions features = model.options().features;
  features.rssi_offset_db = offset;
  // Per vertex: bit 0 the distance calls it inside, bit 1 the excess does; -1 not yet read.
  std::vector<signed char> parts(count, -1);
  auto readParts = [&](const std::vector<std::size_t>& vertices)
  {
    parallelFor(
        vertices.size(),
        [&](std::size_t i)
        {
          const std::size_t v = vertices[i];
          std::vector<WifiReading> buffer;
          const auto& readings = withoutNew(state.vertices[v]->readings, new_access_points, buffer);
          float outside = 0.0f;
          const FeatureVector row = featureRow(readings, model.accessPoints(), features, &outside);
          const bool near =
              model.distanceMargin(model.nearest(row, outside, options_.overlap.neighbours)) > 0.0;
          const bool quiet = model.excessMargin(readings, offset) > 0.0;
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
  if (contested < kMinContested) return 1.0;
  return GridModel::distanceWeight(static_cast<double>(disagreeing) /
                                   static_cast<double>(contested));
}

void Merger::deferGrowthRereads()
{
  // (overdue, state, grid map): the share the count is past its threshold orders them.
  std::vector<std::tuple<double, AppearanceState*, std::size_t>> due;
  for (auto& [name, state] : appearance_)
  {
    state->syncColumns(grid_models_.size());
    for (std::size_t m = 0; m < grid_models_.size(); ++m)
    {
      state->reread_deferred[m] = 0;
      if (state->estimates_stale[m] || !state->grown(m)) continue;
      due.emplace_back(static_cast<double>(state->vertices.size()) /
                           static_cast<double>(state->growthThreshold(m)),
                       state.get(), m);
    }
  }
  growth_rereads_due_ = 0;
  if (growth_rereads_per_merge_ == 0 || due.size() <= growth_rereads_per_merge_) return;
  // Stable: equally overdue ones keep the maps' order, so the choice is deterministic.
  std::stable_sort(due.begin(), due.end(),
                   [](const auto& a, const auto& b) { return std::get<0>(a) > std::get<0>(b); });
  for (std::size_t i = growth_rereads_per_merge_; i < due.size(); ++i)
  {
    std::get<1>(due[i])->reread_deferred[std::get<2>(due[i])] = 1;
    ++growth_rereads_due_;
  }
}

}  // namespace wifi_map_merge
