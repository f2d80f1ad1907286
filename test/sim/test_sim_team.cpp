// The simulated team: datasets, truth, frames, edges, defaults, bad options, `wmm gen`.
#include <gtest/gtest.h>

#include "../test_support.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/sim/rng.h"
#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/sim/world.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;
using namespace wifi_map_merge::sim;
using Eigen::Vector2d;

namespace
{
using test::readBytes;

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

TEST(SimTeam, SameSeedSameBytesOtherSeedOtherBytes)
{
  test::TempDir a("sim_seed_a"), b("sim_seed_b"), c("sim_seed_c");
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
    test::TempDir dir("sim_contract_" + world);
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
    for (const GridPoseTruth& p : team.data.grid_truth.at("a"))
      nearest = std::min(nearest, (p.world - t.world).norm());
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

TEST(SimCommand, GenWritesADatasetAndRefusesBadOptions)
{
  test::TempDir dir("sim_cli");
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
