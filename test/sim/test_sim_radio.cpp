// The simulated radio: path loss, walls, shadowing, scans, missed detections, card offsets.
#include <gtest/gtest.h>

#include "../test_support.h"

#include <cmath>
#include <regex>
#include <set>

#include "wifi_map_merge/sim/radio.h"
#include "wifi_map_merge/sim/rng.h"
#include "wifi_map_merge/sim/world.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;
using namespace wifi_map_merge::sim;
using Eigen::Vector2d;

namespace
{
using test::readBytes;

/// An empty square world, with one wall along x = 0 when asked.
World openWorld(bool with_wall)
{
  World world;
  world.name = "test";
  world.open_areas.push_back(Box{{-10.0, -10.0}, {10.0, 10.0}});
  if (with_wall) world.walls.push_back({{0.0, -10.0}, {0.0, 10.0}, 0});
  world.bounds = world.open_areas.front();
  return world;
}

RadioOptions quietParams()
{
  RadioOptions params;
  params.access_points = 1;
  params.shadow_sigma_db = 0.0;
  return params;
}

}  // namespace

TEST(SimRadio, RssiFollowsLogDistancePathLoss)
{
  const RadioModel radio(openWorld(false), quietParams(), 5);
  const AccessPoint& ap = radio.accessPoints().front();
  double previous = 0.0;
  for (const double d : {1.0, 2.0, 4.0, 8.0})
  {
    const double rssi =
        radio.meanRssi(0, ap.position + Vector2d(d, 0.0) * (ap.position.x() < 0 ? 1 : -1));
    EXPECT_NEAR(rssi, ap.p0_dbm - 10.0 * ap.exponent * std::log10(d), 1e-9);
    if (d > 1.0)
    {
      EXPECT_LT(rssi, previous - 4.0) << d;
    }
    previous = rssi;
  }
  EXPECT_GE(ap.p0_dbm, -45.0);
  EXPECT_LE(ap.p0_dbm, -35.0);
}

TEST(SimRadio, EachWallCrossedCostsItsLoss)
{
  const RadioModel radio(openWorld(true), quietParams(), 11);
  const Vector2d ap = radio.accessPoints().front().position;
  const double side = ap.x() < 0.0 ? 1.0 : -1.0;  // towards the wall
  const double d = std::abs(ap.x()) + 1.0;        // far enough to be behind the wall
  const Vector2d behind = ap + Vector2d(side * d, 0.0);
  const Vector2d same_side = ap - Vector2d(side * d, 0.0);
  ASSERT_EQ(radio.world().wallsCrossed(ap, behind).size(), 1u);
  ASSERT_TRUE(radio.world().lineOfSight(ap, same_side));
  const double loss = radio.meanRssi(0, same_side) - radio.meanRssi(0, behind);
  EXPECT_GE(loss, 3.0);
  EXPECT_LE(loss, 5.0);
}

TEST(SimRadio, ShadowingIsCorrelatedWithTheConfiguredSpread)
{
  RadioOptions params;
  params.access_points = 20;
  const RadioModel radio(makeWorld("hall"), params, 2);
  Rng rng(9);
  double sum = 0.0, sum_sq = 0.0, near_diff = 0.0, far_diff = 0.0;
  const int n = 2000;
  for (int i = 0; i < n; ++i)
  {
    const std::size_t ap = rng.index(20);
    const Vector2d p(rng.uniform(0.0, 30.0), rng.uniform(0.0, 20.0));
    const double value = radio.shadowing(ap, p);
    sum += value;
    sum_sq += value * value;
    near_diff += std::abs(value - radio.shadowing(ap, p + Vector2d(0.2, 0.0)));
    far_diff += std::abs(value - radio.shadowing(ap, p + Vector2d(10.0, 0.0)));
  }
  const double sigma = std::sqrt(sum_sq / n - (sum / n) * (sum / n));
  EXPECT_GT(sigma, 3.0);
  EXPECT_LT(sigma, 5.0);
  EXPECT_LT(near_diff, 0.25 * far_diff);
}

TEST(SimRadio, ScansLookLikeRealOnes)
{
  RadioOptions params;
  params.access_points = 60;
  const RadioModel radio(makeWorld("office"), params, 4);
  Rng rng(1);
  const std::regex mac("^[0-9a-f]{2}(:[0-9a-f]{2}){5}$");
  std::set<std::string> bssids;
  for (const AccessPoint& ap : radio.accessPoints())
  {
    EXPECT_TRUE(std::regex_match(ap.bssid, mac)) << ap.bssid;
    EXPECT_FALSE(ap.ssid.empty());
    EXPECT_TRUE((ap.frequency_mhz >= 2412 && ap.frequency_mhz <= 2484) ||
                (ap.frequency_mhz >= 5170 && ap.frequency_mhz <= 5825));
    bssids.insert(ap.bssid);
  }
  EXPECT_EQ(bssids.size(), 60u);
  std::size_t heard = 0;
  for (int i = 0; i < 50; ++i)
    for (const WifiReading& r : radio.scan({3.0 + 0.5 * i, 5.0}, Card{"c", 0.0}, rng))
    {
      EXPECT_GE(r.rssi, params.detection_threshold_dbm);
      EXPECT_LE(r.rssi, 0.0);
      EXPECT_EQ(r.rssi, std::round(r.rssi));
      ++heard;
    }
  EXPECT_GT(heard, 50u * 10u);  // a corridor of a 300 m^2 office hears many of 60 APs
  EXPECT_LT(heard, 50u * 60u);  // and not all of them
}

TEST(SimRadio, MissedDetectionsAndCardOffsets)
{
  RadioOptions params;
  params.access_points = 40;
  params.detection_threshold_dbm = -200.0;  // everything is loud enough
  params.missed_probability = 0.0;
  const RadioModel all(makeWorld("office"), params, 8);
  params.missed_probability = 0.3;
  const RadioModel lossy(makeWorld("office"), params, 8);
  Rng rng_a(5), rng_b(5), rng_c(5);
  double offset_sum = 0.0;
  std::size_t offset_count = 0, lossy_heard = 0;
  for (int i = 0; i < 200; ++i)
  {
    const Vector2d p(1.0 + 0.14 * i, 5.0);
    const auto base = all.scanAccessPoints(p, Card{"a", 0.0}, rng_a);
    const auto shifted = all.scanAccessPoints(p, Card{"b", 3.0}, rng_b);
    ASSERT_EQ(base.size(), 40u);
    ASSERT_EQ(shifted.size(), 40u);
    for (std::size_t k = 0; k < base.size(); ++k)
      if (base[k].rssi > kMinRssi && shifted[k].rssi > kMinRssi)
      {
        offset_sum += shifted[k].rssi - base[k].rssi;
        ++offset_count;
      }
    lossy_heard += lossy.scanAccessPoints(p, Card{"a", 0.0}, rng_c).size();
  }
  EXPECT_NEAR(offset_sum / offset_count, 3.0, 0.3);
  EXPECT_NEAR(lossy_heard / (200.0 * 40.0), 0.7, 0.03);
}
