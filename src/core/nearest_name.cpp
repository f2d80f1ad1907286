#include "wifi_map_merge/core/nearest_name.h"

#include <algorithm>

namespace wifi_map_merge
{
std::size_t editDistance(const std::string& a, const std::string& b)
{
  // One row of the dynamic programme at a time: row[j] = distance(a[0..i), b[0..j)).
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
  {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
    {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string nearestName(const std::string& name, const std::vector<std::string>& candidates)
{
  const std::size_t allowed = std::max<std::size_t>(2, name.size() / 3);
  std::string best;
  std::size_t best_distance = allowed + 1;
  for (const std::string& candidate : candidates)
  {
    const std::size_t distance = editDistance(name, candidate);
    if (distance < best_distance)
    {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

}  // namespace wifi_map_merge
