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
// --growth: the merge thread's re-read of grown estimates and the prepare thread's snapshot: a
// core Merger holds every grid map and the first two thirds of the first appearance map, merged;
// then the rest is added a vertex at a time, each merged, and the merge at which the map has
// grown by half (its estimates are read again) is timed beside the median of the others. Last,
// --copies more copies of the appearance map are added and Merger::snapshot() is timed.
//   wmm_merger_bench DATASET_DIR --growth [--repeat 3] [--copies 49]
// --extend N: the first grid map's last N scans added by GridModel::extend (merger_bench_extend.h).
//   wmm_merger_bench DATASET_DIR --extend 100 [--repeat 3]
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

#include "merger_bench_extend.h"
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

struct MergeTimes
{
  std::vector<double> wall_ms, cpu_ms;
  std::vector<std::size_t> evaluations, offset_votes;  ///< StageTimes' counts, this merge's
};

/// One merge's wall and CPU (every thread's) milliseconds.
void timeMerge(wifi_map_merge::Merger& merger, MergeTimes& times)
{
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu = std::clock();
  const wifi_map_merge::StageTimes before = merger.stageTimes();
  merger.merge();
  times.wall_ms.push_back(1e3 * secondsSince(start));
  times.cpu_ms.push_back(1e3 * static_cast<double>(std::clock() - cpu) / CLOCKS_PER_SEC);
  times.evaluations.push_back(merger.stageTimes().evaluations - before.evaluations);
  times.offset_votes.push_back(merger.stageTimes().offset_votes - before.offset_votes);
}

double medianMs(std::vector<double> ms)
{
  if (ms.empty()) return 0.0;
  std::nth_element(ms.begin(), ms.begin() + static_cast<long>(ms.size() / 2), ms.end());
  return ms[ms.size() / 2];
}

int growthBench(const wifi_map_merge::Dataset& dataset, std::size_t repeat, std::size_t copies)
{
  using wifi_map_merge::GridModel;
  const wifi_map_merge::EngineOptions engine;
  std::vector<std::shared_ptr<const GridModel>> models;
  for (const auto& grid : dataset.grid_maps) models.push_back(GridModel::train(grid, engine));
  const auto& map = dataset.appearance_maps.front();
  std::vector<AppearanceVertex> vertices = map.vertices;
  std::sort(vertices.begin(), vertices.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  const std::size_t preload = vertices.size() * 2 / 3;
  // Merger::AppearanceState::growthThreshold: grown by half (at least 8) since the last read.
  const std::size_t reread_at = preload + std::max<std::size_t>(8, preload / 2);
  MergeTimes reread, others;
  std::vector<double> snapshot_ms;
  for (std::size_t r = 0; r < repeat; ++r)
  {
    wifi_map_merge::Merger merger(engine);
    for (const auto& model : models) merger.setGridModel(model);
    std::vector<AppearanceEdge> edges;
    for (std::size_t i = 0; i < preload; ++i)
      for (const AppearanceEdge& e : edgesArrivingWith(map, vertices[i].id)) edges.push_back(e);
    merger.addVertices(map.name, {vertices.begin(), vertices.begin() + preload}, edges);
    merger.merge();
    for (std::size_t i = preload; i < vertices.size(); ++i)
    {
      merger.addVertices(map.name, {vertices[i]}, edgesArrivingWith(map, vertices[i].id));
      timeMerge(merger, i + 1 == reread_at ? reread : others);
    }
    for (std::size_t c = 0; c < copies; ++c)
      merger.addVertices(map.name + "_copy" + std::to_string(c), vertices, map.edges);
    const auto start = std::chrono::steady_clock::now();
    const auto maps = merger.snapshot();
    snapshot_ms.push_back(1e3 * secondsSince(start));
  }
  std::cout << "merger_bench --growth: " << models.size() << " grid maps, " << preload << " + "
            << vertices.size() - preload << " vertices, " << repeat << " rounds\n";
  for (std::size_t r = 0; r < reread.wall_ms.size(); ++r)
    std::cout << "  re-read merge at " << reread_at << " vertices: " << reread.wall_ms[r]
              << " ms wall, " << reread.cpu_ms[r] << " ms CPU; " << reread.evaluations[r]
              << " evaluations, " << reread.offset_votes[r] << " card-offset votes read\n";
  std::cout << "  other merges: median " << medianMs(others.wall_ms) << " ms wall, "
            << medianMs(others.cpu_ms) << " ms CPU\n";
  std::cout << "  snapshot of " << copies + 1 << " maps: best "
            << *std::min_element(snapshot_ms.begin(), snapshot_ms.end()) << " ms, median "
            << medianMs(snapshot_ms) << " ms\n";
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
  std::size_t preload = 250, count = 50, repeat = 3, copies = 49, extend = 0;
  bool retrain = false, growth = false;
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
    if (option == "--growth")
    {
      o.growth = true;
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
    else if (option == "--copies")
      o.copies = value;
    else if (option == "--extend")
      o.extend = value;
    else
      throw std::invalid_argument("unknown option " + option);
  }
  return o;
}

int usage(const char* why)
{
  std::cerr << "wmm_merger_bench: " << why << "\nusage: wmm_merger_bench DATASET_DIR "
            << "[--preload N] [--count N] | --retrain [--repeat N] | --growth [--repeat N] "
               "[--copies N] | --extend N [--repeat N]\n";
  return 2;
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
    return usage(e.what());
  }
  std::size_t preload = bench.preload, count = bench.count;
  const wifi_map_merge::Dataset dataset = wifi_map_merge::readDataset(argv[1]);
  if (dataset.appearance_maps.empty() || dataset.grid_maps.empty())
  {
    std::cerr << "wmm_merger_bench: " << argv[1] << " needs a grid map and an appearance map\n";
    return 1;
  }
  const std::size_t repeat = std::max<std::size_t>(1, bench.repeat);
  if (bench.retrain || bench.growth || bench.extend > 0)
    return bench.retrain  ? retrainBench(dataset, bench.repeat)
           : bench.growth ? growthBench(dataset, repeat, bench.copies)
                          : extendBench(dataset, bench.extend, repeat);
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
