// The grid mapper's /diagnostics statuses, without a node.
#include <gtest/gtest.h>
#include <ros/time.h>

#include <map>

#include "wifi_map_merge/grid_mapper/grid_mapper_diagnostics.h"
#include "wifi_map_merge/ros_diagnostics.h"

using namespace wifi_map_merge;
using namespace wifi_map_merge::grid_mapper;
using diagnostic_msgs::DiagnosticStatus;

namespace
{
std::map<std::string, std::string> values(const DiagnosticStatus& status)
{
  std::map<std::string, std::string> out;
  for (const auto& kv : status.values) out[kv.key] = kv.value;
  return out;
}
}  // namespace

TEST(GridMapperDiagnosticsTest, TfWarnsOnlyForScansDroppedSinceTheLastReport)
{
  GridMapperHealth health;
  health.counters.laser_tf_dropped = 4;
  health.queued_scans = 2;
  const DiagnosticStatus fresh = gridMapperTfStatus(health, 1, 0.5);
  EXPECT_EQ(fresh.level, DiagnosticStatus::WARN);
  EXPECT_NE(fresh.message.find("3 laser scans dropped"), std::string::npos) << fresh.message;
  EXPECT_NE(fresh.message.find("~tf_timeout 0.5 s"), std::string::npos) << fresh.message;
  EXPECT_EQ(values(fresh).at("dropped for tf"), "4");
  EXPECT_EQ(values(fresh).at("waiting for tf"), "2");
  EXPECT_EQ(gridMapperTfStatus(health, 4, 0.5).level, DiagnosticStatus::OK);
}

TEST(GridMapperDiagnosticsTest, MapWarnsUntilTheFirstMapAndThenGivesItsSize)
{
  GridMapperHealth health;
  EXPECT_EQ(gridMapperMapStatus(health).level, DiagnosticStatus::WARN);
  health.map_width = 200;
  health.map_height = 100;
  health.map_resolution = 0.05;
  health.counters.wifi_accepted = 7;
  const DiagnosticStatus map = gridMapperMapStatus(health);
  EXPECT_EQ(map.level, DiagnosticStatus::OK);
  EXPECT_EQ(map.message, "200 x 100 cells at 0.05 m (10 x 5 m)");
  EXPECT_EQ(values(map).at("WiFi scans"), "7");
}

TEST(GridMapperDiagnosticsTest, AnInputRateIsAnErrorWithoutScansAndCarriesItsCounters)
{
  ros::Time::init();
  std::size_t processed = 0;
  InputRate rate("laser scans", 1.0, 1,
                 [&](diagnostic_updater::DiagnosticStatusWrapper& status)
                 { status.add("processed", processed); });
  diagnostic_updater::DiagnosticStatusWrapper none;
  rate.run(none);
  EXPECT_EQ(none.level, DiagnosticStatus::ERROR);
  EXPECT_EQ(none.message, "No events recorded.");
  rate.tick();
  processed = 1;
  diagnostic_updater::DiagnosticStatusWrapper one;
  rate.run(one);
  EXPECT_NE(one.level, DiagnosticStatus::ERROR);
  EXPECT_EQ(values(one).at("processed"), "1");
  EXPECT_EQ(values(one).at("Events in window"), "1");
}
