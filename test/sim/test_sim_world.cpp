// The simulated building: walls, doors, routes, the committed floor plans, the survey.
#include <gtest/gtest.h>

#include "../test_support.h"

#include <filesystem>
#include <set>

#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/sim/world.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;
using namespace wifi_map_merge::sim;
using Eigen::Vector2d;

using test::readBytes;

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
  test::TempDir dir("sim_maps");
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
