// Keyframe choice: motion, turn, interval, no odometry.
#include <gtest/gtest.h>

#include <cmath>

#include "wifi_map_merge/appearance/keyframe_selector.h"

namespace app = wifi_map_merge::appearance;

TEST(KeyframeSelector, TakesTheFirstImageThenOnMotionOrTurn)
{
  app::KeyframeSelector selector({0.5, 0.35, 0.0});
  EXPECT_TRUE(selector.offer(0.0, app::Pose2D{0, 0, 0}));
  EXPECT_FALSE(selector.offer(1.0, app::Pose2D{0.2, 0.1, 0.1}));
  EXPECT_TRUE(selector.offer(2.0, app::Pose2D{0.5, 0.0, 0.0}));
  EXPECT_FALSE(selector.offer(3.0, app::Pose2D{0.6, 0.0, 0.2}));
  EXPECT_TRUE(selector.offer(4.0, app::Pose2D{0.6, 0.0, 0.4}));
}

TEST(KeyframeSelector, TurnsAcrossPiAreShort)
{
  app::KeyframeSelector selector({0.5, 0.35, 0.0});
  EXPECT_TRUE(selector.offer(0.0, app::Pose2D{0, 0, 3.1}));
  EXPECT_FALSE(selector.offer(1.0, app::Pose2D{0, 0, -3.1}));  // 0.08 rad, not 6.2
  EXPECT_NEAR(app::angleDifference(-3.1, 3.1), 2 * M_PI - 6.2, 1e-9);
}

TEST(KeyframeSelector, IntervalAppliesWithAndWithoutOdometry)
{
  app::KeyframeSelector selector({0.5, 0.35, 2.0});
  EXPECT_TRUE(selector.offer(0.0, std::nullopt));
  EXPECT_FALSE(selector.offer(1.0, std::nullopt));
  EXPECT_TRUE(selector.offer(2.0, std::nullopt));
  EXPECT_TRUE(selector.offer(2.5, app::Pose2D{0, 0, 0}));  // first pose: motion starts here
  EXPECT_FALSE(selector.offer(3.5, app::Pose2D{0.1, 0, 0}));
  EXPECT_TRUE(selector.offer(4.5, app::Pose2D{0.1, 0, 0}));  // standing still, interval reached
}

TEST(KeyframeSelector, WithoutOdometryOrIntervalEveryNewerImageIsTaken)
{
  app::KeyframeSelector selector({0.5, 0.35, 0.0});
  EXPECT_TRUE(selector.offer(0.0, std::nullopt));
  EXPECT_TRUE(selector.offer(0.1, std::nullopt));
  EXPECT_FALSE(selector.offer(0.05, std::nullopt));  // time going backwards
  EXPECT_FALSE(selector.offer(0.1, std::nullopt));
}

TEST(KeyframeSelector, ParametersOutOfRangeNameTheParameter)
{
  try
  {
    app::validate(app::KeyframeOptions{0.5, 0.3, -1.0}, "~keyframe_");
    FAIL() << "negative interval accepted";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("~keyframe_interval"), std::string::npos);
  }
}
