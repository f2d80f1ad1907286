#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <thread>

#include "live_merger_test_support.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/grid_model.h"
#include "wifi_map_merge/merger/live_merger.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;
using namespace wifi_map_merge::merger::test;

namespace
{
std::vector<VertexPlacement> batchMerge(const Dataset& dataset)
{
  Merger merger;
  for (const GridWifiMap& map : dataset.grid_maps) merger.setGridMap(map);
  for (const AppearanceMap& map : dataset.appearance_maps) merger.addAppearanceMap(map);
  merger.merge();
  return merger.placements();
}

AppearanceVertex vertex(VertexId id)
{
  AppearanceVertex v;
  v.id = id;
  v.stamp = static_cast<double>(id);
  v.readings = {{"a4:2b:8c:01:02:03", -60.0}};
  return v;
}
}  // namespace

TEST(LiveMergerTest, TheFullMergeOfVerticesFedOneByOneEqualsTheBatchMerge)
{
  Sink sink;
  LiveMergerOptions options;
  options.idle_full_merge_delay = 0.0;  // only the explicit full merge below
  LiveMerger live(options, sink.snapshot(), sink.error());
  for (const GridWifiMap& map : office().grid_maps) live.setGridMap(map);
  feedOneByOne(live, office().appearance_maps.front());
  ASSERT_TRUE(live.waitForFullMerge(120.0));
  const auto snapshot = live.latest();
  ASSERT_TRUE(snapshot && snapshot->full);
  EXPECT_EQ(snapshot->vertices, 250u);
  EXPECT_EQ(snapshot->grid_maps, std::vector<std::string>{"a"});
  const std::vector<VertexPlacement> expected = batchMerge(office());
  ASSERT_EQ(snapshot->placements.size(), expected.size());
  std::size_t placed = 0;
  for (std::size_t i = 0; i < expected.size(); ++i)
  {
    const VertexPlacement& got = snapshot->placements[i];
    EXPECT_EQ(got.id, expected[i].id);
    EXPECT_EQ(got.grid_map, expected[i].grid_map) << "vertex " << got.id;
    EXPECT_NEAR((got.position - expected[i].position).norm(), 0.0, 1e-9) << "vertex " << got.id;
    placed += got.placed() ? 1 : 0;
  }
  EXPECT_GT(placed, 0u);
  EXPECT_TRUE(sink.errorList().empty());
  EXPECT_EQ(live.stats().trainings, 1u);
}

// A retrained grid map is evaluated off the merge thread against a snapshot and swapped in
// with its column; with nothing arriving meanwhile the merge that takes it in is the batch
// merge of the final map, though no merge from scratch ran.
TEST(LiveMergerTest, ARetrainedMapIsEvaluatedOffTheMergeThreadAndGivesTheBatchMerge)
{
  Sink sink;
  LiveMergerOptions options;
  options.idle_full_merge_delay = 0.0;  // no merge from scratch when idle
  LiveMerger live(options, sink.snapshot(), sink.error());
  const GridWifiMap& full = office().grid_maps.front();
  GridWifiMap first = full;  // the first survey: its first 60 %
  first.scans.resize(full.scans.size() * 6 / 10);
  live.setGridMap(first);
  ASSERT_TRUE(live.waitForFullMerge(60.0));
  feedOneByOne(live, office().appearance_maps.front());
  ASSERT_TRUE(
      sink.waitForSnapshot([](const MergeSnapshot& s) { return s.placements.size() == 250; }));
  const std::uint64_t full_merges = live.stats().full_merges;
  live.setGridMap(full);
  Dataset final_dataset = office();
  final_dataset.grid_maps = {full};
  const std::vector<VertexPlacement> expected = batchMerge(final_dataset);
  const auto same = [&](const std::vector<VertexPlacement>& got)
  {
    return got.size() == expected.size() &&
           std::equal(got.begin(), got.end(), expected.begin(),
                      [](const VertexPlacement& a, const VertexPlacement& b)
                      {
                        return a.id == b.id && a.grid_map == b.grid_map &&
                               a.position == b.position &&
                               a.overlap_confidence == b.overlap_confidence;
                      });
  };
  // Until the retrained model is in.
  waitFor([&] { return live.stats().trainings == 2 && same(live.latest()->placements); });
  EXPECT_TRUE(same(live.latest()->placements)) << "the batch merge of the final map";
  EXPECT_EQ(live.stats().full_merges, full_merges) << "the swap needs no merge from scratch";
  EXPECT_GE(live.stats().prepared_models, 1u);
  EXPECT_TRUE(sink.errorList().empty());
}

// A WiFi map that grew by a few scans since its last full training is extended, not trained
// again: at once, though min_train_interval would hold a training back for minutes, and its
// merge is then the batch merge of the extended model.
TEST(LiveMergerTest, AMapGrownByAFewScansIsExtendedAtOnceNotTrainedAgain)
{
  Sink sink;
  LiveMerger live(extendingOptions(), sink.snapshot(), sink.error());
  const GridWifiMap& full = office().grid_maps.front();
  // All but its last 5 %: within kExtendShare.
  const GridWifiMap first = firstScans(full, full.scans.size() * 95 / 100);
  live.setGridMap(first);
  ASSERT_TRUE(live.waitForFullMerge(60.0));
  feedOneByOne(live, office().appearance_maps.front());
  ASSERT_TRUE(
      sink.waitForSnapshot([](const MergeSnapshot& s) { return s.placements.size() == 250; }));
  live.setGridMap(full);
  waitFor([&] { return live.stats().extensions > 0; });
  ASSERT_EQ(live.stats().extensions, 1u) << "not held back by min_train_interval";
  ASSERT_TRUE(live.waitForFullMerge(120.0));
  EXPECT_EQ(live.stats().trainings, 1u) << "no full training of the grown map";

  expectSamePlacements(
      live.latest()->placements,
      extendedBatchMerge(first, scansOf(full, first.scans.size(), full.scans.size())), 1e-9);
  EXPECT_TRUE(sink.errorList().empty());
}

TEST(LiveMergerTest, IncrementalSnapshotsPublishEveryVertexAndThenConvergeWhenIdle)
{
  Sink sink;
  LiveMergerOptions options;
  options.idle_full_merge_delay = 0.2;
  LiveMerger live(options, sink.snapshot(), sink.error());
  for (const GridWifiMap& map : office().grid_maps) live.setGridMap(map);
  ASSERT_TRUE(live.waitForFullMerge(60.0));  // the model is trained
  feedOneByOne(live, office().appearance_maps.front());
  ASSERT_TRUE(live.waitForFullMerge(120.0));
  std::lock_guard<std::mutex> lock(sink.mutex);
  std::size_t receipts = 0, incremental = 0;
  for (const auto& s : sink.snapshots)
  {
    receipts += s->receipts.size();
    incremental += s->full ? 0 : 1;
  }
  EXPECT_EQ(receipts, 250u);  // every addVertices call reached a published snapshot
  EXPECT_GT(incremental, 0u);
  EXPECT_TRUE(sink.snapshots.back()->full);
  EXPECT_EQ(sink.snapshots.back()->placements.size(), 250u);
}

TEST(LiveMergerTest, ABigMapInTrainingHoldsUpNeitherTheOtherMapsNorTheMerges)
{
  // "big" trains until the test releases it; meanwhile "a" trains and the camera's vertices
  // are merged against it.
  std::mutex gate_mutex;
  std::condition_variable gate;
  bool big_started = false, released = false;
  LiveMergerOptions options;
  options.idle_full_merge_delay = 0.0;
  options.training_threads = 2;  // 'big' on one thread, 'a' on the other
  options.trainer = [&](const GridWifiMap& map, const EngineOptions& engine)
  {
    if (map.name == "big")
    {
      std::unique_lock<std::mutex> lock(gate_mutex);
      big_started = true;
      gate.notify_all();
      gate.wait(lock, [&] { return released; });
    }
    return GridModel::train(map, engine);
  };
  Sink sink;
  LiveMerger live(options, sink.snapshot(), sink.error());
  GridWifiMap big = office().grid_maps.front();
  big.name = "big";
  live.setGridMap(big);
  {
    std::unique_lock<std::mutex> lock(gate_mutex);
    gate.wait(lock, [&] { return big_started; });
  }
  live.setGridMap(office().grid_maps.front());
  feedOneByOne(live, office().appearance_maps.front());
  const bool merged_meanwhile = sink.waitForSnapshot(
      [](const MergeSnapshot& s)
      {
        std::size_t placed = 0;
        for (const VertexPlacement& p : s.placements) placed += p.placed() ? 1 : 0;
        return s.grid_maps == std::vector<std::string>{"a"} && s.placements.size() == 250 &&
               placed > 0;
      });
  {
    std::lock_guard<std::mutex> lock(gate_mutex);
    released = true;
  }
  gate.notify_all();
  EXPECT_TRUE(merged_meanwhile) << "no merge against 'a' while 'big' trained";
  ASSERT_TRUE(live.waitForFullMerge(120.0));
  EXPECT_EQ(live.latest()->grid_maps, (std::vector<std::string>{"a", "big"}));
  EXPECT_EQ(live.stats().trainings, 2u);
}

TEST(LiveMergerTest, AnUnchangedWifiMapIsNotTrainedAgainAndAChangedOneIs)
{
  Sink sink;
  LiveMerger live(LiveMergerOptions(), sink.snapshot(), sink.error());
  GridWifiMap map = office().grid_maps.front();
  live.setGridMap(map);
  ASSERT_TRUE(live.waitForFullMerge(60.0));
  live.setGridMap(map);
  ASSERT_TRUE(live.waitForFullMerge(60.0));
  EXPECT_EQ(live.stats().trainings, 1u);
  EXPECT_EQ(live.stats().trainings_skipped, 1u);
  map.scans.front().readings.front().rssi -= 1.0;
  live.setGridMap(map);
  ASSERT_TRUE(live.waitForFullMerge(60.0));
  EXPECT_EQ(live.stats().trainings, 2u);
}

TEST(LiveMergerTest, BadEdgesAndRepeatedVerticesAreDroppedAndReportedTheRestKept)
{
  Sink sink;
  LiveMerger live(LiveMergerOptions(), sink.snapshot(), sink.error());
  live.addVertices("cam", {vertex(0)}, {});
  live.addVertices("cam", {vertex(1)}, {{1, 99, 1.0}, {1, 0, -2.0}, {1, 0, 5.0}});
  live.addVertices("cam", {vertex(0)}, {});
  ASSERT_TRUE(live.waitForFullMerge(30.0));
  const auto errors = sink.errorList();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NE(errors[0].find("appearance map 'cam': edge 1-99"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("edge 1-0 (weight -2"), std::string::npos) << errors[1];
  EXPECT_NE(errors[2].find("vertex 0 received again"), std::string::npos) << errors[2];
  const auto graphs = live.graphs();
  ASSERT_EQ(graphs.at("cam").vertices.size(), 2u);
  ASSERT_EQ(graphs.at("cam").edges.size(), 1u);
  EXPECT_EQ(graphs.at("cam").edges[0].weight, 5.0);
  EXPECT_EQ(live.stats().errors, 3u);
}

TEST(LiveMergerTest, WithoutAGridMapVerticesAreUndecidedAndAnUntrainableMapIsReported)
{
  Sink sink;
  LiveMerger live(LiveMergerOptions(), sink.snapshot(), sink.error());
  GridWifiMap empty;
  empty.name = "empty";
  live.setGridMap(empty);
  live.addVertices("cam", {vertex(0), vertex(1)}, {{1, 0, 3.0}});
  ASSERT_TRUE(live.waitForFullMerge(30.0));
  const auto snapshot = live.latest();
  ASSERT_TRUE(snapshot);
  EXPECT_TRUE(snapshot->grid_maps.empty());
  ASSERT_EQ(snapshot->placements.size(), 2u);
  EXPECT_FALSE(snapshot->placements[0].placed());
  const auto errors = sink.errorList();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("grid map 'empty' (0 scans) cannot be trained"), std::string::npos)
      << errors[0];
}

TEST(LiveMergerOptionsTest, ANegativeIntervalIsRefusedByName)
{
  LiveMergerOptions options;
  options.min_merge_interval = -1.0;
  try
  {
    options.validate();
    FAIL() << "no error";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("min_merge_interval"), std::string::npos);
  }
}

TEST(LiveMergerOptionsTest, NoTrainingThreadIsRefusedByName)
{
  LiveMergerOptions options;
  options.training_threads = 0;
  try
  {
    options.validate();
    FAIL() << "no error";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("training_threads"), std::string::npos);
  }
}
