// GridPoseEstimator: the WiFi alignment of the live merger on its own thread, on the engine's
// synthetic radio (true frames known), fed into FleetAlignment as the merger does.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>

#include "../core/synthetic_radio.h"
#include "wifi_map_merge/merger/fleet_alignment.h"
#include "wifi_map_merge/merger/grid_pose_estimator.h"

using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;

namespace
{
GridWifiMap inFrame(GridWifiMap map, const Pose2D& pose)
{
  const Pose2D to_map = inverse(pose);
  for (GridScan& scan : map.scans) scan.position = to_map.apply(scan.position);
  return map;
}

/// Grid map a on [0, 26] m, and b in its own frame, first only its part on [60, 90] m (no
/// common ground with a), then the part on [14, 26] m that overlaps a's.
struct GrowingMaps
{
  test::SyntheticRadio radio{0.0, 90.0, 0.0, 16.0, 8.0, 7};
  Pose2D truth{12.0, -5.0, 2.1};
  GridWifiMap a = radio.gridMap("a", 0.0, 26.0, 0.0, 16.0);
  GridWifiMap b_far = inFrame(radio.gridMap("b", 60.0, 90.0, 0.0, 16.0), truth);
  GridWifiMap b_near = inFrame(radio.gridMap("b", 14.0, 26.0, 0.0, 16.0), truth);
};

/// Collects the estimates; waits (without a time limit of its own: the run count decides)
/// until `runs` have arrived.
class Collector
{
 public:
  void add(const GridEstimate& e)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    estimates_.push_back(e);
    changed_.notify_all();
  }
  GridEstimate waitFor(std::size_t runs)
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return estimates_.size() >= runs; });
    return estimates_.back();
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<GridEstimate> estimates_;
};
}  // namespace

TEST(GridPoseEstimatorTest, AnOverlappingMapIsPlacedAndADisjointOneIsNot)
{
  test::SyntheticRadio radio(0.0, 90.0, 0.0, 16.0, 8.0, 7);
  const Pose2D truth{12.0, -5.0, 2.1};
  const GridWifiMap a = radio.gridMap("a", 0.0, 26.0, 0.0, 16.0);
  const GridWifiMap b = inFrame(radio.gridMap("b", 14.0, 40.0, 0.0, 16.0), truth);
  const GridWifiMap far = inFrame(radio.gridMap("far", 70.0, 90.0, 0.0, 16.0), {3.0, 4.0, 1.0});
  Collector collector;
  FleetAlignment fleet;
  fleet.addMap("a");
  fleet.addMap("b");
  fleet.addMap("far");
  {
    GridPoseEstimator estimator(GridAlignmentOptions(), nullptr,
                                [&](const GridEstimate& e) { collector.add(e); });
    // One map alone is nothing to align: no run reports until a second one arrives.
    estimator.setWifiMap(a, "a");
    estimator.setWifiMap(b, "a");
    estimator.setWifiMap(far, "a");
    // Inputs handed over while a run works make one more run, which sees all three maps.
    std::size_t reports = 1;
    GridEstimate last = collector.waitFor(reports);
    while (last.transforms.size() < 2) last = collector.waitFor(++reports);
    ASSERT_TRUE(last.error.empty()) << last.error;
    EXPECT_EQ(last.root, "a");
    EXPECT_TRUE(fleet.offerEstimates(last.transforms, last.in_root, last.root, last.reasons));
  }
  const std::optional<Pose2D> b_pose = fleet.pose("b");
  ASSERT_TRUE(b_pose.has_value()) << fleet.describe("b");
  EXPECT_NEAR(b_pose->x, truth.x, 1.0);
  EXPECT_NEAR(b_pose->y, truth.y, 1.0);
  EXPECT_NEAR(wrapAngle(b_pose->yaw - truth.yaw), 0.0, 0.05);
  EXPECT_FALSE(fleet.pose("far").has_value());
  EXPECT_NE(fleet.describe("far").find("no common ground"), std::string::npos)
      << fleet.describe("far");
}

// Scans appended to a held map (wifi_map_updates) make the next run: b, first only the part
// far from a, is placed once the scans that overlap a's are appended. Appending to a map never
// set does nothing.
TEST(GridPoseEstimatorTest, AppendedScansJoinTheNextRun)
{
  const GrowingMaps maps;
  const Pose2D& truth = maps.truth;
  const GridWifiMap &a = maps.a, &b_far = maps.b_far, &b_near = maps.b_near;
  Collector collector;
  GridPoseEstimator estimator(GridAlignmentOptions(), nullptr,
                              [&](const GridEstimate& e) { collector.add(e); });
  estimator.appendWifiScans("b", b_near.scans, "a");  // no whole map of b yet: ignored
  estimator.setWifiMap(a, "a");
  estimator.setWifiMap(b_far, "a");
  GridEstimate last = collector.waitFor(1);
  const auto placed = [](const GridEstimate& e)
  { return e.in_root.count("b") > 0 && e.error.empty(); };
  EXPECT_FALSE(placed(last)) << "b's far part shares no ground with a";
  estimator.appendWifiScans("b", b_near.scans, "a");
  last = collector.waitFor(2);  // the run the appended scans made
  ASSERT_TRUE(placed(last)) << last.error;
  const Pose2D& b_pose = last.in_root.at("b");
  EXPECT_NEAR(b_pose.x, truth.x, 1.0);
  EXPECT_NEAR(b_pose.y, truth.y, 1.0);
}

// A map of more than max_scans scans is held as every k-th of them (alignmentSample), and
// appended scans keep its sample within max_scans: b, its far part sampled, is still placed
// once the scans that overlap a's are appended, and a on a sample of half its scans.
TEST(GridPoseEstimatorTest, ALargeMapIsHeldAsABoundedSampleThatIsStillPlaced)
{
  const GrowingMaps maps;
  const Pose2D& truth = maps.truth;
  const GridWifiMap &a = maps.a, &b_far = maps.b_far, &b_near = maps.b_near;
  GridAlignmentOptions options;
  options.max_scans = (a.scans.size() + 1) / 2;
  ASSERT_GT(b_far.scans.size(), options.max_scans);
  Collector collector;
  GridPoseEstimator estimator(options, nullptr, [&](const GridEstimate& e) { collector.add(e); });
  const GridPoseEstimator::WifiMapSample sample = estimator.sample(a);
  EXPECT_EQ(sample.stride, 2u);
  EXPECT_EQ(sample.scans, a.scans.size());
  ASSERT_EQ(sample.map.size(), options.max_scans);
  EXPECT_EQ(sample.map.unpack().scans[1].stamp, a.scans[2].stamp);
  estimator.setWifiMap(sample, "a");
  estimator.setWifiMap(b_far, "a");
  EXPECT_LE(estimator.heldScans("b"), options.max_scans);
  GridEstimate last = collector.waitFor(1);
  EXPECT_EQ(last.in_root.count("b"), 0u) << "b's far part shares no ground with a";
  estimator.appendWifiScans("b", b_near.scans, "a");
  EXPECT_LE(estimator.heldScans("b"), options.max_scans);
  EXPECT_GT(estimator.heldScans("b"), options.max_scans / 2);
  last = collector.waitFor(2);
  ASSERT_TRUE(last.error.empty()) << last.error;
  ASSERT_EQ(last.in_root.count("b"), 1u);
  EXPECT_NEAR(last.in_root.at("b").x, truth.x, 1.0);
  EXPECT_NEAR(last.in_root.at("b").y, truth.y, 1.0);
}
