// What grid_mapper and wifi_logger send between two whole WiFi maps (wifi_map_publisher.h).
#include <gtest/gtest.h>

#include "wifi_map_merge/grid_mapper/wifi_map_publisher.h"

namespace
{
using namespace wifi_map_merge;

LocatedWifiScan located(double stamp, double x, std::uint32_t cluster = 0)
{
  LocatedWifiScan scan;
  scan.stamp = ros::Time(stamp);
  scan.x = x;
  scan.y = -x;
  scan.cluster = cluster;
  return scan;
}

WifiMap wifiMap(std::size_t scans)
{
  WifiMap map;
  map.map_name = "a";
  map.header.frame_id = "a/map";
  for (std::size_t i = 0; i < scans; ++i) map.scans.push_back(located(1.0 + i, 0.5 * i));
  map.cluster_centroids.resize(2);
  return map;
}

TEST(WifiMapUpdates, AMapThatOnlyAppendedScansIsAnUpdateOfItsNewOnes)
{
  const WifiMap published = wifiMap(3);
  WifiMap grown = wifiMap(5);
  grown.scans[0].cluster = 1;  // re-clustered: the merger trains its own clusters
  ASSERT_EQ(grid_mapper::appendedAfter(published, grown), 3u);
  const WifiMapUpdate update = grid_mapper::toWifiMapUpdateMsg(grown, 3);
  EXPECT_EQ(update.first_scan, 3u);
  ASSERT_EQ(update.scans.size(), 2u);
  EXPECT_EQ(update.scans[0].stamp, grown.scans[3].stamp);
  EXPECT_EQ(update.map_name, "a");
  EXPECT_EQ(update.header.frame_id, "a/map");
  EXPECT_EQ(update.cluster_centroids.size(), 2u);
}

TEST(WifiMapUpdates, AMovedScanOrNoNewScanIsNoUpdate)
{
  const WifiMap published = wifiMap(3);
  WifiMap moved = wifiMap(5);
  moved.scans[1].x += 0.1;  // a SLAM correction: the whole map goes out
  EXPECT_FALSE(grid_mapper::appendedAfter(published, moved));
  EXPECT_FALSE(grid_mapper::appendedAfter(published, wifiMap(3)));
  EXPECT_FALSE(grid_mapper::appendedAfter(published, wifiMap(2)));
}
}  // namespace
