// Known answers for the merged grid (core/grid_composition.h): placement by a known pose,
// unknown never overwriting known, a 90 degree rotation, log-odds fusion, coarser output.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "wifi_map_merge/core/grid_composition.h"

using namespace wifi_map_merge;

namespace
{
OccupancyGrid filled(const std::string& name, int width, int height, double resolution,
                     std::int8_t value)
{
  OccupancyGrid g;
  g.name = name;
  g.width = width;
  g.height = height;
  g.resolution = resolution;
  g.cells.assign(static_cast<std::size_t>(width) * height, value);
  return g;
}

void set(OccupancyGrid& g, int col, int row, std::int8_t value)
{
  g.cells[static_cast<std::size_t>(row) * g.width + col] = value;
}

int count(const OccupancyGrid& g, std::int8_t value)
{
  return static_cast<int>(std::count(g.cells.begin(), g.cells.end(), value));
}
}  // namespace

TEST(GridCompositionTest, TwoGridsOffsetByAKnownPose)
{
  // a: 10 x 10 free cells of 0.1 m, one wall cell at (2, 3). b: 5 x 5, wall at (0, 0), its
  // frame 1.2 m right and 0.5 m up of a's.
  OccupancyGrid a = filled("a", 10, 10, 0.1, 0);
  set(a, 2, 3, 100);
  OccupancyGrid b = filled("b", 5, 5, 0.1, 0);
  set(b, 0, 0, 100);
  const OccupancyGrid m = composeGrids({{&a, Pose2D{}}, {&b, Pose2D{1.2, 0.5, 0.0}}});
  ASSERT_EQ(m.check(), "");
  EXPECT_NEAR(m.resolution, 0.1, 1e-12);
  EXPECT_NEAR(m.origin.x(), 0.0, 1e-9);
  EXPECT_NEAR(m.origin.y(), 0.0, 1e-9);
  EXPECT_EQ(m.width, 17);  // 0 .. 1.7 m
  EXPECT_EQ(m.height, 10);
  EXPECT_EQ(m.at(2, 3), 100);
  EXPECT_EQ(m.at(12, 5), 100);  // b's (0, 0)
  EXPECT_EQ(count(m, 100), 2);
  EXPECT_EQ(m.at(0, 0), 0);
  EXPECT_EQ(m.at(16, 9), 0);   // b's (4, 4)
  EXPECT_EQ(m.at(16, 0), -1);  // below b, right of a: nobody saw it
  EXPECT_EQ(m.at(10, 7), -1);  // the 0.2 m gap between a and b
  EXPECT_EQ(count(m, -1), 7 * 5 + 2 * 5);
  EXPECT_EQ(m.frame, "merged_map");
}

TEST(GridCompositionTest, UnknownCellsNeverOverwriteKnownOnes)
{
  OccupancyGrid known = filled("known", 6, 6, 0.1, 0);
  set(known, 1, 1, 100);
  set(known, 4, 2, 70);
  OccupancyGrid unknown = filled("unknown", 6, 6, 0.1, -1);
  // The unknown grid drawn last, over the same cells, in either order.
  for (const bool unknown_last : {true, false})
  {
    const std::vector<PlacedGrid> inputs =
        unknown_last ? std::vector<PlacedGrid>{{&known, {}}, {&unknown, {}}}
                     : std::vector<PlacedGrid>{{&unknown, {}}, {&known, {}}};
    const OccupancyGrid m = composeGrids(inputs);
    ASSERT_EQ(m.width, 6);
    ASSERT_EQ(m.height, 6);
    EXPECT_EQ(m.cells, known.cells);
  }
}

TEST(GridCompositionTest, RotationByNinetyDegrees)
{
  // 4 x 2 cells of 1 m; the wall at (3, 0), the far end along the grid's x. A quarter turn
  // puts the grid's x along the merged y: 2 wide, 4 high, the wall at the top right.
  OccupancyGrid g = filled("g", 4, 2, 1.0, 0);
  set(g, 3, 0, 100);
  const OccupancyGrid m = composeGrids({{&g, Pose2D{0.0, 0.0, M_PI / 2}}});
  ASSERT_EQ(m.width, 2);
  ASSERT_EQ(m.height, 4);
  EXPECT_NEAR(m.origin.x(), -2.0, 1e-9);
  EXPECT_NEAR(m.origin.y(), 0.0, 1e-9);
  // The grid's (col, row) centre (c + 0.5, r + 0.5) turns to (-(r + 0.5), c + 0.5).
  EXPECT_EQ(m.at(1, 3), 100);
  EXPECT_EQ(count(m, 100), 1);
  EXPECT_EQ(count(m, -1), 0);
}

TEST(GridCompositionTest, TheGridsOwnOriginYawTurnsItToo)
{
  // The same quarter turn given as the grid's origin yaw instead of its pose.
  OccupancyGrid g = filled("g", 4, 2, 1.0, 0);
  set(g, 3, 0, 100);
  g.origin_yaw = M_PI / 2;
  const OccupancyGrid m = composeGrids({{&g, Pose2D{}}});
  ASSERT_EQ(m.width, 2);
  ASSERT_EQ(m.height, 4);
  EXPECT_EQ(m.at(1, 3), 100);
}

TEST(GridCompositionTest, EvidenceCombinesAsLogOdds)
{
  OccupancyGrid a = filled("a", 3, 1, 1.0, 70);
  OccupancyGrid b = filled("b", 3, 1, 1.0, 70);
  set(b, 1, 0, 30);   // disagreement of equal strength: even
  set(b, 2, 0, 100);  // certain against unsure: certain
  const OccupancyGrid m = composeGrids({{&a, {}}, {&b, {}}});
  // 0.7 and 0.7: odds (7/3)^2, p = 49 / 58.
  EXPECT_EQ(m.at(0, 0), std::lround(100.0 * 49.0 / 58.0));
  EXPECT_EQ(m.at(1, 0), 50);
  EXPECT_EQ(m.at(2, 0), 100);
  // A free cell against an occupied one: neither wins.
  OccupancyGrid free_grid = filled("f", 1, 1, 1.0, 0), wall = filled("w", 1, 1, 1.0, 100);
  EXPECT_EQ(composeGrids({{&free_grid, {}}, {&wall, {}}}).at(0, 0), 50);
}

TEST(GridCompositionTest, CoarserOutputAveragesOneGridsCells)
{
  // 4 x 4 cells of 0.05 m into 0.1 m: each output cell sees 2 x 2 of them as one observation.
  OccupancyGrid g = filled("g", 4, 4, 0.05, -1);
  set(g, 0, 0, 100);  // lower-left output cell: one wall, three unknown -> wall
  set(g, 2, 0, 70);   // lower-right: 70 and 30 -> even
  set(g, 3, 0, 30);
  CompositionOptions options;
  options.resolution = 0.1;
  const OccupancyGrid m = composeGrids({{&g, {}}}, options);
  ASSERT_EQ(m.width, 2);
  ASSERT_EQ(m.height, 2);
  EXPECT_EQ(m.at(0, 0), 100);
  EXPECT_EQ(m.at(1, 0), 50);
  EXPECT_EQ(m.at(0, 1), -1);
  EXPECT_EQ(m.at(1, 1), -1);
}

TEST(GridCompositionTest, BadInputIsRefusedNamingTheGrid)
{
  OccupancyGrid bad = filled("broken", 2, 2, 0.1, 0);
  bad.cells.pop_back();
  try
  {
    composeGrids({{&bad, {}}});
    FAIL() << "a grid with too few cells was composed";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("'broken'"), std::string::npos) << e.what();
  }
  OccupancyGrid good = filled("good", 2, 2, 0.1, 0);
  CompositionOptions negative;
  negative.resolution = -1.0;
  EXPECT_THROW(composeGrids({{&good, {}}}, negative), std::invalid_argument);
  EXPECT_THROW(composeGrids({{nullptr, {}}}), std::invalid_argument);
  EXPECT_THROW(composeGrids({{&good, {}}, {&good, Pose2D{1e6, 1e6, 0.0}}}), std::invalid_argument);
  EXPECT_THROW(composeGrids({{&good, Pose2D{NAN, 0.0, 0.0}}}), std::invalid_argument);
  EXPECT_EQ(composeGrids({}).width, 0);
}
