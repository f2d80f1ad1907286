// FleetAlignment: which grid maps are aligned with the merged frame, and where.
#include <gtest/gtest.h>

#include <cmath>

#include "wifi_map_merge/merger/fleet_alignment.h"

using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;

namespace
{
MapTransform aligned(const std::string& map, const std::string& parent, const Pose2D& pose,
                     double confidence)
{
  MapTransform t;
  t.map = map;
  t.parent = parent;
  t.pose = pose;
  t.confidence = confidence;
  return t;
}

MapTransform unaligned(const std::string& map)
{
  MapTransform t;
  t.map = map;
  return t;
}

void expectPose(const std::optional<Pose2D>& pose, const Pose2D& expected)
{
  ASSERT_TRUE(pose.has_value());
  EXPECT_NEAR(pose->x, expected.x, 1e-9);
  EXPECT_NEAR(pose->y, expected.y, 1e-9);
  EXPECT_NEAR(pose->yaw, expected.yaw, 1e-9);
}
}  // namespace

TEST(FleetAlignmentTest, TheFirstMapIsTheRootAndTheOthersWaitForAnEstimate)
{
  FleetAlignment fleet;
  fleet.addMap("b");
  fleet.addMap("a");
  EXPECT_EQ(fleet.root(), "b");  // first received, not first in name order: it stays the root
  expectPose(fleet.pose("b"), Pose2D{});
  EXPECT_FALSE(fleet.pose("a").has_value());
  EXPECT_EQ(fleet.alignedPoses().size(), 1u);
  EXPECT_NE(fleet.describe("a").find("not aligned"), std::string::npos) << fleet.describe("a");
}

TEST(FleetAlignmentTest, APairWithoutCommonGroundNeverGetsAPose)
{
  FleetAlignment fleet;
  fleet.addMap("a");
  fleet.addMap("b");
  EXPECT_FALSE(fleet.offerEstimates({unaligned("b")}, {{"a", Pose2D{}}}, "a"));
  EXPECT_FALSE(fleet.pose("b").has_value());
  EXPECT_EQ(fleet.alignedPoses().count("b"), 0u);
  EXPECT_NE(fleet.describe("b").find("no WiFi common ground"), std::string::npos)
      << fleet.describe("b");
  // Its transforms.csv row has no parent.
  const std::vector<MapTransform> rows = fleet.transforms();
  ASSERT_EQ(rows.size(), 1u);  // not the root
  EXPECT_EQ(rows[0].map, "b");
  EXPECT_FALSE(rows[0].aligned());
}

TEST(FleetAlignmentTest, EstimatesChainFromAGivenRootAndOnlyImprove)
{
  FleetAlignment fleet;
  fleet.setGiven("a", Pose2D{10.0, 0.0, M_PI / 2}, "~grid_poses");
  fleet.addMap("a");
  fleet.addMap("b");
  EXPECT_EQ(fleet.root(), "a");
  const Pose2D b_in_a{1.0, 0.0, 0.0};
  EXPECT_TRUE(fleet.offerEstimates({aligned("b", "a", b_in_a, 0.6)},
                                   {{"a", Pose2D{}}, {"b", b_in_a}}, "a"));
  expectPose(fleet.pose("b"), Pose2D{10.0, 1.0, M_PI / 2});  // a's quarter turn applies
  // A less confident estimate does not move it; a more confident one does.
  EXPECT_FALSE(fleet.offerEstimates({aligned("b", "a", {2.0, 0.0, 0.0}, 0.5)},
                                    {{"b", Pose2D{2.0, 0.0, 0.0}}}, "a"));
  expectPose(fleet.pose("b"), Pose2D{10.0, 1.0, M_PI / 2});
  EXPECT_TRUE(fleet.offerEstimates({aligned("b", "a", {3.0, 0.0, 0.0}, 0.9)},
                                   {{"b", Pose2D{3.0, 0.0, 0.0}}}, "a"));
  expectPose(fleet.pose("b"), Pose2D{10.0, 3.0, M_PI / 2});
  // Nor does a later "no common ground" take an estimate away.
  EXPECT_FALSE(fleet.offerEstimates({unaligned("b")}, {}, "a"));
  EXPECT_TRUE(fleet.pose("b").has_value());
  EXPECT_NE(fleet.describe("b").find("estimated from WiFi"), std::string::npos);
}

TEST(FleetAlignmentTest, GivenPosesWinAndEstimatesAgainstAnOldRootAreIgnored)
{
  FleetAlignment fleet;
  fleet.setGiven("b", Pose2D{5.0, 5.0, 0.0}, "b/map_merge/init_pose_*");
  fleet.addMap("a");
  fleet.addMap("b");
  EXPECT_EQ(fleet.root(), "b");
  EXPECT_FALSE(fleet.offerEstimates({aligned("b", "a", {1.0, 0.0, 0.0}, 0.9)},
                                    {{"b", Pose2D{1.0, 0.0, 0.0}}}, "a"));
  EXPECT_FALSE(fleet.pose("a").has_value());
  expectPose(fleet.pose("b"), Pose2D{5.0, 5.0, 0.0});
  EXPECT_EQ(fleet.describe("b"), "aligned: given by b/map_merge/init_pose_*");
  fleet.setGiven("a", Pose2D{5.0, 6.0, M_PI / 2}, "~grid_poses");
  const std::vector<MapTransform> rows = fleet.transforms();
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(fleet.root(), "b");  // the root stays: the estimates are in its frame
  EXPECT_EQ(rows[0].map, "a");
  EXPECT_EQ(rows[0].parent, "b");
  EXPECT_NEAR(rows[0].pose.x, 0.0, 1e-9);  // a at (5, 6) seen from b at (5, 5)
  EXPECT_NEAR(rows[0].pose.y, 1.0, 1e-9);
  EXPECT_NEAR(rows[0].pose.yaw, M_PI / 2, 1e-9);
}

TEST(FleetAlignmentTest, ARootParameterIsKeptBeforeItsMapArrives)
{
  FleetAlignment fleet("c");
  fleet.addMap("a");
  EXPECT_EQ(fleet.root(), "c");
  EXPECT_FALSE(fleet.pose("a").has_value());
}
