// wifi_logger's /diagnostics statuses, without a node.
#include <gtest/gtest.h>

#include <map>

#include "wifi_map_merge/wifi_logger/wifi_logger_diagnostics.h"

using namespace wifi_map_merge::wifi_logger;
using diagnostic_msgs::DiagnosticStatus;

TEST(WifiLoggerDiagnosticsTest, TfWarnsOnlyForLookupsFailedSinceTheLastReport)
{
  WifiLoggerHealth health;
  health.placed = 40;
  health.pending = 2;
  health.failed = 3;
  health.jumps = 1;
  const DiagnosticStatus fresh = wifiLoggerTfStatus(health, 1);
  EXPECT_EQ(fresh.level, DiagnosticStatus::WARN);
  EXPECT_NE(fresh.message.find("2 more failed"), std::string::npos) << fresh.message;
  std::map<std::string, std::string> values;
  for (const auto& kv : fresh.values) values[kv.key] = kv.value;
  EXPECT_EQ(values.at("placed"), "40");
  EXPECT_EQ(values.at("waiting for tf"), "2");
  EXPECT_EQ(values.at("tf lookups failed"), "3");
  EXPECT_EQ(values.at("jumps"), "1");
  const DiagnosticStatus later = wifiLoggerTfStatus(health, 3);
  EXPECT_EQ(later.level, DiagnosticStatus::OK);
  EXPECT_EQ(later.message, "40 scans placed, 2 waiting for tf, 3 failed, 1 map -> odom jumps");
}
