// readSavedMap: a grid_<name>/ folder written by the core's writers read back for
// wifi_map_server, and bad folders refused with the file and the field named.
#include <gtest/gtest.h>

#include <fstream>

#include "../test_support.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/wifi_logger/saved_map.h"

namespace
{
using namespace wifi_map_merge;

void writeFolder(const std::string& directory)
{
  OccupancyGrid grid;
  grid.width = 4;
  grid.height = 3;
  grid.resolution = 0.5;
  grid.origin = Eigen::Vector2d(-1.0, 2.0);
  grid.cells = {0, 0, 100, -1, 0, 100, 0, -1, 100, 100, 0, 0};
  writeMapServerFiles(grid, directory);
  GridWifiMap wifi;
  wifi.name = "small";
  wifi.scans.push_back(
      {10.0, {0.5, 1.0}, {{"a4:2b:8c:01:02:03", -61}, {"a4:2b:8c:01:02:04", -70}}});
  wifi.scans.push_back({11.5, {0.7, 1.0}, {{"a4:2b:8c:01:02:03", -64}}});
  writeGridWifiCsv(wifi, directory + "/wifi.csv");
}

std::string errorOf(const std::string& directory)
{
  try
  {
    wifi_logger::readSavedMap(directory, "small", {});
  }
  catch (const std::exception& error)
  {
    return error.what();
  }
  return "";
}

TEST(SavedMap, ReadsTheGridAndTheWifiLogOfAFolder)
{
  test::TempDir dir("saved_map");
  const std::string folder = dir.str() + "/grid_small";
  writeFolder(folder);
  EXPECT_EQ(wifi_logger::mapNameOfFolder(folder), "small");
  EXPECT_EQ(wifi_logger::mapNameOfFolder(folder + "/"), "small");
  const auto saved = wifi_logger::readSavedMap(folder, "small", {});
  EXPECT_EQ(saved.grid.width, 4);
  EXPECT_EQ(saved.grid.height, 3);
  EXPECT_DOUBLE_EQ(saved.grid.resolution, 0.5);
  EXPECT_EQ(saved.grid.at(2, 0), 100);
  EXPECT_EQ(saved.grid.at(3, 0), -1);
  EXPECT_EQ(saved.grid.at(0, 0), 0);
  ASSERT_EQ(saved.snapshot.map.scans.size(), 2u);
  ASSERT_EQ(saved.scans.size(), 2u);
  EXPECT_EQ(saved.scans[0].access_points.size(), 2u);
  EXPECT_DOUBLE_EQ(saved.scans[1].access_points[0].rssi, -64.0);
  EXPECT_DOUBLE_EQ(saved.snapshot.map.scans[1].position.x(), 0.7);
  EXPECT_EQ(saved.snapshot.cluster_of.size(), 2u);
  EXPECT_FALSE(saved.snapshot.clusters.empty());
}

TEST(SavedMap, ABadFolderIsRefusedNamingTheFileAndTheField)
{
  test::TempDir dir("saved_map_bad");
  const std::string folder = dir.str() + "/grid_small";
  writeFolder(folder);
  {
    std::ofstream yaml(folder + "/map.yaml");
    yaml << "image: map.pgm\norigin: [0, 0, 0]\n";  // no resolution
  }
  std::string error = errorOf(folder);
  EXPECT_NE(error.find("map.yaml"), std::string::npos) << error;
  EXPECT_NE(error.find("resolution"), std::string::npos) << error;

  writeFolder(folder);
  {
    std::ofstream csv(folder + "/wifi.csv");
    csv << "stamp,x,y,bssid,rssi\n10.0,0.5,1.0,a4:2b:8c:01:02:03,3\n";
  }
  error = errorOf(folder);
  EXPECT_NE(error.find("wifi.csv:2"), std::string::npos) << error;
  EXPECT_NE(error.find("rssi"), std::string::npos) << error;

  error = errorOf(dir.str() + "/grid_missing");
  EXPECT_NE(error.find("grid_missing"), std::string::npos) << error;
}

}  // namespace
