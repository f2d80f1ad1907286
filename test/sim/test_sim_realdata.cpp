// Two-robot datasets from the real fingerprint databases.
#include <gtest/gtest.h>

#include "../test_support.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/sim/realdata.h"
#include "wifi_map_merge/sim/team.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;
using namespace wifi_map_merge::sim;
using Eigen::Vector2d;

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
  test::TempDir dir("sim_dsi1");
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
