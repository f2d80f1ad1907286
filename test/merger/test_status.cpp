// The merger's ~status diagnostics from plain counters (replayed, held,
// authentication-rejected and ROS input error counts were missing).
#include <gtest/gtest.h>

#include <map>

#include "wifi_map_merge/merger/merger_status.h"

using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;

namespace
{
std::map<std::string, std::string> values(const diagnostic_msgs::DiagnosticStatus& status)
{
  std::map<std::string, std::string> out;
  for (const auto& kv : status.values) out[kv.key] = kv.value;
  return out;
}
}  // namespace

TEST(MergerStatusTest, ShowsReplayedHeldAndRejectedCountsApart)
{
  MergerStatusInputs in;
  in.robot_id = "merger";
  in.engine.vertices = 250;
  in.lcm.delivered = 250;
  in.lcm.replayed = 17;
  in.lcm.held = 40;
  in.lcm.held_dropped = 9;
  in.lcm.rejected_auth = 3;
  in.lcm.rejected_malformed = 5;
  in.lcm.rejected_limits = 7;
  in.streams.resize(2);
  in.streams[0].held = 4;
  in.streams[1].held = 6;
  in.latencies = {0.003, 0.001, 0.002};
  const diagnostic_msgs::DiagnosticStatus status = mergerStatus(in);
  const auto v = values(status);
  EXPECT_EQ(v.at("lcm replayed"), "17");
  EXPECT_EQ(v.at("lcm held now"), "10");
  EXPECT_EQ(v.at("lcm held total"), "40");
  EXPECT_EQ(v.at("lcm held dropped"), "9");
  EXPECT_EQ(v.at("lcm rejected auth"), "3");
  EXPECT_EQ(v.at("lcm rejected malformed"), "5");
  EXPECT_EQ(v.at("lcm rejected limits"), "7");
  EXPECT_EQ(v.at("lcm rejected"), "15");
  EXPECT_EQ(v.at("lcm streams"), "2");
  EXPECT_EQ(v.at("ros input errors"), "0");
  EXPECT_EQ(v.at("latency samples"), "3");
  EXPECT_EQ(std::stod(v.at("latency p50 ms")), 2.0);
  EXPECT_EQ(std::stod(v.at("latency p95 ms")), 3.0);  // of 3 samples: the largest
  EXPECT_EQ(status.level, diagnostic_msgs::DiagnosticStatus::OK);
}

TEST(MergerStatusTest, RosInputErrorsAreCountedAndWarn)
{
  MergerStatusInputs in;
  in.ros_input_errors = 2;
  const diagnostic_msgs::DiagnosticStatus status = mergerStatus(in);
  EXPECT_EQ(values(status).at("ros input errors"), "2");
  EXPECT_EQ(status.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_NE(status.message.find("2 input errors"), std::string::npos) << status.message;
}
