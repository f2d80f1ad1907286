// The live merger's tests' shared fixtures: the office world, a sink of snapshots and errors,
// and an appearance map fed one vertex at a time as over LCM.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/grid_model.h"
#include "wifi_map_merge/merger/live_merger.h"

namespace wifi_map_merge::merger::test
{
namespace fs = std::filesystem;

/// One `wmm gen` dataset for the whole suite (a few seconds to make).
inline const Dataset& office()
{
  static const Dataset dataset = []
  {
    const fs::path dir =
        fs::temp_directory_path() / ("wmm_live_merger_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const std::string command = std::string(WMM_TOOL_PATH) + " gen --world office --seed 1 --out " +
                                dir.string() + " > /dev/null";
    if (std::system(command.c_str()) != 0) throw std::runtime_error("failed: " + command);
    Dataset d = readDataset(dir.string());
    fs::remove_all(dir);
    return d;
  }();
  return dataset;
}

/// Collects what the live merger reports.
struct Sink
{
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<std::shared_ptr<const MergeSnapshot>> snapshots;
  std::vector<std::string> errors;
  LiveMerger::SnapshotCallback snapshot()
  {
    return [this](std::shared_ptr<const MergeSnapshot> s)
    {
      std::lock_guard<std::mutex> lock(mutex);
      snapshots.push_back(std::move(s));
      changed.notify_all();
    };
  }
  /// Waits for a snapshot that satisfies `good` (the bound fails a broken test, it is no
  /// speed requirement).
  template <class Good>
  bool waitForSnapshot(Good good)
  {
    std::unique_lock<std::mutex> lock(mutex);
    return changed.wait_for(lock, std::chrono::seconds(120),
                            [&] { return !snapshots.empty() && good(*snapshots.back()); });
  }
  LiveMerger::ErrorCallback error()
  {
    return [this](const std::string& e)
    {
      std::lock_guard<std::mutex> lock(mutex);
      errors.push_back(e);
    };
  }
  std::vector<std::string> errorList()
  {
    std::lock_guard<std::mutex> lock(mutex);
    return errors;
  }
};

/// Feeds an appearance map one vertex at a time, each edge with its larger end (as over LCM).
inline void feedOneByOne(LiveMerger& live, const AppearanceMap& map)
{
  std::vector<AppearanceVertex> vertices = map.vertices;
  std::sort(vertices.begin(), vertices.end(),
            [](const auto& a, const auto& b) { return a.id < b.id; });
  for (const AppearanceVertex& v : vertices)
  {
    std::vector<AppearanceEdge> edges;
    for (const AppearanceEdge& e : map.edges)
      if (std::max(e.source, e.target) == v.id)
        edges.push_back({v.id, std::min(e.source, e.target), e.weight});
    live.addVertices(map.name, {v}, edges);
  }
}

/// The batch merge of the office's camera map against the model of `first` extended by `added`
/// (GridModel::extend), what a live merger that extended a grown map should publish.
inline std::vector<VertexPlacement> extendedBatchMerge(const GridWifiMap& first,
                                                       const std::vector<GridScan>& added)
{
  Merger batch;
  batch.setGridModel(GridModel::extend(GridModel::train(first, EngineOptions()), added));
  batch.addAppearanceMap(office().appearance_maps.front());
  batch.merge();
  return batch.placements();
}

/// Same grid map for every vertex, positions within `tolerance` metres.
inline void expectSamePlacements(const std::vector<VertexPlacement>& got,
                                 const std::vector<VertexPlacement>& expected, double tolerance)
{
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
  {
    EXPECT_EQ(got[i].grid_map, expected[i].grid_map) << "vertex " << got[i].id;
    EXPECT_NEAR((got[i].position - expected[i].position).norm(), 0.0, tolerance)
        << "vertex " << got[i].id;
  }
}

/// Scans [first, last) of `map`.
inline std::vector<GridScan> scansOf(const GridWifiMap& map, std::size_t first, std::size_t last)
{
  return {map.scans.begin() + static_cast<long>(first),
          map.scans.begin() + static_cast<long>(last)};
}

/// `map` with only its first `count` scans.
inline GridWifiMap firstScans(const GridWifiMap& map, std::size_t count)
{
  GridWifiMap head = map;
  head.scans.resize(count);
  return head;
}

/// Waits for `done` (the bound fails a broken test, it is no speed requirement).
template <class Done>
bool waitFor(Done done)
{
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!done() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return done();
}

/// A live merger that extends grown maps: no full training for minutes, no merge from scratch
/// when idle.
inline LiveMergerOptions extendingOptions()
{
  LiveMergerOptions options;
  options.idle_full_merge_delay = 0.0;
  options.min_train_interval = 600.0;
  return options;
}

}  // namespace wifi_map_merge::merger::test
