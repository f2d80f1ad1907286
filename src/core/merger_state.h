// The merger's state per appearance map, shared by the files of Merger's implementation
// (merger.cpp: feed, verbs and reads; merger_estimates.cpp: card offsets, new access points,
// distance weights; merger_labels.cpp: the smoothed labels and their confidence).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "wifi_map_merge/core/merger.h"

namespace wifi_map_merge
{
namespace merger_detail
{
using Clock = std::chrono::steady_clock;

inline double secondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

inline double medianOf(std::vector<double> values)
{
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

/// Margins beyond this count as sure: one vertex's evidence never outweighs its graph by more.
constexpr double kMarginClip = 3.0;
}  // namespace merger_detail

/// A feature row kept as its entries that differ from `fill` (the unheard value), exactly: a
/// dense row has a column per access point of the map (7,500 at 100x the paper's size), and
/// one kept per vertex was 30 KB a vertex, 0.75 GB for 25,000 of them.
struct CompactRow
{
  std::vector<std::pair<int, float>> entries;
  float fill = 0.0f;
  Eigen::Index size = 0;

  static CompactRow of(const FeatureVector& row, float fill)
  {
    CompactRow compact;
    compact.fill = fill;
    compact.size = row.size();
    for (Eigen::Index c = 0; c < row.size(); ++c)
      if (row[c] != fill) compact.entries.emplace_back(static_cast<int>(c), row[c]);
    return compact;
  }
  FeatureVector dense() const
  {
    FeatureVector row = FeatureVector::Constant(size, fill);
    for (const auto& [column, value] : entries) row[column] = value;
    return row;
  }
};

/// One vertex's evidence in one grid map.
struct MapEvidence
{
  CompactRow row;  ///< its features in the grid map's columns
  float outside_energy = 0.0f;
  OverlapParts parts;
  double margin = -std::numeric_limits<double>::infinity();
  /// Signal distance of the farthest of the neighbours the evaluation searched for (+infinity
  /// when the map had fewer): a scan added farther than this changes nothing of it.
  float reach = std::numeric_limits<float>::infinity();
  /// Its neighbours are the overlap search's; the rest (mixture, own estimate) is read only
  /// when the vertex is placed in this grid map (Merger::readPlacementEvidence).
  VertexEvidence placement;
  bool evaluated = false;  ///< false: to be read (again) against the grid map
  bool placement_read = false;
};

/// One appearance map's estimates against one grid map, read from a sample of its vertices.
struct MapEstimates
{
  double offset = 0.0;           ///< dB added to this robot's readings
  double distance_weight = 1.0;  ///< GridModel::distanceWeight
  /// access points the grid map never heard that this robot hears where the two overlap
  std::unordered_set<std::string> new_access_points;
  /// The robot often hears access points the grid map never heard (OverlapOptions::unheard_rule)
  bool local_access_points = false;

  bool operator==(const MapEstimates& other) const
  {
    return offset == other.offset && distance_weight == other.distance_weight &&
           new_access_points == other.new_access_points &&
           local_access_points == other.local_access_points;
  }
};

/// One vertex's vote on the card offset (Merger::estimateCardOffset) read at one pass's offset.
struct CardOffsetVote
{
  double offset = 0.0;           ///< the offset its readings were shifted by
  double spread = std::nan("");  ///< of its differences about their median; NaN: no vote
  double median = 0.0;
};

struct Merger::AppearanceState
{
  std::string name;
  std::vector<SharedVertex> vertices;  ///< never null
  /// vertices[v]->id, side by side: the reads over every vertex (placements, once a merge) do
  /// not visit each vertex's own allocation.
  std::vector<VertexId> ids;
  std::unordered_map<VertexId, int> index_of;
  std::vector<std::vector<std::pair<int, double>>> adjacency;  ///< raw similarity weights
  std::vector<std::vector<MapEvidence>> evidence;              ///< [vertex][grid map]
  /// Per vertex: some of its evidence may be unread (a superset, set wherever a pair becomes
  /// unread): evaluate() looks only at these rows, not at every pair of a large map each merge.
  std::vector<char> row_pending;
  std::vector<int> label;  ///< -1: the null label; else an index into grid_models_
  std::vector<double> confidence;
  std::vector<double> gap;  ///< cost of the best other label less that of the chosen one
  std::vector<PlacementResult> placement;
  std::vector<char> placement_stale;
  // Per grid map (a column of `evidence`); columns of maps added since the last evaluation are
  // appended there (syncColumns).
  std::vector<double> offsets;           ///< MapEstimates::offset
  std::vector<double> distance_weights;  ///< MapEstimates::distance_weight
  std::vector<std::unordered_set<std::string>> new_access_points;
  std::vector<char> local_access_points;        ///< MapEstimates::local_access_points
  std::vector<char> estimates_stale;            ///< the grid map is new or was replaced
  std::vector<std::size_t> estimated_at_count;  ///< vertices when its estimates were read
  std::vector<char> reread_deferred;  ///< grown, but left for a later merge (deferGrowthRereads)
  /// [grid map][vertex]: the card-offset votes of the last estimate, by the offset each was read
  /// at: a vote depends only on the vertex, the model and that offset, so a re-read of a grown
  /// map reads those of its new vertices (and of offsets not met before) only.
  std::vector<std::vector<std::vector<CardOffsetVote>>> offset_votes;
  /// The model the column's votes were read against: another one drops them.
  std::vector<std::weak_ptr<const GridModel>> offset_votes_model;
  /// A whole column was read again (or dropped): the labels are smoothed over everything.
  bool resmooth = false;
  /// The grid maps changed (one added, replaced, grown or removed): which access points no grid
  /// map heard changed with them, so each map's local_access_points is read again.
  bool local_due = false;
  std::vector<int>
      unsettled;  ///< added or re-read vertices and ends of new edges since the last decision

  void markStale(int v)
  {
    placement_stale[static_cast<std::size_t>(v)] = 1;
    for (const auto& [n, w] : adjacency[static_cast<std::size_t>(v)])
      placement_stale[static_cast<std::size_t>(n)] = 1;
  }
  /// Every vertex is read again against every grid map (a vertex replaced: its row only).
  void invalidateRow(std::size_t v)
  {
    for (MapEvidence& e : evidence[v]) e.evaluated = false;
    row_pending[v] = 1;
    for (auto& column : offset_votes)
      if (v < column.size()) column[v].clear();
  }
  /// Every vertex is read again against grid map m.
  void invalidateColumn(std::size_t m)
  {
    for (auto& row : evidence)
      if (m < row.size()) row[m].evaluated = false;
    std::fill(row_pending.begin(), row_pending.end(), 1);
    resmooth = true;
  }
  /// Grid maps up to `maps`: new columns are appended, their estimates to be read.
  void syncColumns(std::size_t maps)
  {
    offsets.resize(maps, 0.0);
    distance_weights.resize(maps, 1.0);
    new_access_points.resize(maps);
    local_access_points.resize(maps, 0);
    estimates_stale.resize(maps, 1);
    estimated_at_count.resize(maps, 0);
    reread_deferred.resize(maps, 0);
    offset_votes.resize(maps);
    offset_votes_model.resize(maps);
    for (std::size_t v = 0; v < evidence.size(); ++v)
    {
      if (evidence[v].size() < maps) row_pending[v] = 1;  // new pairs, unread
      evidence[v].resize(maps);
    }
  }
  /// The vertex count at which grid map m's estimates are due again: grown by half (at least
  /// 8) since they were read.
  std::size_t growthThreshold(std::size_t m) const
  {
    const std::size_t at = estimated_at_count[m];
    return at + std::max<std::size_t>(8, at / 2);
  }
  bool grown(std::size_t m) const { return vertices.size() >= growthThreshold(m); }
  MapEstimates estimates(std::size_t m) const
  {
    return {offsets[m], distance_weights[m], new_access_points[m], local_access_points[m] != 0};
  }
  void setEstimates(std::size_t m, MapEstimates e)
  {
    offsets[m] = e.offset;
    distance_weights[m] = e.distance_weight;
    new_access_points[m] = std::move(e.new_access_points);
    local_access_points[m] = e.local_access_points;
  }
  /// Grid map m is gone: its column leaves, later maps move down one index, its vertices take
  /// the null label until the next decision.
  void eraseColumn(std::size_t m)
  {
    const auto at = [m](auto& column)
    {
      if (m < column.size()) column.erase(column.begin() + static_cast<long>(m));
    };
    at(offsets);
    at(distance_weights);
    at(new_access_points);
    at(local_access_points);
    at(estimates_stale);
    at(estimated_at_count);
    at(reread_deferred);
    at(offset_votes);
    at(offset_votes_model);
    for (auto& row : evidence) at(row);
    for (int& l : label)
      if (l == static_cast<int>(m))
        l = -1;
      else if (l > static_cast<int>(m))
        --l;
    resmooth = true;
  }
};

}  // namespace wifi_map_merge
