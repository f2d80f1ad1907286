#include "wifi_map_merge/core/evaluation.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <sstream>

namespace wifi_map_merge
{
namespace
{
double percentile(std::vector<double> sorted, double q)
{
  if (sorted.empty()) return 0.0;
  std::sort(sorted.begin(), sorted.end());
  const double position = q * static_cast<double>(sorted.size() - 1);
  const std::size_t low = static_cast<std::size_t>(position);
  const std::size_t high = std::min(low + 1, sorted.size() - 1);
  return sorted[low] + (position - static_cast<double>(low)) * (sorted[high] - sorted[low]);
}
}  // namespace

MergeEvaluation evaluateMerge(const std::vector<VertexPlacement>& placements,
                              const std::vector<TruthVertex>& truth)
{
  // A result may name vertices "<map>/<id>" or, with one appearance map, by id alone.
  std::map<std::pair<std::string, VertexId>, const VertexPlacement*> by_key;
  for (const VertexPlacement& p : placements)
  {
    by_key[{p.appearance_map, p.id}] = &p;
  }
  MergeEvaluation e;
  std::size_t right = 0, placed = 0, placed_right_map = 0, truly_inside = 0;
  for (const TruthVertex& t : truth)
  {
    ++e.vertices;
    const auto keyed = by_key.find({t.appearance_map, t.id});
    const VertexPlacement* p = keyed != by_key.end() ? keyed->second : nullptr;
    if (!p)
    {
      const auto bare = by_key.find({"", t.id});
      p = bare != by_key.end() ? bare->second : nullptr;
    }
    if (!p)
    {
      ++e.missing;
      continue;
    }
    const bool same_map = p->grid_map == t.grid_map;
    right += same_map;
    truly_inside += !t.grid_map.empty();
    if (p->placed())
    {
      ++placed;
      if (same_map)
      {
        ++placed_right_map;
        e.errors.push_back((p->position - t.position).norm());
      }
    }
  }
  e.overlap_accuracy =
      e.vertices ? static_cast<double>(right) / static_cast<double>(e.vertices) : 0.0;
  e.precision = placed ? static_cast<double>(placed_right_map) / static_cast<double>(placed) : 0.0;
  e.recall = truly_inside
                 ? static_cast<double>(placed_right_map) / static_cast<double>(truly_inside)
                 : 0.0;
  e.placed_right = e.errors.size();
  if (!e.errors.empty())
  {
    e.mean_error = std::accumulate(e.errors.begin(), e.errors.end(), 0.0) /
                   static_cast<double>(e.errors.size());
    e.median_error = percentile(e.errors, 0.5);
    e.p90_error = percentile(e.errors, 0.9);
  }
  return e;
}

std::string formatEvaluation(const MergeEvaluation& e)
{
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(4);
  out << "vertices: " << e.vertices << "\n"
      << "missing: " << e.missing << "\n"
      << "overlap_accuracy: " << e.overlap_accuracy << "\n"
      << "precision: " << e.precision << "\n"
      << "recall: " << e.recall << "\n"
      << "placed_right: " << e.placed_right << "\n";
  out.precision(3);
  out << "mean_error_m: " << e.mean_error << "\n"
      << "median_error_m: " << e.median_error << "\n"
      << "p90_error_m: " << e.p90_error << "\n";
  return out.str();
}

}  // namespace wifi_map_merge
