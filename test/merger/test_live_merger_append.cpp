// LiveMerger::appendGridScans: a WiFi map's updates (WifiMapUpdate) carry only its new scans.
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>

#include "live_merger_test_support.h"
#include "wifi_map_merge/core/grid_model.h"

using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;
using namespace wifi_map_merge::merger::test;

// Scans appended in two updates give the model and merge of the whole grown map set at once:
// extended from the trained version (no full training), then the whole map, when it comes,
// is known and skipped, as is an older whole map that arrives late.
TEST(LiveMergerAppendTest, AppendedScansExtendTheTrainedMapAsTheWholeGrownMapWould)
{
  Sink sink;
  LiveMerger live(extendingOptions(), sink.snapshot(), sink.error());
  const GridWifiMap& full = office().grid_maps.front();
  const std::size_t n = full.scans.size(), first = n * 95 / 100, middle = n * 97 / 100;
  EXPECT_FALSE(live.appendGridScans(full.name, scansOf(full, first, n))) << "no version yet";
  ASSERT_TRUE(live.setGridMap(firstScans(full, first)));
  ASSERT_TRUE(live.waitForFullMerge(60.0));
  feedOneByOne(live, office().appearance_maps.front());
  ASSERT_TRUE(
      sink.waitForSnapshot([](const MergeSnapshot& s) { return s.placements.size() == 250; }));

  ASSERT_TRUE(live.appendGridScans(full.name, scansOf(full, first, middle)));
  ASSERT_TRUE(live.appendGridScans(full.name, scansOf(full, middle, n)));
  ASSERT_TRUE(waitFor([&] { return live.stats().extensions >= 1; }));
  ASSERT_TRUE(live.waitForFullMerge(120.0));
  EXPECT_EQ(live.stats().trainings, 1u) << "no full training of the grown map";
  EXPECT_EQ(live.stats().scans_appended, n - first);
  EXPECT_FALSE(live.setGridMap(full)) << "the whole map, as the updates built it";
  EXPECT_FALSE(live.setGridMap(firstScans(full, middle))) << "an older whole map, late";

  // The updates may come in one extension or two: the batch merge of either is the same
  // model's, since extend() only adds rows.
  expectSamePlacements(live.latest()->placements,
                       extendedBatchMerge(firstScans(full, first), scansOf(full, first, n)), 1e-6);
  EXPECT_TRUE(sink.errorList().empty());
}

// Past kExtendShare the appended scans are trained in full, with the whole map built from the
// trained version and them; a whole map that then arrives equal to it is skipped.
TEST(LiveMergerAppendTest, ManyAppendedScansAreTrainedInFullWithTheirBase)
{
  Sink sink;
  LiveMerger live(LiveMergerOptions(), sink.snapshot(), sink.error());
  const GridWifiMap& full = office().grid_maps.front();
  const std::size_t half = full.scans.size() / 2;
  ASSERT_TRUE(live.setGridMap(firstScans(full, half)));
  ASSERT_TRUE(live.waitForFullMerge(60.0));
  ASSERT_TRUE(live.appendGridScans(full.name, scansOf(full, half, full.scans.size())));
  ASSERT_TRUE(live.waitForFullMerge(120.0));
  EXPECT_EQ(live.stats().trainings, 2u);
  EXPECT_EQ(live.stats().extensions, 0u);
  EXPECT_FALSE(live.setGridMap(full)) << "the trained version is the whole map";
  GridWifiMap moved = full;
  moved.scans.front().position.x() += 1.0;  // a SLAM correction: not a prefix, trained again
  EXPECT_TRUE(live.setGridMap(moved));
  ASSERT_TRUE(live.waitForFullMerge(120.0));
  EXPECT_EQ(live.stats().trainings, 3u);
  EXPECT_TRUE(sink.errorList().empty());
}

// Scans appended while their base version trains follow it: they wait for it and are then
// trained with it (an injected trainer trains every version in full).
TEST(LiveMergerAppendTest, ScansAppendedWhileTheirBaseTrainsFollowIt)
{
  std::mutex gate_mutex;
  std::condition_variable gate;
  bool started = false, released = false;
  std::size_t trained_scans = 0;
  LiveMergerOptions options;
  options.min_train_interval = 0.0;
  options.trainer = [&](const GridWifiMap& map, const EngineOptions& engine)
  {
    std::unique_lock<std::mutex> lock(gate_mutex);
    started = true;
    trained_scans = map.scans.size();
    gate.notify_all();
    gate.wait(lock, [&] { return released; });
    return GridModel::train(map, engine);
  };
  Sink sink;
  LiveMerger live(options, sink.snapshot(), sink.error());
  const GridWifiMap& full = office().grid_maps.front();
  const std::size_t half = full.scans.size() / 2;
  ASSERT_TRUE(live.setGridMap(firstScans(full, half)));
  {
    std::unique_lock<std::mutex> lock(gate_mutex);
    gate.wait(lock, [&] { return started; });
  }
  ASSERT_TRUE(live.appendGridScans(full.name, scansOf(full, half, full.scans.size())));
  {
    std::lock_guard<std::mutex> lock(gate_mutex);
    released = true;
  }
  gate.notify_all();
  ASSERT_TRUE(live.waitForFullMerge(120.0));
  EXPECT_EQ(live.stats().trainings, 2u);
  EXPECT_EQ(trained_scans, full.scans.size()) << "the second training had the whole map";
  EXPECT_EQ(live.stats().appends_lost, 0u);
  EXPECT_FALSE(live.setGridMap(full)) << "the trained version is the whole map";
  EXPECT_TRUE(sink.errorList().empty());
}
