// wmm_merger_bench --extend: a grown grid map extended instead of trained again.
#include "merger_bench_extend.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <memory>
#include <mutex>
#include <vector>

#include "wifi_map_merge/core/merger.h"
#include "wifi_map_merge/merger/live_merger.h"

namespace
{
using wifi_map_merge::GridModel;
using wifi_map_merge::Merger;
using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point start)
{
  return 1e3 * std::chrono::duration<double>(Clock::now() - start).count();
}

std::unique_ptr<Merger> mergerOf(const std::vector<std::shared_ptr<const GridModel>>& models,
                                 const wifi_map_merge::Dataset& dataset)
{
  auto merger = std::make_unique<Merger>();
  for (const auto& model : models) merger->setGridModel(model);
  for (const auto& map : dataset.appearance_maps) merger->addAppearanceMap(map);
  merger->merge();
  return merger;
}

/// Decisions alike and placement differences (vertices placed in the same map by both).
void compare(const char* what, const Merger& got, const Merger& expected)
{
  const auto a = got.placements(), b = expected.placements();
  std::size_t same = 0;
  std::vector<double> moved;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
  {
    same += a[i].grid_map == b[i].grid_map;
    if (a[i].placed() && a[i].grid_map == b[i].grid_map)
      moved.push_back((a[i].position - b[i].position).norm());
  }
  std::sort(moved.begin(), moved.end());
  double mean = 0.0;
  for (const double m : moved) mean += m / static_cast<double>(moved.size());
  const auto at = [&](double q) {
    return moved.empty() ? 0.0 : moved[std::min(moved.size() - 1, std::size_t(q * moved.size()))];
  };
  std::printf(
      "  %s: same decision %zu of %zu (%.4f); placement moved mean %.3f m, median %.3f, "
      "p90 %.3f, p99 %.3f, max %.3f (%zu placed by both)\n",
      what, same, a.size(), a.empty() ? 0.0 : double(same) / double(a.size()), mean, at(0.5),
      at(0.9), at(0.99), moved.empty() ? 0.0 : moved.back(), moved.size());
}
/// The same growth through a LiveMerger: from setGridMap of the grown map (the whole map, as a
/// grid robot republishes it) to the snapshot of the merge that read the new scans.
void liveExtend(const wifi_map_merge::Dataset& dataset, const wifi_map_merge::GridWifiMap& first,
                const wifi_map_merge::GridWifiMap& whole)
{
  namespace mm = wifi_map_merge::merger;
  if (static_cast<double>(whole.scans.size() - first.scans.size()) >
      mm::LiveMerger::kExtendShare * static_cast<double>(first.scans.size()))
  {
    std::printf("  live merger: more than %.0f %% new scans are trained in full; not timed\n",
                100.0 * mm::LiveMerger::kExtendShare);
    return;
  }
  mm::LiveMergerOptions options;
  options.idle_full_merge_delay = 0.0;  // no merge from scratch to wait behind
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t rereads = 0;
  Clock::time_point published;
  mm::LiveMerger live(
      options,
      [&](std::shared_ptr<const mm::MergeSnapshot> s)
      {
        std::lock_guard<std::mutex> lock(mutex);
        rereads = s->stage_times.grown_rereads;
        published = Clock::now();
        changed.notify_all();
      },
      [](const std::string& e) { std::fprintf(stderr, "error: %s\n", e.c_str()); });
  live.setGridMap(first);
  for (std::size_t m = 1; m < dataset.grid_maps.size(); ++m) live.setGridMap(dataset.grid_maps[m]);
  for (const auto& map : dataset.appearance_maps)
    live.addVertices(map.name, map.vertices, map.edges);
  live.waitForFullMerge(600.0);
  wifi_map_merge::GridWifiMap grown = whole;  // as a converted message, handed over
  const auto start = Clock::now();
  live.setGridMap(std::move(grown));
  const double handed_ms = msSince(start);
  std::unique_lock<std::mutex> lock(mutex);
  const bool done = changed.wait_for(lock, std::chrono::seconds(120), [&] { return rereads > 0; });
  const mm::LiveMergerStats stats = live.stats();
  std::printf(
      "  live merger: setGridMap %.0f ms, %s %.0f ms after it (%llu extension(s), %llu "
      "full training(s))\n",
      handed_ms, done ? "updated merge published" : "NOT published within 120 s",
      1e3 * std::chrono::duration<double>(published - start).count(),
      static_cast<unsigned long long>(stats.extensions),
      static_cast<unsigned long long>(stats.trainings));
}
}  // namespace

int extendBench(const wifi_map_merge::Dataset& dataset, std::size_t added, std::size_t repeat)
{
  wifi_map_merge::GridWifiMap whole = dataset.grid_maps.front();
  added = std::min(added, whole.scans.size() - 1);
  wifi_map_merge::GridWifiMap first = whole;
  first.scans.resize(whole.scans.size() - added);
  const std::vector<wifi_map_merge::GridScan> tail(whole.scans.end() - static_cast<long>(added),
                                                   whole.scans.end());
  auto start = Clock::now();
  const auto base = GridModel::train(first, wifi_map_merge::EngineOptions());
  const double base_ms = msSince(start);
  start = Clock::now();
  const auto full = GridModel::train(whole, wifi_map_merge::EngineOptions());
  const double full_ms = msSince(start);
  std::vector<std::shared_ptr<const GridModel>> models{base};
  for (std::size_t m = 1; m < dataset.grid_maps.size(); ++m)
    models.push_back(GridModel::train(dataset.grid_maps[m], wifi_map_merge::EngineOptions()));
  auto live = mergerOf(models, dataset);
  std::size_t vertices = 0;
  for (const auto& map : dataset.appearance_maps) vertices += map.vertices.size();
  std::printf(
      "merger_bench --extend: '%s' %zu + %zu scans, %zu vertices; train %.0f ms, "
      "full retrain %.0f ms\n",
      whole.name.c_str(), first.scans.size(), added, vertices, base_ms, full_ms);
  std::shared_ptr<const GridModel> extended;
  for (std::size_t r = 0; r < repeat; ++r)
  {
    if (r > 0)  // back to the base model: its column is read whole again
    {
      live->setGridModel(base);
      live->merge();
    }
    const std::size_t rereads = live->stageTimes().grown_rereads;
    start = Clock::now();
    extended = GridModel::extend(base, tail);
    const double extend_ms = msSince(start);
    const auto merge_start = Clock::now();
    live->setGridModel(extended);
    live->merge();
    const double merge_ms = msSince(merge_start);
    const auto read_start = Clock::now();
    const auto placements = live->placements();
    const auto summaries = live->overlapSummaries();
    const double read_ms = msSince(read_start);
    std::printf(
        "  extend %.0f ms + merge %.0f ms (%zu vertices read again) + read %.0f ms: "
        "updated merge %.0f ms after the scans (target <= 1000)\n",
        extend_ms, merge_ms, live->stageTimes().grown_rereads - rereads, read_ms, msSince(start));
  }
  // The retrained model handed over: its whole column is read again (the prepare thread's work
  // in a live merger), after the training above.
  start = Clock::now();
  live->setGridModel(full);
  live->merge();
  std::printf("  full retrain's column re-read %.0f ms (+ %.0f ms training)\n", msSince(start),
              full_ms);
  live.reset();
  models[0] = extended;
  const auto extended_merge = mergerOf(models, dataset);
  models[0] = full;
  const auto full_merge = mergerOf(models, dataset);
  compare("extended against full retrain", *extended_merge, *full_merge);
  wifi_map_merge::EngineOptions reseeded;
  reseeded.forest.seed = 1;
  models[0] = GridModel::train(whole, reseeded);
  compare("full retrain with another forest seed against it", *mergerOf(models, dataset),
          *full_merge);
  liveExtend(dataset, first, whole);
  return 0;
}
