// PackedWifiMap: the packed WiFi map the live merger receives, trains from and keeps gives the
// map back exactly and tells a changed scan from an equal one.
#include <gtest/gtest.h>

#include <functional>

#include "synthetic_radio.h"
#include "wifi_map_merge/core/merger.h"
#include "wifi_map_merge/core/packed_wifi_map.h"

using namespace wifi_map_merge;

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

/// threeScans() and four more: its scans again, re-stamped.
GridWifiMap sevenScans()
{
  GridWifiMap map = threeScans();
  for (int i = 0; i < 4; ++i)
  {
    GridScan scan = map.scans[static_cast<std::size_t>(i % 3)];
    scan.stamp = 10.0 + i;
    map.scans.push_back(scan);
  }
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

// A map built row by row (as the WiFi log reader builds it) and maps joined whose access points
// are numbered apart are the scans they were given, every BSSID its own.
TEST(PackedWifiMap, AMapBuiltRowByRowAndJoinedToAnotherKeepsEveryReadingsAccessPoint)
{
  const GridWifiMap map = sevenScans();
  PackedWifiMap first("a");
  for (std::size_t i = 0; i < 3; ++i)
  {
    first.beginScan(map.scans[i].stamp, map.scans[i].position);
    for (const WifiReading& reading : map.scans[i].readings)
      first.appendReading(first.insertAccessPoint(reading.bssid), reading.rssi);
  }
  expectSameMaps(first.unpack(), threeScans());
  GridWifiMap rest = map;
  rest.scans.erase(rest.scans.begin(), rest.scans.begin() + 3);
  std::swap(rest.scans[0], rest.scans[2]);  // ...:02 is the rest's access point 0, first's 1
  PackedWifiMap second(rest);
  ASSERT_EQ(second.accessPoints().names().at(0), "aa:bb:cc:dd:ee:02");
  first.append(second);
  GridWifiMap joined = threeScans();
  joined.scans.insert(joined.scans.end(), rest.scans.begin(), rest.scans.end());
  expectSameMaps(first.unpack(), joined);
  EXPECT_EQ(first.accessPoints().size(), 2u);
  EXPECT_TRUE(first.sameScans(3, second, 0, 4));
}

// A stride packs every k-th scan from the first; keepEveryOtherScan keeps scans 0, 2, 4, ...,
// their readings with them: a sample at twice the stride.
TEST(PackedWifiMap, AStrideAndThinningKeepEveryKthScanWithItsReadings)
{
  const GridWifiMap map = sevenScans();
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

// Packed from a packed map: the same scans as packed from the GridWifiMap, compared with another
// packed map by BSSID even where the two number their access points differently.
TEST(PackedWifiMap, APackedMapComparesWithAndSamplesFromAnotherPackedMap)
{
  const GridWifiMap map = sevenScans();
  const PackedWifiMap packed(map);
  expectSameMaps(PackedWifiMap(packed, 3).unpack(), PackedWifiMap(map, 3).unpack());
  expectSameMaps(PackedWifiMap(packed, 1).unpack(), map);
  // Scan 2 first: its access points are numbered ...:02 = 0, ...:01 = 1 here.
  GridWifiMap from_two = map;
  from_two.scans.erase(from_two.scans.begin(), from_two.scans.begin() + 2);
  const PackedWifiMap renumbered(from_two);
  EXPECT_TRUE(packed.sameScans(2, renumbered, 0, from_two.scans.size()));
  EXPECT_TRUE(renumbered.sameScans(0, packed, 2, from_two.scans.size()));
  EXPECT_FALSE(packed.sameScans(1, renumbered, 0, 1));
  GridWifiMap changed = from_two;
  changed.scans[0].readings[1].bssid = "aa:bb:cc:dd:ee:03";
  EXPECT_FALSE(packed.sameScans(2, PackedWifiMap(changed), 0, 1));
  const std::vector<GridScan> tail = packed.unpackScans(5);
  ASSERT_EQ(tail.size(), 2u);
  EXPECT_TRUE(packed.sameScans(5, tail, 0, 2));
  EXPECT_TRUE(packed.unpackScans(7).empty());
}

// Scan by scan, as the merger reads a message into it, then shrunk: the same map.
TEST(PackedWifiMap, ScansAppendedOneByOneAndShrunkAreTheMap)
{
  const GridWifiMap map = threeScans();
  PackedWifiMap packed("a");
  EXPECT_TRUE(packed.empty());
  for (const GridScan& scan : map.scans) packed.append(scan);
  packed.shrinkToFit();
  expectSameMaps(packed.unpack(), map);
  EXPECT_EQ(packed.firstReading(2), 1u);
  EXPECT_EQ(packed.endReading(2), 3u);
  EXPECT_EQ(packed.accessPoints().names()[packed.readingAccessPoints()[1]], "aa:bb:cc:dd:ee:02");
  EXPECT_DOUBLE_EQ(packed.readingRssi()[2], -47.0);
  EXPECT_EQ(packed.position(0), Eigen::Vector2d(0.25, -3.0));
}

namespace
{
std::vector<VertexPlacement> mergedWith(const std::shared_ptr<const GridModel>& model,
                                        const AppearanceMap& camera, const EngineOptions& options)
{
  Merger merger(options);
  merger.setGridModel(model);
  merger.addAppearanceMap(camera);
  merger.merge();
  return merger.placements();
}
}  // namespace

// The live merger trains from the packed map: the model of the GridWifiMap it packs, to the last
// bit of every placement, also for a packed map that numbers its access points in another order
// than the scans hear them (a thinned sample) and for the paper's classifier.
TEST(PackedWifiMap, AModelTrainedFromThePackedMapIsTheModelOfTheMap)
{
  test::SyntheticRadio radio(-5, 60, -5, 8, 5.0, 7);
  const GridWifiMap map = radio.gridMap("a", 0, 30, 0, 3);
  const AppearanceMap camera = radio.chain("cam", test::segment({2, 1.5}, {55, 1.5}, 80), 3.0);
  PackedWifiMap thinned(map);
  thinned.keepEveryOtherScan();  // numbered as the whole map's scans heard them
  EngineOptions paper = EngineOptions::paper();
  paper.forest.trees = 10;
  EngineOptions improved;
  improved.forest.trees = 10;
  for (const EngineOptions& options : {improved, paper})
    for (const GridWifiMap& whole : {map, thinned.unpack()})
    {
      const auto from_map = GridModel::train(whole, options);
      const auto from_packed = GridModel::train(PackedWifiMap(whole), options);
      const auto from_thinned =
          whole.scans.size() == map.scans.size() ? from_packed : GridModel::train(thinned, options);
      EXPECT_EQ(from_packed->accessPoints().names(), from_map->accessPoints().names());
      EXPECT_EQ(from_thinned->accessPoints().names(), from_map->accessPoints().names());
      EXPECT_EQ(from_packed->calibrationThreshold(), from_map->calibrationThreshold());
      const auto expected = mergedWith(from_map, camera, options);
      for (const auto& model : {from_packed, from_thinned})
      {
        const auto got = mergedWith(model, camera, options);
        ASSERT_EQ(got.size(), expected.size());
        for (std::size_t i = 0; i < got.size(); ++i)
        {
          const std::string at = options.overlap.method + ", " +
                                 std::to_string(whole.scans.size()) + " scans, vertex " +
                                 std::to_string(expected[i].id);
          EXPECT_EQ(got[i].grid_map, expected[i].grid_map) << at;
          EXPECT_EQ(got[i].overlap_confidence, expected[i].overlap_confidence) << at;
          EXPECT_EQ(got[i].position, expected[i].position) << at;
        }
      }
    }
  EXPECT_THROW(GridModel::train(PackedWifiMap("empty"), improved), std::invalid_argument);
}
