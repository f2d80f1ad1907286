// writeMapFiles: grid_mapper's nav_msgs grid written through the core's one map writer and read
// back by the core's one reader, cell by cell (trinary), with its origin.
#include <gtest/gtest.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "../test_support.h"
#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/grid_mapper/map_files.h"

namespace
{
using namespace wifi_map_merge;

TEST(MapFiles, TheGridMappersGridReadsBackThroughTheCoresReader)
{
  nav_msgs::OccupancyGrid msg;
  msg.info.width = 5;
  msg.info.height = 2;
  msg.info.resolution = 0.05f;
  msg.info.origin.position.x = -3.25;
  msg.info.origin.position.y = 1.5;
  tf2::Quaternion q;
  q.setRPY(0, 0, 0.25);
  msg.info.origin.orientation = tf2::toMsg(q);
  msg.data = {-1, 0, 19, 20, 64, 65, 100, 50, 0, -1};
  test::TempDir dir("map_files");
  grid_mapper::writeMapFiles(msg, dir.str() + "/grid_a", "a");
  const OccupancyGrid back = readMapServerFiles(dir.str() + "/grid_a/map.yaml", "a");
  ASSERT_EQ(back.width, 5);
  ASSERT_EQ(back.height, 2);
  EXPECT_NEAR(back.resolution, 0.05, 1e-7);
  EXPECT_NEAR(back.origin.x(), -3.25, 1e-9);
  EXPECT_NEAR(back.origin.y(), 1.5, 1e-9);
  EXPECT_NEAR(back.origin_yaw, 0.25, 1e-9);
  // map_server trinary: >= 65 occupied, <= 19.6 free, anything else (and -1) unknown.
  const std::vector<std::int8_t> expected = {-1, 0, 0, -1, -1, 100, 100, -1, 0, -1};
  EXPECT_EQ(back.cells, expected);
}

TEST(MapFiles, ABrokenGridIsRefusedNamingTheMap)
{
  nav_msgs::OccupancyGrid msg;
  msg.info.width = 3;
  msg.info.height = 3;
  msg.info.resolution = 0.05f;
  msg.data = {0, 0};
  test::TempDir dir("map_files_bad");
  try
  {
    grid_mapper::writeMapFiles(msg, dir.str(), "lab");
    FAIL() << "a 3x3 grid with 2 cells was written";
  }
  catch (const std::runtime_error& error)
  {
    EXPECT_NE(std::string(error.what()).find("'lab'"), std::string::npos) << error.what();
  }
}

}  // namespace
