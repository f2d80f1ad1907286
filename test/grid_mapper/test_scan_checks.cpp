// Each kind of bad WiFi or laser scan is refused (or its bad access point left out) with a
// reason, and never becomes an entry.
#include <gtest/gtest.h>
#include <cmath>
#include <limits>

#include "wifi_map_merge/grid_mapper/scan_checks.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
namespace
{
AccessPointReading ap(const std::string& bssid, double rssi)
{
  return {bssid, "lab", 2412, rssi};
}
bool mentions(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

TEST(ScanChecks, NormalizesGoodBssidsAndRefusesMalformedOnes)
{
  EXPECT_EQ(normalizeBssid("A4:2B:8C:01:02:0F"), "a4:2b:8c:01:02:0f");
  EXPECT_EQ(normalizeBssid("a4-2b-8c-01-02-0f"), "a4:2b:8c:01:02:0f");
  for (const char* bad : {"", "a4:2b:8c:01:02", "a4:2b:8c:01:02:0g", "a4:2b:8c:01:02:03:04",
                          "a42b8c01020f", "a4:2b-8c:01:02:0f", " a4:2b:8c:01:02:0"})
    EXPECT_FALSE(normalizeBssid(bad)) << bad;
}

TEST(ScanChecks, AcceptsAGoodScan)
{
  const auto check =
      checkWifiScan(5.0, {ap("a4:2b:8c:01:02:03", -61), ap("A4:2B:8C:01:02:04", 0)}, 4.0);
  ASSERT_TRUE(check.accepted);
  EXPECT_TRUE(check.dropped.empty());
  ASSERT_EQ(check.accepted->access_points.size(), 2u);
  EXPECT_EQ(check.accepted->access_points[1].bssid, "a4:2b:8c:01:02:04");
}

TEST(ScanChecks, RefusesAnEmptyScan)
{
  const auto check = checkWifiScan(5.0, {}, std::nullopt);
  EXPECT_FALSE(check.accepted);
  EXPECT_TRUE(mentions(check.rejection, "empty scan"));
  EXPECT_EQ(check.kind, "empty");
}

TEST(ScanChecks, RefusesTimeGoingBackwardsAndRepeatedStamps)
{
  const auto backwards = checkWifiScan(3.0, {ap("a4:2b:8c:01:02:03", -61)}, 4.0);
  EXPECT_FALSE(backwards.accepted);
  EXPECT_TRUE(mentions(backwards.rejection, "time going backwards"));
  EXPECT_EQ(backwards.kind, "time");
  EXPECT_FALSE(checkWifiScan(4.0, {ap("a4:2b:8c:01:02:03", -61)}, 4.0).accepted);
  const auto nan_stamp =
      checkWifiScan(std::numeric_limits<double>::quiet_NaN(), {ap("a4:2b:8c:01:02:03", -61)}, 4.0);
  EXPECT_FALSE(nan_stamp.accepted);
  EXPECT_TRUE(mentions(nan_stamp.rejection, "stamp"));
}

TEST(ScanChecks, LeavesOutNanOutOfRangeMalformedAndRepeatedAccessPoints)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto check = checkWifiScan(
      5.0,
      {ap("a4:2b:8c:01:02:03", -61), ap("a4:2b:8c:01:02:04", nan), ap("a4:2b:8c:01:02:05", 3.0),
       ap("a4:2b:8c:01:02:06", -121.0), ap("a4:2b:8c:01:02", -70), ap("A4:2B:8C:01:02:03", -62),
       ap("a4:2b:8c:01:02:07", std::numeric_limits<double>::infinity())},
      std::nullopt);
  ASSERT_TRUE(check.accepted);
  ASSERT_EQ(check.accepted->access_points.size(), 1u);
  EXPECT_DOUBLE_EQ(check.accepted->access_points[0].rssi, -61);
  ASSERT_EQ(check.dropped.size(), 6u);
  EXPECT_TRUE(mentions(check.dropped[0], "not a finite number"));
  EXPECT_TRUE(mentions(check.dropped[1], "outside [-120, 0]"));
  EXPECT_TRUE(mentions(check.dropped[2], "outside [-120, 0]"));
  EXPECT_TRUE(mentions(check.dropped[3], "malformed BSSID"));
  EXPECT_TRUE(mentions(check.dropped[4], "repeated"));
  EXPECT_TRUE(mentions(check.dropped[5], "not a finite number"));
}

TEST(ScanChecks, RefusesAScanWithoutAnyValidAccessPoint)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto all_nan = checkWifiScan(5.0, {ap("a4:2b:8c:01:02:03", nan)}, std::nullopt);
  EXPECT_FALSE(all_nan.accepted);
  EXPECT_TRUE(mentions(all_nan.rejection, "no valid access point"));
  EXPECT_TRUE(mentions(all_nan.rejection, "not a finite number"));
  const auto malformed = checkWifiScan(5.0, {ap("zz:zz:zz:zz:zz:zz", -50)}, std::nullopt);
  EXPECT_FALSE(malformed.accepted);
  EXPECT_TRUE(mentions(malformed.rejection, "malformed BSSID"));
  EXPECT_EQ(malformed.kind, "invalid");
}

LaserScanGeometry geometry(int beams)
{
  return {-M_PI / 2, -M_PI / 2 + (beams - 1) * (M_PI / (beams - 1)), M_PI / (beams - 1), 0.1, 10.0};
}

TEST(ScanChecks, CountsNanAndOutOfRangeLaserRanges)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const auto check = checkLaserScan(geometry(6), {1.0f, nan, inf, 0.05f, 10.0f, 3.0f});
  EXPECT_TRUE(check.rejection.empty());
  EXPECT_EQ(check.valid, 2u);
  EXPECT_EQ(check.not_finite, 2u);
  EXPECT_EQ(check.out_of_range, 2u);
}

TEST(ScanChecks, RefusesLaserScansWithoutValidRangeOrWithBadGeometry)
{
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(mentions(checkLaserScan(geometry(3), {nan, nan, nan}).rejection, "empty scan"));
  EXPECT_TRUE(mentions(checkLaserScan(geometry(6), {1.0f, 1.0f, 1.0f}).rejection, "ranges where"));
  LaserScanGeometry bad = geometry(3);
  bad.angle_increment = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(mentions(checkLaserScan(bad, {1.0f, 1.0f, 1.0f}).rejection, "angles"));
  bad = geometry(3);
  bad.range_max = 0.0;
  EXPECT_TRUE(mentions(checkLaserScan(bad, {1.0f, 1.0f, 1.0f}).rejection, "range"));
}

}  // namespace
}  // namespace grid_mapper
}  // namespace wifi_map_merge
