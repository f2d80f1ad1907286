// PackedWifiMap: the live merger's packed copy of a trained WiFi map gives it back exactly and
// tells a changed scan from an equal one.
#include <gtest/gtest.h>

#include <functional>

#include "wifi_map_merge/merger/packed_wifi_map.h"

using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;

namespace
{
GridWifiMap threeScans()
{
  GridWifiMap map;
  map.name = "a";
  map.scans.push_back({1.5, Eigen::Vector2d(0.25, -3.0), {{"aa:bb:cc:dd:ee:01", -61.5}}});
  map.scans.push_back({2.0, Eigen::Vector2d(1.0, 2.0), {}});  // heard nothing
  map.scans.push_back({3.25,
                       Eigen::Vector2d(7.0, 0.5),
                       {{"aa:bb:cc:dd:ee:02", -80.0}, {"aa:bb:cc:dd:ee:01", -47.0}}});
  return map;
}

void expectSameMaps(const GridWifiMap& a, const GridWifiMap& b)
{
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.scans.size(), b.scans.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i)
  {
    EXPECT_EQ(a.scans[i].stamp, b.scans[i].stamp) << i;
    EXPECT_EQ(a.scans[i].position, b.scans[i].position) << i;
    ASSERT_EQ(a.scans[i].readings.size(), b.scans[i].readings.size()) << i;
    for (std::size_t j = 0; j < a.scans[i].readings.size(); ++j)
    {
      EXPECT_EQ(a.scans[i].readings[j].bssid, b.scans[i].readings[j].bssid) << i << " " << j;
      EXPECT_EQ(a.scans[i].readings[j].rssi, b.scans[i].readings[j].rssi) << i << " " << j;
    }
  }
}
}  // namespace

TEST(PackedWifiMap, UnpacksToTheMapItWasPackedFrom)
{
  const GridWifiMap map = threeScans();
  const PackedWifiMap packed(map);
  EXPECT_EQ(packed.name(), "a");
  EXPECT_EQ(packed.size(), 3u);
  expectSameMaps(packed.unpack(), map);
  EXPECT_TRUE(packed.sameFirstScans(map, 3));
  EXPECT_EQ(PackedWifiMap().unpack().scans.size(), 0u);
}

// Every field of a scan counts: its stamp, position, number of readings, each reading's access
// point and RSSI (reading order included).
TEST(PackedWifiMap, AScanThatDiffersInAnyFieldIsNotTheSame)
{
  const GridWifiMap map = threeScans();
  const PackedWifiMap packed(map);
  const std::vector<std::function<void(GridWifiMap&)>> changes = {
      [](GridWifiMap& m) { m.scans[2].stamp += 0.001; },
      [](GridWifiMap& m) { m.scans[2].position.y() = 0.51; },
      [](GridWifiMap& m) { m.scans[2].readings.pop_back(); },
      [](GridWifiMap& m) { m.scans[2].readings[1].rssi = -47.5; },
      [](GridWifiMap& m) { m.scans[2].readings[0].bssid = "aa:bb:cc:dd:ee:03"; },
      [](GridWifiMap& m) { std::swap(m.scans[2].readings[0], m.scans[2].readings[1]); },
      [](GridWifiMap& m) {
        m.scans[1].readings.push_back({"aa:bb:cc:dd:ee:01", -50.0});
      },
  };
  for (std::size_t c = 0; c < changes.size(); ++c)
  {
    GridWifiMap changed = map;
    changes[c](changed);
    EXPECT_FALSE(packed.sameFirstScans(changed, 3)) << "change " << c;
  }
  GridWifiMap later = map;
  later.scans[2].stamp += 1.0;
  EXPECT_TRUE(packed.sameFirstScans(later, 2)) << "only the first two are compared";
}

// Appended scans, from a given one of a vector, join the map after its own.
TEST(PackedWifiMap, AppendedScansFollowItsOwn)
{
  const GridWifiMap map = threeScans();
  GridWifiMap first_two = map;
  first_two.scans.pop_back();
  PackedWifiMap packed(first_two);
  packed.append(map.scans, 2);
  expectSameMaps(packed.unpack(), map);
  EXPECT_TRUE(packed.sameScans(2, map.scans, 2, 1));
  EXPECT_FALSE(packed.sameScans(1, map.scans, 2, 1));
}

// A stride packs every k-th scan from the first; keepEveryOtherScan keeps scans 0, 2, 4, ...,
// their readings with them: a sample at twice the stride.
TEST(PackedWifiMap, AStrideAndThinningKeepEveryKthScanWithItsReadings)
{
  GridWifiMap map = threeScans();
  for (int i = 0; i < 4; ++i)
  {
    GridScan scan = map.scans[static_cast<std::size_t>(i % 3)];
    scan.stamp = 10.0 + i;
    map.scans.push_back(scan);
  }
  const auto every = [&](std::size_t k)
  {
    GridWifiMap out;
    out.name = map.name;
    for (std::size_t i = 0; i < map.scans.size(); i += k) out.scans.push_back(map.scans[i]);
    return out;
  };
  const PackedWifiMap by_three(map, 3);
  expectSameMaps(by_three.unpack(), every(3));
  PackedWifiMap thinned(map);
  thinned.keepEveryOtherScan();
  expectSameMaps(thinned.unpack(), every(2));
  thinned.keepEveryOtherScan();
  expectSameMaps(thinned.unpack(), every(4));
  PackedWifiMap appended(every(2));
  appended.append(map.scans, 7, 2);  // past the end: nothing
  expectSameMaps(appended.unpack(), every(2));
}
