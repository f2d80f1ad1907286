// TfWifiLog against a table of transforms standing in for the tf buffer: poses at the scans'
// own stamps, re-read while held, map -> odom jumps moving the earlier scans, scans beyond the
// buffer keeping what was read, scans waiting for their transforms.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "wifi_map_merge/wifi_logger/tf_wifi_log.h"

namespace
{
using namespace wifi_map_merge;
using wifi_logger::Lookup;
using wifi_logger::Pose2D;

/// Transforms known at given stamps (looked up exactly); a window [oldest, newest] says which
/// stamps the "buffer" still holds.
class TableSource : public wifi_logger::TransformSource
{
 public:
  std::map<double, Pose2D> odom, map_to_odom;
  double oldest = -1e9;

  Lookup odomToBase(double stamp) const override { return find(odom, stamp); }
  Lookup mapToOdom(double stamp) const override { return find(map_to_odom, stamp); }
  std::optional<std::pair<double, Pose2D>> latestMapToOdom() const override
  {
    if (map_to_odom.empty()) return std::nullopt;
    return *map_to_odom.rbegin();
  }
  std::optional<std::pair<double, Pose2D>> latestOdomToBase() const override
  {
    if (odom.empty()) return std::nullopt;
    return *odom.rbegin();
  }

 private:
  Lookup find(const std::map<double, Pose2D>& table, double stamp) const
  {
    Lookup result;
    const auto it = table.find(stamp);
    if (it != table.end() && stamp >= oldest)
    {
      result.state = Lookup::State::kFound;
      result.pose = it->second;
      return result;
    }
    const bool newer = table.empty() || stamp > table.rbegin()->first;
    result.state = newer ? Lookup::State::kNotYet : Lookup::State::kGone;
    result.why = "not in the table";
    return result;
  }
};

grid_mapper::WifiScanRecord scanAt(double stamp)
{
  return {stamp, {{"a4:2b:8c:01:02:03", "", 2412, -60.0}}};
}

/// A log of scans at 1..n s, the robot driving along x at 1 m/s in odom.
struct Fixture
{
  explicit Fixture(int n)
  {
    for (int i = 1; i <= n; ++i)
    {
      log.addScan(scanAt(i));
      source.odom[i] = Pose2D{double(i), 0.0, 0.0};
      source.map_to_odom[i] = Pose2D{};
    }
  }
  wifi_logger::TfWifiLog log;
  TableSource source;
};

TEST(TfWifiLog, PlacesEachScanAtMapToOdomTimesOdomAtItsStamp)
{
  Fixture f(3);
  f.source.map_to_odom[2] = Pose2D{0.0, 0.05, 0.0};  // drift tracking, no jump
  f.log.update(f.source);
  std::size_t jumps = 99;
  const auto snap = f.log.snapshot("a", f.source, false, &jumps);
  ASSERT_EQ(snap.map.scans.size(), 3u);
  EXPECT_EQ(jumps, 0u);
  EXPECT_NEAR(snap.map.scans[0].position.x(), 1.0, 1e-12);
  EXPECT_NEAR(snap.map.scans[1].position.y(), 0.05, 1e-12);
  EXPECT_NEAR(snap.map.scans[2].position.y(), 0.0, 1e-12);
  EXPECT_EQ(snap.map.name, "a");
  EXPECT_EQ(snap.cluster_of.size(), 3u);
}

TEST(TfWifiLog, AJumpOfMapToOdomMovesEveryEarlierScan)
{
  Fixture f(4);
  const Pose2D jump{1.0, -0.5, 0.3};
  f.log.update(f.source);
  const auto before = f.log.snapshot("a", f.source, false);
  // The SLAM corrects its map after scan 2: from scan 3 on map -> odom is the jump.
  f.source.map_to_odom[3] = jump;
  f.source.map_to_odom[4] = jump;
  f.log.update(f.source);
  std::size_t jumps = 0;
  const auto after = f.log.snapshot("a", f.source, false, &jumps);
  EXPECT_EQ(jumps, 1u);
  ASSERT_EQ(after.map.scans.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i)
  {
    const Eigen::Vector2d expected = jump.apply(Eigen::Vector2d(i + 1.0, 0.0));
    EXPECT_NEAR((after.map.scans[i].position - expected).norm(), 0.0, 1e-9) << "scan " << i;
  }
  EXPECT_NEAR(before.map.scans[0].position.x(), 1.0, 1e-12);
}

TEST(TfWifiLog, AJumpAfterTheLastScanMovesThemAll)
{
  Fixture f(2);
  f.source.map_to_odom[5] = Pose2D{0.0, 2.0, 0.0};  // correction published after the scans
  f.log.update(f.source);
  const auto snap = f.log.snapshot("a", f.source, false);
  ASSERT_EQ(snap.map.scans.size(), 2u);
  EXPECT_NEAR(snap.map.scans[0].position.y(), 2.0, 1e-12);
  EXPECT_NEAR(snap.map.scans[1].position.y(), 2.0, 1e-12);
}

TEST(TfWifiLog, BeyondTheBufferAScanKeepsWhatWasReadAndStillFollowsJumps)
{
  Fixture f(3);
  f.source.map_to_odom[1] = Pose2D{0.0, 0.04, 0.0};
  f.log.update(f.source);
  f.source.oldest = 2.5;                       // the buffer dropped scans 1 and 2
  f.source.odom[1] = Pose2D{50.0, 50.0, 0.0};  // would be wrong if read again
  f.log.update(f.source);
  auto snap = f.log.snapshot("a", f.source, false);
  ASSERT_EQ(snap.map.scans.size(), 3u);
  EXPECT_NEAR(snap.map.scans[0].position.x(), 1.0, 1e-12);
  EXPECT_NEAR(snap.map.scans[0].position.y(), 0.04, 1e-12);
  f.source.map_to_odom[4] = Pose2D{0.0, 1.0, 0.0};  // a jump after the buffer forgot them
  snap = f.log.snapshot("a", f.source, false);
  EXPECT_NEAR(snap.map.scans[0].position.y(), 1.04, 1e-12);
  EXPECT_NEAR(snap.map.scans[2].position.y(), 1.0, 1e-12);
}

TEST(TfWifiLog, ScansWaitForTheirTransformsUntilTheFinalSave)
{
  Fixture f(2);
  f.log.addScan(scanAt(2.2));  // 0.2 s after the newest odometry: within max_extrapolation
  f.log.addScan(scanAt(3.0));  // no odometry at 3 s yet, nor map -> odom
  f.log.update(f.source);
  auto snap = f.log.snapshot("a", f.source, false);
  EXPECT_EQ(snap.map.scans.size(), 2u);
  EXPECT_EQ(snap.pending, 2u);
  snap = f.log.snapshot("a", f.source, true);
  ASSERT_EQ(snap.map.scans.size(), 3u);
  EXPECT_NEAR(snap.map.scans[2].position.x(), 2.0, 1e-12);  // the newest odometry
  ASSERT_EQ(snap.unplaced.size(), 1u);
  EXPECT_NE(snap.unplaced[0].find("no odom -> base"), std::string::npos) << snap.unplaced[0];
  f.source.odom[2.2] = Pose2D{2.2, 0.0, 0.0};  // tf now holds both stamps
  f.source.odom[3.0] = Pose2D{3.0, 0.0, 0.0};
  f.log.update(f.source);
  snap = f.log.snapshot("a", f.source, true);  // map -> odom not at 3 s: the newest one
  ASSERT_EQ(snap.map.scans.size(), 4u);
  EXPECT_NEAR(snap.map.scans[2].position.x(), 2.2, 1e-12);  // read again: no longer the newest
  EXPECT_NEAR(snap.map.scans[3].position.x(), 3.0, 1e-12);
}

TEST(TfWifiLog, WithoutAnyMapToOdomNothingIsPlaced)
{
  wifi_logger::TfWifiLog log;
  TableSource source;
  source.odom[1.0] = Pose2D{};
  log.addScan(scanAt(1.0));
  log.update(source);
  EXPECT_EQ(log.snapshot("a", source, false).pending, 1u);
  const auto final_snap = log.snapshot("a", source, true);
  ASSERT_EQ(final_snap.unplaced.size(), 1u);
  EXPECT_NE(final_snap.unplaced[0].find("no map -> odom"), std::string::npos);
}

TEST(TfWifiLog, RefusesStampsThatDoNotIncreaseAndBadParameters)
{
  wifi_logger::TfWifiLog log;
  log.addScan(scanAt(2.0));
  EXPECT_THROW(log.addScan(scanAt(2.0)), std::invalid_argument);
  wifi_logger::TfWifiLogOptions params;
  params.jump_distance = 0.0;
  try
  {
    wifi_logger::TfWifiLog bad(params);
    FAIL() << "jump_distance 0 accepted";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("jump_distance"), std::string::npos);
  }
}

}  // namespace
