// WifiLog: each WiFi scan at the SLAM pose of its own stamp, interpolated (not the nearest),
// following keyframe corrections, and the scans that cannot be placed.
#include <gtest/gtest.h>
#include <filesystem>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/grid_mapper/wifi_log.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
namespace
{
WifiScanRecord scanAt(double stamp, double rssi = -60.0)
{
  return {stamp, {{"a4:2b:8c:01:02:03", "lab", 2412, rssi}}};
}

/// Keyframe 0 at the origin; poses along x at 1 m/s from t = 10.
WifiLog straightLog(int poses)
{
  WifiLog log;
  log.setKeyframePose(0, {0, 0, 0});
  for (int i = 0; i < poses; ++i) log.addTrajectoryPose(10.0 + i, 0, {double(i), 0.0, 0.0});
  return log;
}

TEST(PoseInterpolation, UsesTheScanStampBetweenTwoPosesNotTheNearest)
{
  const WifiLog log = straightLog(3);
  const ScanPlacement placement = log.poseAt(10.25);
  ASSERT_EQ(placement.state, ScanPlacement::State::kPlaced);
  EXPECT_NEAR(placement.pose.x, 0.25, 1e-12);  // the nearest pose would give 0
  EXPECT_NEAR(log.poseAt(11.9).pose.x, 1.9, 1e-12);
}

TEST(PoseInterpolation, YawTakesTheShortWayAcrossPi)
{
  WifiLog log;
  log.setKeyframePose(0, {0, 0, 0});
  log.addTrajectoryPose(0.0, 0, {0, 0, M_PI - 0.1});
  log.addTrajectoryPose(1.0, 0, {0, 0, -M_PI + 0.1});
  const double yaw = log.poseAt(0.5).pose.yaw;
  EXPECT_NEAR(std::abs(yaw), M_PI, 1e-9);
}

TEST(PoseInterpolation, PositionsFollowAKeyframeCorrection)
{
  WifiLog log;
  log.setKeyframePose(0, {0, 0, 0});
  log.addTrajectoryPose(0.0, 0, {0, 0, 0});
  log.setKeyframePose(1, {2, 0, 0});
  log.addTrajectoryPose(1.0, 1, {2, 0, 0});
  log.addTrajectoryPose(2.0, 1, {3, 0, 0});
  log.addScan(scanAt(1.5));
  EXPECT_NEAR(log.snapshot("a").map.scans.at(0).position.x(), 2.5, 1e-12);
  // The SLAM moves keyframe 1 to (2, 1) turned by 90 degrees: the scan 0.5 m ahead of it
  // moves with it, to (2, 1.5).
  log.setKeyframePose(1, {2, 1, M_PI / 2});
  const auto moved = log.snapshot("a").map.scans.at(0).position;
  EXPECT_NEAR(moved.x(), 2.0, 1e-12);
  EXPECT_NEAR(moved.y(), 1.5, 1e-12);
}

TEST(PoseInterpolation, ScanAfterTheLastPoseWaitsThenIsPlaced)
{
  WifiLog log = straightLog(2);
  log.addScan(scanAt(11.1));
  EXPECT_EQ(log.snapshot("a").pending, 1u);
  EXPECT_TRUE(log.snapshot("a").map.scans.empty());
  // At the end of a run it takes the last pose when within max_extrapolation (0.25 s).
  EXPECT_EQ(log.snapshot("a", true).map.scans.size(), 1u);
  log.addTrajectoryPose(12.0, 0, {2, 0, 0});
  const auto snap = log.snapshot("a");
  ASSERT_EQ(snap.map.scans.size(), 1u);
  EXPECT_NEAR(snap.map.scans[0].position.x(), 1.1, 1e-12);
}

TEST(PoseInterpolation, ScansThatCannotBePlacedAreLeftOutWithAReason)
{
  WifiLogOptions params;
  params.max_interpolation_gap = 1.5;
  WifiLog log(params);
  log.setKeyframePose(0, {0, 0, 0});
  log.addTrajectoryPose(10.0, 0, {0, 0, 0});
  log.addTrajectoryPose(11.0, 0, {1, 0, 0});
  log.addTrajectoryPose(15.0, 0, {5, 0, 0});  // a 4 s gap: motion in it unknown
  log.addScan(scanAt(9.0));                   // 1 s before the first pose
  log.addScan(scanAt(10.5));
  log.addScan(scanAt(13.0));
  log.addScan(scanAt(16.0));  // 1 s after the last pose
  const auto snap = log.snapshot("a", true);
  ASSERT_EQ(snap.map.scans.size(), 1u);
  EXPECT_DOUBLE_EQ(snap.map.scans[0].stamp, 10.5);
  ASSERT_EQ(snap.unplaced.size(), 3u);
  EXPECT_NE(snap.unplaced[0].find("before the first SLAM pose"), std::string::npos);
  EXPECT_NE(snap.unplaced[1].find("gap"), std::string::npos);
  EXPECT_NE(snap.unplaced[2].find("after the last SLAM pose"), std::string::npos);
}

TEST(PoseInterpolation, RefusesOutOfOrderInput)
{
  WifiLog log = straightLog(2);
  EXPECT_THROW(log.addTrajectoryPose(10.5, 0, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(log.addTrajectoryPose(20.0, 3, {0, 0, 0}), std::invalid_argument);
  log.addScan(scanAt(10.5));
  EXPECT_THROW(log.addScan(scanAt(10.5)), std::invalid_argument);
  EXPECT_THROW(WifiLog(WifiLogOptions{0.0, 0.25, {}}), std::invalid_argument);
}

TEST(PoseInterpolation, ClustersAndWritesTheContractCsv)
{
  WifiLog log = straightLog(21);  // 0..20 m along x
  for (int i = 0; i < 20; ++i) log.addScan(scanAt(10.0 + i + 0.5, -50.0 - i));
  const auto snap = log.snapshot("lab");
  ASSERT_EQ(snap.map.scans.size(), 20u);
  ASSERT_GE(snap.clusters.size(), 2u);  // 19.5 m of scans, d_max = 1 m: split
  for (std::size_t i = 0; i < snap.cluster_of.size(); ++i)
  {
    const auto& members = snap.clusters.at(snap.cluster_of[i]).members;
    EXPECT_NE(std::find(members.begin(), members.end(), i), members.end());
  }
  const auto path = std::filesystem::temp_directory_path() / "wmm_grid_mapper_test_wifi.csv";
  log.writeCsv(path.string(), "lab");
  const GridWifiMap read = readGridWifiCsv(path.string(), "lab");
  ASSERT_EQ(read.scans.size(), 20u);
  EXPECT_NEAR(read.scans[3].position.x(), 3.5, 0.01);
  EXPECT_EQ(read.scans[3].readings.at(0).bssid, "a4:2b:8c:01:02:03");
  EXPECT_DOUBLE_EQ(read.scans[3].readings.at(0).rssi, -53.0);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace grid_mapper
}  // namespace wifi_map_merge
