// Teams of grid robots with a chosen overlap: the overlap asked is the overlap measured, 0 is
// none at all, each map has its own recorded random frame.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "wifi_map_merge/sim/grid_team.h"
#include "wifi_map_merge/sim/realdata.h"
#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/sim/true_grid.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge::sim;
using Eigen::Vector2d;

namespace
{
TeamOptions teamOf(int robots, double overlap, const std::string& world = "office")
{
  TeamOptions o;
  o.world = world;
  o.seed = 5;
  o.grid_scans = 400;
  o.vertices = 20;
  o.grid_robots = robots;
  o.grid_overlap = overlap;
  return o;
}

std::vector<Vector2d> worldScans(const SimulatedTeam& team, const std::string& map)
{
  std::vector<Vector2d> points;
  for (const GridPoseTruth& p : team.data.grid_truth.at(map)) points.push_back(p.world);
  return points;
}

/// The overlap counted the slow, obvious way (not through scanOverlap).
double bruteOverlap(const std::vector<Vector2d>& a, const std::vector<Vector2d>& b)
{
  const auto share = [](const std::vector<Vector2d>& from, const std::vector<Vector2d>& to)
  {
    double near = 0;
    for (const Vector2d& p : from)
    {
      double nearest = 1e9;
      for (const Vector2d& q : to) nearest = std::min(nearest, (p - q).norm());
      near += nearest <= 2.0;
    }
    return near / from.size();
  };
  return std::max(share(a, b), share(b, a));
}
}  // namespace

TEST(SimGridTeam, OverlapAndCutKnownAnswers)
{
  const std::vector<Vector2d> a = {{0, 0}, {1, 0}, {10, 0}, {20, 0}};
  const std::vector<Vector2d> b = {{2.5, 0}, {30, 0}};
  // a: only (1,0) is within 2 m of b (1/4); b: (2.5,0) is near (1,0) (1/2).
  EXPECT_DOUBLE_EQ(scanOverlap(a, b, 2.0), 0.5);
  EXPECT_DOUBLE_EQ(scanOverlap(a, {}, 2.0), 0.0);
  const Polyline line = {{0, 0}, {10, 0}, {10, 10}};
  const Polyline cut = cutPolyline(line, 5.0, 15.0);
  ASSERT_EQ(cut.size(), 3u);
  EXPECT_TRUE(cut[0].isApprox(Vector2d(5, 0)));
  EXPECT_TRUE(cut[1].isApprox(Vector2d(10, 0)));
  EXPECT_TRUE(cut[2].isApprox(Vector2d(10, 5)));
}

TEST(SimGridTeam, TwoRobotsHitTheAskedOverlap)
{
  for (const double asked : {0.05, 0.15, 0.30, 0.60})
  {
    const SimulatedTeam team = simulateTeam(teamOf(2, asked));
    ASSERT_EQ(team.data.dataset.grid_maps.size(), 2u);
    ASSERT_EQ(team.data.grid_overlaps.size(), 1u);
    const double measured = bruteOverlap(worldScans(team, "a"), worldScans(team, "b"));
    EXPECT_NEAR(team.data.grid_overlaps[0].overlap, measured, 1e-12);
    EXPECT_NEAR(measured, asked, 0.03) << "asked " << asked;
  }
}

TEST(SimGridTeam, ZeroOverlapHasNoScanWithinTwoMetresOfTheOther)
{
  for (const std::string world : {"office", "two_wing", "hall"})
  {
    const SimulatedTeam team = simulateTeam(teamOf(2, 0.0, world));
    const auto a = worldScans(team, "a"), b = worldScans(team, "b");
    double nearest = 1e9;
    for (const Vector2d& p : a)
      for (const Vector2d& q : b) nearest = std::min(nearest, (p - q).norm());
    EXPECT_GT(nearest, 2.0) << world;
    EXPECT_GT(a.size(), 100u);
  }
}

TEST(SimGridTeam, ThreeAndFourRobotsOverlapTheirNeighbours)
{
  for (const int robots : {3, 4})
  {
    const SimulatedTeam team = simulateTeam(teamOf(robots, 0.15, "two_wing"));
    ASSERT_EQ(team.data.dataset.grid_maps.size(), static_cast<std::size_t>(robots));
    for (int r = 0; r + 1 < robots; ++r)
    {
      const double measured = bruteOverlap(worldScans(team, gridTeamMapName(r)),
                                           worldScans(team, gridTeamMapName(r + 1)));
      EXPECT_NEAR(measured, 0.15, 0.03) << robots << " robots, pair " << r;
    }
  }
}

TEST(SimGridTeam, EachMapHasItsOwnRecordedRandomFrame)
{
  const SimulatedTeam team = simulateTeam(teamOf(3, 0.3));
  ASSERT_EQ(team.data.frames.size(), 3u);
  for (std::size_t m = 0; m < 3; ++m)
  {
    const MapFrame& frame = team.data.frames[m];
    EXPECT_GT(std::abs(frame.theta), 1e-3);
    for (std::size_t k = 0; k < m; ++k) EXPECT_NE(frame.theta, team.data.frames[k].theta);
    const auto& scans = team.data.dataset.grid_maps[m].scans;
    const auto& truth = team.data.grid_truth.at(frame.map);
    ASSERT_EQ(scans.size(), truth.size());
    for (std::size_t i = 0; i < scans.size(); i += 37)
      EXPECT_TRUE(scans[i].position.isApprox(frame.toMap(truth[i].world), 1e-9));
  }
  // The files carry the frames and the overlaps; every robot has its own true grid.
  const fs::path dir = fs::temp_directory_path() / ("wmm_grid_team_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  writeSimulatedDataset(team.data, dir.string());
  writeTrueGridMaps(team, dir.string());
  std::ifstream frames(dir / "truth" / "frames.csv"), overlaps(dir / "truth" / "grid_overlap.csv");
  std::string line;
  std::size_t frame_rows = 0, overlap_rows = 0;
  while (std::getline(frames, line)) ++frame_rows;
  while (std::getline(overlaps, line)) ++overlap_rows;
  EXPECT_EQ(frame_rows, 4u);
  EXPECT_EQ(overlap_rows, 4u);  // header + a-b, a-c, b-c
  for (const char* map : {"grid_a", "grid_b", "grid_c"})
    EXPECT_TRUE(fs::exists(dir / map / "map.pgm")) << map;
  fs::remove_all(dir);
}

TEST(SimGridTeam, DefaultTeamsAreUntouchedAndBadValuesNamed)
{
  EXPECT_TRUE(simulateTeam(teamOf(0, 0.15)).data.grid_overlaps.empty());
  for (const auto& [robots, overlap, word] :
       {std::make_tuple(5, 0.1, "grid-robots"), std::make_tuple(1, 0.1, "grid-robots"),
        std::make_tuple(2, 0.95, "grid-overlap")})
  {
    try
    {
      simulateTeam(teamOf(robots, overlap));
      ADD_FAILURE() << robots << " robots, overlap " << overlap << " accepted";
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  }
}

TEST(SimGridTeam, RealDataIsDealtBetweenRobotsWithTheAskedCommonArea)
{
  RealDataOptions o;
  o.name = "DSI1";
  o.data_directory = (fs::path(WMM_SOURCE_DIR) / "test" / "data" / "fingerprints").string();
  o.random_frames = true;
  const std::size_t alone = convertRealData(o).dataset.grid_maps.at(0).scans.size();
  for (const auto& [robots, asked] : {std::make_pair(2, 0.3), std::make_pair(2, 0.5),
                                      std::make_pair(3, 0.3), std::make_pair(2, 0.0)})
  {
    o.grid_robots = robots;
    o.common_area = asked;
    const SimulatedDataset data = convertRealData(o);
    ASSERT_EQ(data.dataset.grid_maps.size(), static_cast<std::size_t>(robots));
    ASSERT_EQ(data.frames.size(), static_cast<std::size_t>(robots));
    std::size_t records = 0;
    for (const auto& map : data.dataset.grid_maps) records += map.scans.size();
    EXPECT_EQ(records, alone) << "the grid part is dealt, not copied";
    EXPECT_NE(data.frames[0].theta, data.frames[1].theta);
    for (const GridOverlapTruth& g : data.grid_overlaps)
    {
      if (std::isnan(g.common_area)) continue;
      EXPECT_NEAR(g.common_area, asked, 0.06) << robots << " robots, " << g.map << "-" << g.other;
    }
    if (asked == 0.0)
    {
      EXPECT_LT(data.grid_overlaps.at(0).overlap, 0.2) << "only the boundary";
    }
  }
}
