// Receipt -> publication latency of the live merger: a dataset's grid maps are trained, the
// first --preload vertices of its first appearance map are merged, then every further vertex
// is added alone and timed until the snapshot that holds it is handed to the publisher.
//   wmm_merger_bench DATASET_DIR [--preload 250] [--count 50]
#include <algorithm>
#include <condition_variable>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <string>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/merger/live_merger.h"

namespace mm = wifi_map_merge::merger;
using wifi_map_merge::AppearanceEdge;
using wifi_map_merge::AppearanceVertex;

namespace
{
/// Edges travel with their larger end, as over LCM.
std::vector<AppearanceEdge> edgesArrivingWith(const wifi_map_merge::AppearanceMap& map,
                                              wifi_map_merge::VertexId id)
{
  std::vector<AppearanceEdge> edges;
  for (const AppearanceEdge& e : map.edges)
  {
    const auto larger = std::max(e.source, e.target);
    if (larger == id) edges.push_back({larger, std::min(e.source, e.target), e.weight});
  }
  return edges;
}

void printLatencies(std::vector<double> latencies, std::size_t preload)
{
  std::sort(latencies.begin(), latencies.end());
  double mean = 0.0;
  for (double l : latencies) mean += l / latencies.size();
  std::cout << "merger_bench: one new vertex on a " << preload << "-vertex graph, "
            << latencies.size() << " samples: latency ms mean " << mean << " p50 "
            << latencies[latencies.size() / 2] << " p95 "
            << latencies[std::min(latencies.size() - 1, latencies.size() * 95 / 100)] << " max "
            << latencies.back() << " (target <= 100)\n";
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc < 2)
  {
    std::cerr << "usage: wmm_merger_bench DATASET_DIR [--preload N] [--count N]\n";
    return 2;
  }
  std::size_t preload = 250, count = 50;
  for (int i = 2; i + 1 < argc; i += 2)
  {
    const std::string option = argv[i];
    if (option == "--preload")
      preload = std::strtoul(argv[i + 1], nullptr, 10);
    else if (option == "--count")
      count = std::strtoul(argv[i + 1], nullptr, 10);
  }
  const wifi_map_merge::Dataset dataset = wifi_map_merge::readDataset(argv[1]);
  if (dataset.appearance_maps.empty() || dataset.grid_maps.empty())
  {
    std::cerr << "wmm_merger_bench: " << argv[1] << " needs a grid map and an appearance map\n";
    return 1;
  }
  mm::LiveMergerOptions options;
  options.idle_full_merge_delay = 0.0;  // time the incremental path only
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t published_vertices = 0;
  mm::LiveMerger live(
      options,
      [&](std::shared_ptr<const mm::MergeSnapshot> s)
      {
        std::lock_guard<std::mutex> lock(mutex);
        published_vertices =
            s->grid_maps.size() == dataset.grid_maps.size() ? s->placements.size() : 0;
        changed.notify_all();
      },
      [](const std::string& e) { std::cerr << "error: " << e << "\n"; });
  const auto waitFor = [&](std::size_t vertices)
  {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait(lock, [&] { return published_vertices >= vertices; });
  };

  const auto& map = dataset.appearance_maps.front();
  std::vector<AppearanceVertex> vertices = map.vertices;
  std::sort(vertices.begin(), vertices.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  preload = std::min(preload, vertices.size());
  count = std::min(count, vertices.size() - preload);
  const auto edgesOf = [&](std::size_t index)
  { return edgesArrivingWith(map, vertices[index].id); };

  const auto start = std::chrono::steady_clock::now();
  for (const auto& grid : dataset.grid_maps) live.setGridMap(grid);
  std::vector<AppearanceVertex> first(vertices.begin(), vertices.begin() + preload);
  std::vector<AppearanceEdge> first_edges;
  for (std::size_t i = 0; i < preload; ++i)
    for (const AppearanceEdge& e : edgesOf(i)) first_edges.push_back(e);
  live.addVertices(map.name, first, first_edges);
  waitFor(preload);
  const double setup =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<double> latencies;
  for (std::size_t i = preload; i < preload + count; ++i)
  {
    const auto receipt = std::chrono::steady_clock::now();
    live.addVertices(map.name, {vertices[i]}, edgesOf(i), receipt);
    waitFor(i + 1);
    latencies.push_back(
        1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - receipt).count());
  }
  std::cout << "merger_bench: " << dataset.grid_maps.size() << " grid map(s), train + first "
            << preload << " vertices " << setup << " s\n";
  if (!latencies.empty()) printLatencies(latencies, preload);
  return 0;
}
