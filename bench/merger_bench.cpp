// Receipt -> publication latency of the live merger: a dataset's grid maps are trained, the
// first --preload vertices of its first appearance map are merged, then every further vertex
// is added alone and timed until the snapshot that holds it is handed to the publisher.
//   wmm_merger_bench DATASET_DIR [--preload 250] [--count 50]
// --retrain: the merge thread's work when one grid map is retrained: a core Merger holds every
// grid map (the first one trained on the first two thirds of its scans) and every vertex of the
// dataset's appearance maps, then the first grid map's model is replaced by one trained on all
// its scans and the merge that follows is timed.
// For comparison it also times handing every grid map over again (what one retraining cost when
// it re-evaluated every vertex against every grid map).
//   wmm_merger_bench DATASET_DIR --retrain [--repeat 3]
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/merger.h"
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

double secondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int retrainBench(const wifi_map_merge::Dataset& dataset, std::size_t repeat)
{
  using wifi_map_merge::GridModel;
  const wifi_map_merge::EngineOptions engine;
  std::vector<std::shared_ptr<const GridModel>> models;
  for (const auto& grid : dataset.grid_maps) models.push_back(GridModel::train(grid, engine));
  wifi_map_merge::GridWifiMap first = dataset.grid_maps.front();
  first.scans.resize(first.scans.size() * 2 / 3);
  const auto first_survey = GridModel::train(first, engine);
  wifi_map_merge::Merger merger(engine);
  merger.setGridModel(first_survey);
  for (std::size_t m = 1; m < models.size(); ++m) merger.setGridModel(models[m]);
  std::size_t vertices = 0;
  for (const auto& map : dataset.appearance_maps)
  {
    merger.addAppearanceMap(map);
    vertices += map.vertices.size();
  }
  auto start = std::chrono::steady_clock::now();
  merger.merge();
  std::cout << "merger_bench --retrain: " << models.size() << " grid maps, " << vertices
            << " vertices in " << dataset.appearance_maps.size() << " appearance maps; first merge "
            << secondsSince(start) << " s\n";
  // Each round: the first map retrained alone, then every map handed over again, which is the
  // work each retraining cost before grid maps were evaluated one column at a time.
  const auto timed = [&](const std::string& what, const std::vector<std::size_t>& replaced)
  {
    const wifi_map_merge::StageTimes before = merger.stageTimes();
    start = std::chrono::steady_clock::now();
    const std::clock_t cpu = std::clock();  // every thread's: steadier than wall on a busy host
    for (const std::size_t m : replaced) merger.setGridModel(models[m]);
    merger.merge();
    const double total = secondsSince(start);
    const double cpu_ms = 1e3 * static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC;
    const wifi_map_merge::StageTimes& t = merger.stageTimes();
    std::cout << "  " << what << " then merge: " << 1e3 * total << " ms wall, " << cpu_ms
              << " ms CPU (wall: evaluate " << 1e3 * (t.evaluate - before.evaluate) << ", overlap "
              << 1e3 * (t.overlap - before.overlap) << ", place " << 1e3 * (t.place - before.place)
              << ")\n";
  };
  std::vector<std::size_t> all(models.size());
  for (std::size_t m = 0; m < all.size(); ++m) all[m] = m;
  for (std::size_t r = 0; r < repeat; ++r)
  {
    merger.setGridModel(first_survey);
    merger.merge();
    timed("replace '" + models.front()->name() + "'", {0});
    timed("hand over all " + std::to_string(models.size()) + " maps again", all);
  }
  return 0;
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

struct BenchOptions
{
  std::size_t preload = 250, count = 50, repeat = 3;
  bool retrain = false;
};

/// Throws std::invalid_argument naming a bad option.
BenchOptions parseOptions(int argc, char** argv)
{
  BenchOptions o;
  for (int i = 2; i < argc; ++i)
  {
    const std::string option = argv[i];
    if (option == "--retrain")
    {
      o.retrain = true;
      continue;
    }
    if (i + 1 >= argc) throw std::invalid_argument(option + " needs a value");
    const std::size_t value = std::strtoul(argv[++i], nullptr, 10);
    if (option == "--preload")
      o.preload = value;
    else if (option == "--count")
      o.count = value;
    else if (option == "--repeat")
      o.repeat = value;
    else
      throw std::invalid_argument("unknown option " + option);
  }
  return o;
}
}  // namespace

int main(int argc, char** argv)
{
  BenchOptions bench;
  try
  {
    if (argc < 2) throw std::invalid_argument("no dataset");
    bench = parseOptions(argc, argv);
  }
  catch (const std::invalid_argument& e)
  {
    std::cerr << "wmm_merger_bench: " << e.what()
              << "\nusage: wmm_merger_bench DATASET_DIR [--preload N] [--count N] | --retrain "
                 "[--repeat N]\n";
    return 2;
  }
  std::size_t preload = bench.preload, count = bench.count;
  const wifi_map_merge::Dataset dataset = wifi_map_merge::readDataset(argv[1]);
  if (dataset.appearance_maps.empty() || dataset.grid_maps.empty())
  {
    std::cerr << "wmm_merger_bench: " << argv[1] << " needs a grid map and an appearance map\n";
    return 1;
  }
  if (bench.retrain) return retrainBench(dataset, bench.repeat);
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
