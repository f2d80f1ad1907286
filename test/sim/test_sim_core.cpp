// The ROS-free simulation: floor plans, radio physics, the team dataset and its truth, the
// real-data converter.
#include <gtest/gtest.h>

#include "../test_support.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/sim/radio.h"
#include "wifi_map_merge/sim/realdata.h"
#include "wifi_map_merge/sim/rng.h"
#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/sim/world.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;
using namespace wifi_map_merge::sim;
using Eigen::Vector2d;

namespace
{
/// A fresh directory under the system's temporary directory, removed at the end of the test.
using test::readBytes;

/// Temporary directories of this file.
class TempDir : public test::TempDir
{
public:
  explicit TempDir(const std::string& tag) : test::TempDir("sim_" + tag) {}
};

/// Every file under `a` has the same bytes under `b`, and `b` has no other file.
void expectSameTree(const fs::path& a, const fs::path& b)
{
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(a))
  {
    if (!entry.is_regular_file()) continue;
    const fs::path relative = fs::relative(entry.path(), a);
    ASSERT_TRUE(fs::exists(b / relative)) << relative;
    EXPECT_EQ(readBytes(entry.path()), readBytes(b / relative)) << relative;
    ++files;
  }
  std::size_t other = 0;
  for (const auto& entry : fs::recursive_directory_iterator(b)) other += entry.is_regular_file();
  EXPECT_EQ(files, other);
  EXPECT_GT(files, 0u);
}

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

RadioParams quietParams()
{
  RadioParams params;
  params.access_points = 1;
  params.shadow_sigma_db = 0.0;
  return params;
}

TeamOptions smallTeam(const std::string& world)
{
  TeamOptions o;
  o.world = world;
  o.seed = 3;
  o.grid_scans = 300;
  o.vertices = 80;
  return o;
}
}  // namespace

TEST(SimWorld, DoorsLetPathsThroughAndWallsDoNot)
{
  const World office = makeWorld("office");
  // Room s0 spans x in [0, 6], y in [0, 4], with its door at (3, 4).
  EXPECT_TRUE(office.lineOfSight({3.0, 5.0}, {3.0, 2.0}));
  EXPECT_EQ(office.wallsCrossed({1.0, 5.0}, {1.0, 2.0}).size(), 1u);
  EXPECT_EQ(office.wallsCrossed({1.0, 2.0}, {1.0, 8.0}).size(), 2u);
  EXPECT_EQ(office.roomAt({3.0, 2.0}), 0);
  EXPECT_EQ(office.roomAt({3.0, 5.0}), -1);
  EXPECT_NEAR(office.freeArea(), 300.0, 1e-9);
}

TEST(SimWorld, RoutesStayInFreeSpaceAndGridRoutesAreApart)
{
  for (const std::string& name : worldNames())
  {
    const World world = makeWorld(name);
    ASSERT_FALSE(world.grid_routes.empty()) << name;
    std::vector<Polyline> routes{world.camera_route};
    for (const RobotRoute& r : world.grid_routes) routes.push_back(r.waypoints);
    for (const Polyline& route : routes)
      for (std::size_t i = 0; i + 1 < route.size(); ++i)
      {
        EXPECT_TRUE(world.isFree(route[i])) << name << " waypoint " << route[i].transpose();
        EXPECT_TRUE(world.lineOfSight(route[i], route[i + 1]))
            << name << " leg " << route[i].transpose() << " -> " << route[i + 1].transpose();
      }
  }
  EXPECT_EQ(makeWorld("two_wing").grid_routes.size(), 2u);
  EXPECT_THROW(makeWorld("castle"), std::invalid_argument);
}

TEST(SimWorld, CommittedMapFilesMatchTheGenerator)
{
  TempDir dir("maps");
  for (const std::string& name : worldNames()) writeMapFiles(makeWorld(name), dir.str());
  for (const std::string& name : worldNames())
    for (const std::string suffix : {".pgm", ".yaml", "_walls.csv"})
    {
      const fs::path committed = fs::path(WMM_SOURCE_DIR) / "maps" / (name + suffix);
      ASSERT_TRUE(fs::exists(committed)) << committed << ": run `wmm gen --write-maps maps/`";
      EXPECT_EQ(readBytes(dir.path() / (name + suffix)), readBytes(committed))
          << committed << " is stale: run `wmm gen --write-maps maps/`";
    }
}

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
  RadioParams params;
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
  RadioParams params;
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
  RadioParams params;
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

TEST(SimTeam, SameSeedSameBytesOtherSeedOtherBytes)
{
  TempDir a("seed_a"), b("seed_b"), c("seed_c");
  TeamOptions o = smallTeam("office");
  writeSimulatedDataset(simulateTeam(o).data, a.str());
  writeSimulatedDataset(simulateTeam(o).data, b.str());
  expectSameTree(a.path(), b.path());
  o.seed = 4;
  writeSimulatedDataset(simulateTeam(o).data, c.str());
  EXPECT_NE(readBytes(a.path() / "grid_a/wifi.csv"), readBytes(c.path() / "grid_a/wifi.csv"));
}

TEST(SimTeam, DatasetPassesTheContractReader)
{
  for (const std::string& world : worldNames())
  {
    TempDir dir("contract_" + world);
    const TeamOptions o = smallTeam(world);
    const SimulatedTeam team = simulateTeam(o);
    writeSimulatedDataset(team.data, dir.str());
    const Dataset read = readDataset(dir.str());
    ASSERT_EQ(read.grid_maps.size(), world == "two_wing" ? 2u : 1u) << world;
    ASSERT_EQ(read.appearance_maps.size(), 1u);
    for (const GridWifiMap& map : read.grid_maps)
      EXPECT_EQ(map.scans.size(), o.grid_scans) << world;
    EXPECT_EQ(read.appearance_maps[0].vertices.size(), o.vertices);
    EXPECT_EQ(read.appearance_maps[0].edges.size(),
              team.data.dataset.appearance_maps[0].edges.size());
    std::set<std::string> bssids;
    for (const GridWifiMap& map : read.grid_maps)
      for (const GridScan& scan : map.scans)
        for (const WifiReading& r : scan.readings) bssids.insert(r.bssid);
    EXPECT_LE(bssids.size(), 75u);
    EXPECT_GT(bssids.size(), 30u);
    EXPECT_EQ(readTruth(dir.str()).size(), o.vertices);
  }
}

TEST(SimTeam, TruthIsConsistentWithTheDefinitionOfInside)
{
  for (const std::string& world : worldNames())
  {
    TeamOptions o = smallTeam(world);
    const SimulatedTeam team = simulateTeam(o);
    const SimulatedDataset& data = team.data;
    std::size_t inside = 0, behind_walls = 0;
    for (const TruthVertex& t : data.truth)
    {
      // Inside: within the radius of a scan position in sight of the vertex.
      double nearest = 1e9, nearest_any = 1e9;
      std::string nearest_map;
      for (const auto& [map, poses] : data.grid_truth)
        for (const GridPoseTruth& p : poses)
        {
          const double distance = (p.world - t.world).norm();
          nearest_any = std::min(nearest_any, distance);
          if (distance < nearest && team.world.lineOfSight(p.world, t.world))
          {
            nearest = distance;
            nearest_map = map;
          }
        }
      if (t.grid_map.empty())
      {
        EXPECT_GT(nearest, o.inside_radius) << world << " vertex " << t.id;
        behind_walls += nearest_any <= o.inside_radius;
      }
      else
      {
        ++inside;
        EXPECT_LE(nearest, o.inside_radius) << world << " vertex " << t.id;
        EXPECT_EQ(t.grid_map, nearest_map);
        for (const MapFrame& f : data.frames)
          if (f.map == t.grid_map)
          {
            EXPECT_LT((f.toWorld(t.position) - t.world).norm(), 1e-9);
          }
      }
    }
    // The camera robot both overlaps the grid robots and goes where they never went.
    EXPECT_GT(inside, o.vertices / 5) << world;
    EXPECT_LT(inside, o.vertices * 9 / 10) << world;
    // Rooms next to a grid robot's corridor that it never entered are outside its map.
    if (world != "hall")
    {
      EXPECT_GT(behind_walls, 0u) << world;
    }
  }
}

TEST(SimTeam, TruthThroughWallsCountsDistanceOnly)
{
  TeamOptions o = smallTeam("office");
  o.truth_sees_walls = false;
  const SimulatedTeam team = simulateTeam(o);
  for (const TruthVertex& t : team.data.truth)
  {
    double nearest = 1e9;
    for (const GridPoseTruth& p : team.data.grid_truth.at("a")) nearest = std::min(nearest, (p.world - t.world).norm());
    EXPECT_EQ(!t.grid_map.empty(), nearest <= o.inside_radius) << "vertex " << t.id;
  }
}

TEST(SimTeam, GridMapsAreInTheirOwnFrames)
{
  TeamOptions o = smallTeam("two_wing");
  const SimulatedTeam team = simulateTeam(o);
  const auto& a = team.data.grid_truth.at("a");
  const auto& b = team.data.grid_truth.at("b");
  // Random frames: map coordinates are not world coordinates.
  EXPECT_GT((a.front().map_position - a.front().world).norm(), 0.1);
  for (std::size_t m = 0; m < 2; ++m)
  {
    const MapFrame& frame = team.data.frames[m];
    const auto& poses = team.data.grid_truth.at(frame.map);
    const GridWifiMap& map = team.data.dataset.grid_maps[m];
    ASSERT_EQ(map.scans.size(), poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i)
    {
      EXPECT_LT((frame.toMap(poses[i].world) - map.scans[i].position).norm(), 1e-9);
      EXPECT_LT((frame.toWorld(map.scans[i].position) - poses[i].world).norm(), 1e-9);
    }
  }
  // The two wings' grid robots do not overlap: no vertex can be inside both.
  double closest = 1e9;
  for (const GridPoseTruth& p : a)
    for (std::size_t j = 0; j < b.size(); j += 5)
      closest = std::min(closest, (p.world - b[j].world).norm());
  EXPECT_GT(closest, 2.0 * o.inside_radius);
  o.random_frames = false;
  const SimulatedTeam identity = simulateTeam(o);
  for (const GridPoseTruth& p : identity.data.grid_truth.at("a"))
    EXPECT_LT((p.map_position - p.world).norm(), 1e-9);
}

TEST(SimTeam, EdgesJoinNearbyVisibleVerticesPlusAFewAliases)
{
  TeamOptions o = smallTeam("office");
  o.aliasing_edges = 4;
  const SimulatedTeam team = simulateTeam(o);
  const RobotRun& camera = team.robots.back();
  ASSERT_TRUE(camera.camera);
  std::size_t far = 0;
  std::set<std::pair<VertexId, VertexId>> seen;
  for (const AppearanceEdge& e : team.data.dataset.appearance_maps[0].edges)
  {
    EXPECT_TRUE(seen.insert({std::min(e.source, e.target), std::max(e.source, e.target)}).second);
    EXPECT_GE(e.weight, 20.0);
    EXPECT_LE(e.weight, 350.0);
    const Vector2d a = camera.samples[e.source].position, b = camera.samples[e.target].position;
    if ((a - b).norm() <= o.edge_radius)
      EXPECT_TRUE(team.world.lineOfSight(a, b));
    else
    {
      ++far;
      EXPECT_EQ(team.world.lookAlikeClass(a), team.world.lookAlikeClass(b));
      EXPECT_LE(e.weight, 80.0);
    }
  }
  EXPECT_EQ(far, 4u);
  // Consecutive vertices, about a metre apart, are joined.
  for (std::size_t i = 0; i + 1 < camera.samples.size(); ++i)
    if (team.world.lineOfSight(camera.samples[i].position, camera.samples[i + 1].position))
    {
      EXPECT_TRUE(seen.count({i, i + 1})) << i;
    }
}

TEST(SimTeam, DefaultsAreThePapersProblemSize)
{
  TeamOptions o;
  const SimulatedTeam team = simulateTeam(o);
  EXPECT_EQ(team.data.dataset.grid_maps.at(0).scans.size(), 1000u);
  EXPECT_EQ(team.data.dataset.appearance_maps.at(0).vertices.size(), 250u);
  EXPECT_EQ(team.radio.accessPoints().size(), 75u);
  const double offset = team.robots.back().card.offset_db;
  EXPECT_GE(std::abs(offset), 2.0);
  EXPECT_LE(std::abs(offset), 4.0);
  EXPECT_EQ(team.robots.front().card.offset_db, 0.0);
  // Grid robots move at 0.5 m/s and scan at 1.5 Hz; camera vertices are a metre apart.
  const RobotRun& grid = team.robots.front();
  EXPECT_NEAR(grid.stamps[1] - grid.stamps[0], 1.0 / 1.5, 1e-9);
  const RobotRun& camera = team.robots.back();
  EXPECT_NEAR((camera.samples[1].position - camera.samples[0].position).norm(), 1.0, 0.05);
}

TEST(SimTeam, BadOptionsAreRefusedByName)
{
  TeamOptions o = smallTeam("office");
  o.missed_probability = 1.5;
  try
  {
    simulateTeam(o);
    FAIL() << "missed probability 1.5 accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("missed"), std::string::npos);
  }
  o = smallTeam("moon");
  EXPECT_THROW(simulateTeam(o), std::invalid_argument);
}

TEST(SimSurvey, StopAndScanLocationsCoverTheBuilding)
{
  const auto locations = surveyLocations("office", 40, 20, 7);
  ASSERT_EQ(locations.size(), 40u);
  const World office = makeWorld("office");
  std::set<int> rooms;
  for (const SurveyLocation& l : locations)
  {
    EXPECT_TRUE(office.isFree(l.position));
    ASSERT_EQ(l.observations.size(), 20u);
    rooms.insert(office.roomAt(l.position));
    // Observations at one location differ by noise and misses, not all alike.
    std::set<std::string> distinct;
    for (const auto& observation : l.observations)
    {
      std::string key;
      for (const WifiReading& r : observation) key += r.bssid + std::to_string(r.rssi);
      distinct.insert(key);
    }
    EXPECT_GT(distinct.size(), 10u);
  }
  EXPECT_GE(rooms.size(), 8u);
  const auto again = surveyLocations("office", 40, 20, 7);
  EXPECT_EQ(again[5].observations[3].front().rssi, locations[5].observations[3].front().rssi);
}

TEST(SimCommand, GenWritesADatasetAndRefusesBadOptions)
{
  TempDir dir("cli");
  const std::string tool = WMM_TOOL_PATH;
  const std::string ok =
      tool + " gen --world hall --seed 2 --grid-scans 100 --vertices 30 --aps 40 --out " +
      dir.str() + "/d > /dev/null";
  ASSERT_EQ(std::system(ok.c_str()), 0);
  const Dataset read = readDataset(dir.str() + "/d");
  EXPECT_EQ(read.grid_maps.at(0).scans.size(), 100u);
  const std::string bad =
      tool + " gen --world hall --frames sideways --out " + dir.str() + "/e 2> /dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_FALSE(fs::exists(dir.path() / "e"));
}

TEST(SimRealData, Dsi1BecomesATwoRobotDataset)
{
  // The copy in test/data: the test runs without ../shared.
  const fs::path data = fs::path(WMM_SOURCE_DIR) / "test" / "data" / "fingerprints";
  RealDataOptions o;
  o.name = "DSI1";
  o.data_directory = data.string();
  const SimulatedDataset converted = convertRealData(o);
  const GridWifiMap& grid = converted.dataset.grid_maps.at(0);
  EXPECT_GT(grid.scans.size(), 1369u / 2);
  EXPECT_LT(grid.scans.size(), 1369u);
  const AppearanceMap& camera = converted.dataset.appearance_maps.at(0);
  EXPECT_EQ(camera.vertices.size(), 348u);
  std::size_t inside = 0, covered = 0;
  for (const TruthVertex& t : converted.truth)
  {
    double nearest = 1e9;
    for (const GridScan& s : grid.scans) nearest = std::min(nearest, (s.position - t.world).norm());
    if (t.grid_map.empty())
      EXPECT_GT(nearest, o.inside_radius);
    else
    {
      // Within the radius of a record, or between the records of the grid robot's side.
      EXPECT_LE(nearest, o.coverage_radius);
      covered += nearest > o.inside_radius;
      ++inside;
    }
  }
  EXPECT_GT(covered, 0u);
  EXPECT_GT(inside, 50u);
  EXPECT_LT(inside, 300u);
  for (const AppearanceEdge& e : camera.edges)
  {
    EXPECT_EQ(e.target, e.source + 1);
    EXPECT_LT((converted.truth[e.source].world - converted.truth[e.target].world).norm(), 3.0);
  }
  EXPECT_GT(camera.edges.size(), 300u);
  for (const WifiReading& r : grid.scans.front().readings) EXPECT_EQ(r.bssid.rfind("AP", 0), 0u);
  TempDir dir("dsi1");
  writeSimulatedDataset(converted, dir.str());
  EXPECT_EQ(readDataset(dir.str()).appearance_maps.at(0).vertices.size(), 348u);
}

TEST(SimRealData, WithoutCoverageInsideIsWithinTheRadiusOfARecord)
{
  RealDataOptions o;
  o.name = "DSI1";
  o.data_directory = (fs::path(WMM_SOURCE_DIR) / "test" / "data" / "fingerprints").string();
  o.coverage_radius = 0.0;
  const SimulatedDataset converted = convertRealData(o);
  for (const TruthVertex& t : converted.truth)
  {
    double nearest = 1e9;
    for (const GridScan& s : converted.dataset.grid_maps.at(0).scans)
      nearest = std::min(nearest, (s.position - t.world).norm());
    EXPECT_EQ(!t.grid_map.empty(), nearest <= o.inside_radius) << "vertex " << t.id;
  }
  o.coverage_radius = -1.0;
  EXPECT_THROW(convertRealData(o), std::invalid_argument);
}

TEST(SimRealData, MissingDatabaseIsNamed)
{
  RealDataOptions o;
  o.name = "NOPE";
  o.data_directory = "/nonexistent";
  try
  {
    convertRealData(o);
    FAIL() << "a missing database was accepted";
  }
  catch (const InputError& e)
  {
    EXPECT_NE(std::string(e.what()).find("NOPE_train.csv.gz"), std::string::npos);
  }
}
