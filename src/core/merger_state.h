// The merger's state per appearance map, shared by the files of Merger's implementation
// (merger.cpp: feed, verbs and reads; merger_estimates.cpp: card offsets, new access points,
// distance weights; merger_labels.cpp: the smoothed labels and their confidence).
#pragma once

#include <algorithm>
#include <chrono>
#include <limits>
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
  std::vector<double> offsets;           ///< per grid map: dB added to this robot's readings
  std::vector<double> distance_weights;  ///< per grid map: GridModel::distanceWeight
  /// per grid map: access points it never heard that this robot hears where the two overlap
  std::vector<std::unordered_set<std::string>> new_access_points;
  std::size_t offsets_vertex_count = 0;
  bool offsets_stale = true;
  std::vector<int>
      unsettled;  ///< added or re-read vertices and ends of new edges since the last decision

  void markStale(int v)
  {
    placement_stale[static_cast<std::size_t>(v)] = 1;
    for (const auto& [n, w] : adjacency[static_cast<std::size_t>(v)])
      placement_stale[static_cast<std::size_t>(n)] = 1;
  }
  void invalidateAll()
  {
    std::fill(evaluated.begin(), evaluated.end(), 0);
    std::fill(placement_stale.begin(), placement_stale.end(), 1);
    offsets_stale = true;
  }
};

}  // namespace wifi_map_merge
