// core/progress.h: a stage's reports (start, monotone, one end) from one thread or many, and
// the engine's stages as a merge reports them, without changing what it computes.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "synthetic_radio.h"
#include "wifi_map_merge/core/merger.h"
#include "wifi_map_merge/core/one_class.h"
#include "wifi_map_merge/core/parallel.h"
#include "wifi_map_merge/core/progress.h"

using namespace wifi_map_merge;
using test::segment;

namespace
{
struct Report
{
  std::string stage;
  std::size_t done, total;
};

/// Every report, in order; the sink itself checks that no two calls overlap.
struct CountingSink
{
  std::vector<Report> reports;
  std::mutex mutex;
  bool overlapped = false;
  ProgressSink sink()
  {
    return [this](const std::string& stage, std::size_t done, std::size_t total)
    {
      std::unique_lock<std::mutex> lock(mutex, std::try_to_lock);
      if (!lock.owns_lock())
      {
        overlapped = true;
        lock.lock();
      }
      reports.push_back({stage, done, total});
    };
  }
};

/// Each stage in `reports` starts with 0, rises, ends once with done == total, and does not
/// interleave with another; returns the stages in order.
std::vector<std::string> checkedStages(const std::vector<Report>& reports)
{
  std::vector<std::string> stages;
  bool open = false;
  std::size_t last = 0;
  for (const Report& r : reports)
  {
    if (!open)
    {
      EXPECT_EQ(r.done, 0u) << r.stage << " starts at 0";
      EXPECT_GE(r.total, 1u) << r.stage;
      stages.push_back(r.stage);
      open = true;
    }
    else
    {
      EXPECT_EQ(r.stage, stages.back()) << "stages interleave";
      EXPECT_GT(r.done, last) << r.stage << " rises";
    }
    EXPECT_LE(r.done, r.total) << r.stage;
    last = r.done;
    open = r.done < r.total;
  }
  EXPECT_FALSE(open) << "the last stage never ended";
  return stages;
}

EngineOptions fastOptions()
{
  EngineOptions options;
  options.forest.trees = 40;
  return options;
}
}  // namespace

TEST(ProgressStage, ManyThreadsReportAFewRisingCountsAndOneEnd)
{
  CountingSink counting;
  const ProgressSink sink = counting.sink();
  ProgressStage stage(&sink, "work", 10000);
  parallelFor(10000, [&](std::size_t) { stage.advance(); });
  stage.finish();
  stage.finish();  // a second end says nothing
  EXPECT_FALSE(counting.overlapped);
  EXPECT_EQ(checkedStages(counting.reports), std::vector<std::string>{"work"});
  EXPECT_LE(counting.reports.size(), ProgressStage::kReportsPerStage + 1);
  EXPECT_GE(counting.reports.size(), 10u) << "progress between the start and the end";
  EXPECT_EQ(counting.reports.back().done, 10000u);
}

TEST(ProgressStage, NothingToCountIsOneItemAndNoSinkIsNoCall)
{
  CountingSink counting;
  const ProgressSink sink = counting.sink();
  ProgressStage empty(&sink, "nothing", 0);
  empty.finish();
  ASSERT_EQ(counting.reports.size(), 2u);
  EXPECT_EQ(counting.reports[0].total, 1u);
  EXPECT_EQ(counting.reports[1].done, 1u);
  const ProgressSink none;
  ProgressStage silent(&none, "silent", 5);
  silent.advance(5);
  silent.finish();
  ProgressStage null(nullptr, "null", 5);
  null.advance();
  null.finish();
  EXPECT_EQ(counting.reports.size(), 2u);
}

TEST(ProgressStage, AMergeReportsEveryStageAndPlacesAsWithout)
{
  test::SyntheticRadio radio(-5, 75, -5, 8, 5.0, 7);
  const GridWifiMap a = radio.gridMap("a", 0, 20, 0, 3);
  const GridWifiMap b = radio.gridMap("b", 50, 70, 0, 3);
  auto points = segment({2, 1.5}, {18, 1.5}, 40);
  const auto in_b = segment({52, 1.5}, {68, 1.5}, 40);
  points.insert(points.end(), in_b.begin(), in_b.end());
  const AppearanceMap cam = radio.chain("cam", points, 3.0);
  auto merged = [&](CountingSink* counting)
  {
    Merger merger(fastOptions());
    if (counting) merger.setProgress(counting->sink());
    merger.setGridMap(a);
    merger.setGridMap(b);
    merger.addAppearanceMap(cam);
    merger.merge();
    return merger.placements();
  };
  CountingSink counting;
  const auto with = merged(&counting);
  const auto without = merged(nullptr);
  EXPECT_FALSE(counting.overlapped);
  const std::vector<std::string> expected = {
      "train a: index", "train a: clusters", "train a: forest", "train a: calibration",
      "train b: index", "train b: clusters", "train b: forest", "train b: calibration",
      "evaluate cam",   "overlap cam",       "place cam"};
  EXPECT_EQ(checkedStages(counting.reports), expected);
  std::map<std::string, std::size_t> totals;
  for (const Report& r : counting.reports) totals[r.stage] = r.total;
  EXPECT_EQ(totals["train a: forest"], 40u) << "one item a tree";
  EXPECT_EQ(totals["evaluate cam"], 80u) << "one item a vertex";
  EXPECT_EQ(totals["place cam"], 2u) << "one item a grid map";

  ASSERT_EQ(with.size(), without.size());
  for (std::size_t i = 0; i < with.size(); ++i)
  {
    EXPECT_EQ(with[i].id, without[i].id);
    EXPECT_EQ(with[i].grid_map, without[i].grid_map) << "vertex " << with[i].id;
    EXPECT_EQ(with[i].position.x(), without[i].position.x()) << "vertex " << with[i].id;
    EXPECT_EQ(with[i].position.y(), without[i].position.y()) << "vertex " << with[i].id;
    EXPECT_EQ(with[i].position_sigma, without[i].position_sigma) << "vertex " << with[i].id;
    EXPECT_EQ(with[i].overlap_confidence, without[i].overlap_confidence);
  }
}

TEST(ProgressStage, TuningReportsOneItemACandidate)
{
  test::SyntheticRadio radio(-5, 45, -5, 8, 5.0, 3);
  const GridWifiMap map = radio.gridMap("a", 0, 40, 0, 3);
  const OneClassSplit split = spatialSplit(map.scans, FeatureOptions(), 1);
  auto classifier = makeOneClassClassifier("gaussian");
  const std::size_t candidates = classifier->parameterGrid(split.train_positives).size();
  CountingSink counting;
  const ProgressSink sink = counting.sink();
  tuneOneClass(*classifier, split, &sink);
  EXPECT_EQ(checkedStages(counting.reports), std::vector<std::string>{"tune gaussian"});
  EXPECT_EQ(counting.reports.back().total, candidates + 1) << "and the final training";
}

// Items that throw do not stop the others, and the lowest item's exception is the one rethrown.
TEST(ParallelFor, TheLowestThrowingItemsExceptionIsRethrownAfterAllRan)
{
  std::atomic<int> ran{0};
  try
  {
    parallelFor(100,
                [&](std::size_t i)
                {
                  ++ran;
                  if (i == 37 || i == 90) throw std::runtime_error("item " + std::to_string(i));
                });
    FAIL() << "nothing rethrown";
  }
  catch (const std::runtime_error& error)
  {
    EXPECT_STREQ(error.what(), "item 37");
  }
  EXPECT_EQ(ran, 100);
}
