// Nearest-in-time WiFi scan of each vertex (wifi_assigner.h).
#include <gtest/gtest.h>

#include <cmath>

#include "wifi_map_merge/appearance/wifi_assigner.h"

namespace app = wifi_map_merge::appearance;

namespace
{
app::WifiScanSample scan(double stamp, double rssi)
{
  return app::WifiScanSample{stamp, {{"a4:2b:8c:01:02:03", rssi}}};
}
}  // namespace

TEST(WifiAssigner, TakesTheNearestScanOnceALaterScanArrived)
{
  app::WifiAssigner assigner(2.0);
  EXPECT_TRUE(assigner.addScan(scan(0.0, -50)).empty());
  EXPECT_TRUE(assigner.addScan(scan(1.0, -51)).empty());
  EXPECT_TRUE(assigner.addVertex(0, 1.3).empty());  // a scan nearer than 1.0 may still come
  EXPECT_TRUE(assigner.addVertex(1, 1.8).empty());
  EXPECT_EQ(assigner.pending(), 2u);
  const auto settled = assigner.addScan(scan(2.0, -52));
  ASSERT_EQ(settled.size(), 2u);
  EXPECT_EQ(settled[0].vertex, 0u);
  EXPECT_DOUBLE_EQ(settled[0].scan_stamp, 1.0);
  EXPECT_DOUBLE_EQ(settled[0].readings.at(0).rssi, -51);
  EXPECT_TRUE(settled[0].within_gap);
  EXPECT_EQ(settled[1].vertex, 1u);
  EXPECT_DOUBLE_EQ(settled[1].scan_stamp, 2.0);
  EXPECT_EQ(assigner.pending(), 0u);
}

TEST(WifiAssigner, AnImageArrivingAfterItsScansIsSettledAtOnce)
{
  app::WifiAssigner assigner(2.0);
  assigner.addScan(scan(1.0, -51));
  assigner.addScan(scan(2.0, -52));
  assigner.addScan(scan(3.0, -53));
  const auto settled = assigner.addVertex(0, 2.2);
  ASSERT_EQ(settled.size(), 1u);
  EXPECT_DOUBLE_EQ(settled[0].scan_stamp, 2.0);
}

TEST(WifiAssigner, AStaleScanBeforeLosesToTheNextScan)
{
  app::WifiAssigner assigner(0.5);
  assigner.addScan(scan(1.0, -51));
  assigner.addVertex(0, 1.7);  // 0.7 s after the last scan: beyond the gap
  const auto settled = assigner.addScan(scan(3.0, -53));
  ASSERT_EQ(settled.size(), 1u);
  EXPECT_DOUBLE_EQ(settled[0].scan_stamp, 3.0);
  EXPECT_FALSE(settled[0].within_gap);
}

TEST(WifiAssigner, FinishUsesTheLastScanOrNone)
{
  app::WifiAssigner assigner(0.5);
  assigner.addScan(scan(1.0, -51));
  assigner.addVertex(0, 1.2);
  assigner.addVertex(1, 4.0);
  const auto settled = assigner.finish();
  ASSERT_EQ(settled.size(), 2u);
  EXPECT_DOUBLE_EQ(settled[0].scan_stamp, 1.0);
  EXPECT_TRUE(settled[0].within_gap);
  EXPECT_DOUBLE_EQ(settled[1].scan_stamp, 1.0);
  EXPECT_FALSE(settled[1].within_gap);

  app::WifiAssigner without_scans(0.5);
  without_scans.addVertex(0, 1.0);
  const auto none = without_scans.finish();
  ASSERT_EQ(none.size(), 1u);
  EXPECT_TRUE(std::isnan(none[0].scan_stamp));
  EXPECT_TRUE(none[0].readings.empty());
}

TEST(WifiAssigner, OldScansAreForgottenButTheLastOneBeforeTheNextImageIsKept)
{
  app::WifiAssigner assigner(2.0);
  for (int i = 0; i < 100; ++i) assigner.addScan(scan(i, -50 - i % 10));
  assigner.addVertex(0, 99.2);
  const auto settled = assigner.addScan(scan(100.0, -40));
  ASSERT_EQ(settled.size(), 1u);
  EXPECT_DOUBLE_EQ(settled[0].scan_stamp, 99.0);
  EXPECT_DOUBLE_EQ(settled[0].readings.at(0).rssi, -59);
}

TEST(WifiAssigner, ValidateScanRejectsBadReadings)
{
  EXPECT_NO_THROW(app::validateScan(scan(1.0, -60)));
  EXPECT_NO_THROW(app::validateScan(app::WifiScanSample{1.0, {}}));
  EXPECT_THROW(app::validateScan(scan(NAN, -60)), std::invalid_argument);
  EXPECT_THROW(app::validateScan(scan(1.0, NAN)), std::invalid_argument);
  EXPECT_THROW(app::validateScan(scan(1.0, -130)), std::invalid_argument);
  EXPECT_THROW(app::validateScan(scan(1.0, 5)), std::invalid_argument);
  EXPECT_THROW(app::validateScan(app::WifiScanSample{1.0, {{"", -60}}}), std::invalid_argument);
  EXPECT_THROW(app::validateScan(app::WifiScanSample{1.0, {{"a b", -60}}}), std::invalid_argument);
  EXPECT_THROW(app::validateScan(app::WifiScanSample{
                   1.0, {{"a4:2b:8c:01:02:03", -60}, {"a4:2b:8c:01:02:03", -61}}}),
               std::invalid_argument);
}
