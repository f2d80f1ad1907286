#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "wifi_map_merge/core/dataset_io.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;

namespace
{
class DatasetIoTest : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("wmm_io_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "grid_a");
    fs::create_directories(dir_ / "appearance_cam");
    write("grid_a/wifi.csv",
          "stamp,x,y,bssid,rssi\n1.0,0.5,1.5,a4:2b:8c:01:02:03,-61\n1.0,0.5,1.5,a4:2b:8c:01:02:04,-"
          "70\n"
          "2.0,1.0,1.5,a4:2b:8c:01:02:03,-65\n");
    write("appearance_cam/vertices.csv",
          "id,stamp,bssid,rssi\n17,40.1,a4:2b:8c:01:02:03,-70\n18,41.0,,\n");
    write("appearance_cam/edges.csv", "source,target,weight\n17,18,212\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write(const std::string& relative, const std::string& content)
  {
    std::ofstream(dir_ / relative) << content;
  }

  /// The message of the InputError that reading the dataset raises, or "" when none.
  std::string readError()
  {
    try
    {
      readDataset(dir_.string());
    }
    catch (const InputError& error)
    {
      return error.what();
    }
    return "";
  }

  fs::path dir_;
};
}  // namespace

TEST_F(DatasetIoTest, ReadsTheContractExample)
{
  const Dataset dataset = readDataset(dir_.string());
  ASSERT_EQ(dataset.grid_maps.size(), 1u);
  EXPECT_EQ(dataset.grid_maps[0].name, "a");
  ASSERT_EQ(dataset.grid_maps[0].scans.size(), 2u);
  EXPECT_EQ(dataset.grid_maps[0].scans[0].readings.size(), 2u);
  EXPECT_DOUBLE_EQ(dataset.grid_maps[0].scans[1].position.x(), 1.0);
  ASSERT_EQ(dataset.appearance_maps.size(), 1u);
  const AppearanceMap& cam = dataset.appearance_maps[0];
  ASSERT_EQ(cam.vertices.size(), 2u);
  EXPECT_TRUE(cam.vertices[1].readings.empty());
  ASSERT_EQ(cam.edges.size(), 1u);
  EXPECT_DOUBLE_EQ(cam.edges[0].weight, 212.0);
}

TEST_F(DatasetIoTest, WriteThenReadGivesTheSameDataset)
{
  const Dataset original = readDataset(dir_.string());
  const fs::path copy = dir_ / "copy";
  writeDataset(original, copy.string());
  const Dataset again = readDataset(copy.string());
  ASSERT_EQ(again.grid_maps[0].scans.size(), original.grid_maps[0].scans.size());
  EXPECT_EQ(again.appearance_maps[0].vertices.size(), original.appearance_maps[0].vertices.size());
  EXPECT_EQ(again.appearance_maps[0].edges.size(), 1u);
}

TEST_F(DatasetIoTest, RefusesAMissingColumnNamingFileAndLine)
{
  write("grid_a/wifi.csv", "stamp,x,bssid,rssi\n1.0,0.5,a4:2b:8c:01:02:03,-61\n");
  const std::string error = readError();
  EXPECT_NE(error.find("grid_a/wifi.csv:1"), std::string::npos) << error;
  EXPECT_NE(error.find("missing column 'y'"), std::string::npos) << error;
}

TEST_F(DatasetIoTest, RefusesNonNumericAndOutOfRangeValues)
{
  write("grid_a/wifi.csv", "stamp,x,y,bssid,rssi\n1.0,abc,1.5,a4:2b:8c:01:02:03,-61\n");
  EXPECT_NE(readError().find("wifi.csv:2: column 'x' is not a finite number"), std::string::npos);
  write("grid_a/wifi.csv", "stamp,x,y,bssid,rssi\n1.0,0,1.5,a4:2b:8c:01:02:03,12\n");
  EXPECT_NE(readError().find("outside [-120, 0]"), std::string::npos);
  write("grid_a/wifi.csv", "stamp,x,y,bssid,rssi\n1.0,0,1.5,a4:2b:8c:01:02:03,nan\n");
  EXPECT_NE(readError().find("not a finite number"), std::string::npos);
}

TEST_F(DatasetIoTest, RefusesEdgesToUnknownIdsAndDuplicates)
{
  write("appearance_cam/edges.csv", "source,target,weight\n17,99,5\n");
  EXPECT_NE(readError().find("edges.csv:2: edge target 99 is not a vertex id"), std::string::npos);
  write("appearance_cam/edges.csv", "source,target,weight\n17,18,5\n18,17,6\n");
  EXPECT_NE(readError().find("edges.csv:3: duplicated edge"), std::string::npos);
  write("appearance_cam/edges.csv", "source,target,weight\n17,18,0\n");
  EXPECT_NE(readError().find("weight must be > 0"), std::string::npos);
}

TEST_F(DatasetIoTest, RefusesABssidHeardTwiceInOneScanOrVertexAtItsSecondRow)
{
  const std::string ap = "a4:2b:8c:01:02:03";
  auto expectError = [&](const std::string& expected)
  { EXPECT_NE(readError().find(expected), std::string::npos) << readError(); };
  write("grid_a/wifi.csv", "stamp,x,y,bssid,rssi\n1.0,0,1," + ap + ",-61\n1.0,0,1," +
                               "a4:2b:8c:01:02:04,-62\n1.0,0,1," + ap + ",-63\n2.0,1,1," + ap +
                               ",-64\n");
  expectError("wifi.csv:4: bssid " + ap + " appears twice in scan 1.0");
  // The last scan is checked too, and the same bssid in two scans is no repeat.
  write("grid_a/wifi.csv", "stamp,x,y,bssid,rssi\n1.0,0,1," + ap + ",-61\n2.0,1,1," + ap +
                               ",-64\n2.0,1,1," + ap + ",-65\n");
  expectError("wifi.csv:4: bssid " + ap + " appears twice in scan 2.0");
  write("grid_a/wifi.csv", "stamp,x,y,bssid,rssi\n1.0,0,1," + ap + ",-61\n");
  write("appearance_cam/vertices.csv",
        "id,stamp,bssid,rssi\n17,40.1," + ap + ",-70\n17,40.1," + ap + ",-71\n18,41.0,,\n");
  expectError("vertices.csv:3: bssid " + ap + " appears twice in vertex 17");
}

TEST_F(DatasetIoTest, ReadsCrlfLinesALastLineWithoutEndAndLinesLongerThanABlock)
{
  // A line of 3 MB (the reader's block is 1 MB): a trailing column the contract ignores.
  const std::string long_tail(3u << 20, 'x');
  write("grid_a/wifi.csv",
        "stamp,x,y,bssid,rssi\r\n1.0,0,1,a4:2b:8c:01:02:03,-61\r\n"
        "2.0,1,1,a4:2b:8c:01:02:03,-62," +
            long_tail + "\n3.0,2,1,a4:2b:8c:01:02:04,-63");
  const Dataset dataset = readDataset(dir_.string());
  ASSERT_EQ(dataset.grid_maps[0].scans.size(), 3u);
  EXPECT_DOUBLE_EQ(dataset.grid_maps[0].scans[1].readings[0].rssi, -62.0);
  EXPECT_EQ(dataset.grid_maps[0].scans[2].readings[0].bssid, "a4:2b:8c:01:02:04");
  EXPECT_DOUBLE_EQ(dataset.grid_maps[0].scans[2].readings[0].rssi, -63.0);
}

// A WiFi log of 6 MB is read in two parts cut between scans; the scans and their errors must be
// those of a front-to-back read: every scan whole and in order, the line numbers the file's.
TEST_F(DatasetIoTest, ALargeWifiLogReadInTwoPartsGivesEveryScanWholeAndTheFilesLineNumbers)
{
  const int scans = 9000, per_scan = 17;
  auto bssid = [](int k)
  {
    char text[18];
    std::snprintf(text, sizeof text, "a4:2b:8c:00:%02x:%02x", k / 256, k % 256);
    return std::string(text);
  };
  auto log = [&](int bad_line)
  {
    std::string text = "stamp,x,y,bssid,rssi\n";
    int line = 1;
    for (int s = 0; s < scans; ++s)
      for (int k = 0; k < per_scan; ++k)
      {
        const bool bad = ++line == bad_line;
        text += std::to_string(s) + ".5," + std::to_string(s % 97) + ".25,-3.5," +
                bssid(s % 50 + k) + "," + (bad ? "+5" : std::to_string(-40 - (s + k) % 50)) + "\n";
      }
    return text;
  };
  write("grid_a/wifi.csv", log(0));
  ASSERT_GT(fs::file_size(dir_ / "grid_a/wifi.csv"), 4u << 20);
  const Dataset dataset = readDataset(dir_.string());
  const auto& read = dataset.grid_maps[0].scans;
  ASSERT_EQ(read.size(), static_cast<std::size_t>(scans));
  for (int s = 0; s < scans; ++s)
  {
    ASSERT_EQ(read[s].readings.size(), static_cast<std::size_t>(per_scan)) << "scan " << s;
    EXPECT_DOUBLE_EQ(read[s].stamp, s + 0.5);
    EXPECT_DOUBLE_EQ(read[s].position.x(), s % 97 + 0.25);
    EXPECT_EQ(read[s].readings[per_scan - 1].bssid, bssid(s % 50 + per_scan - 1));
    EXPECT_DOUBLE_EQ(read[s].readings[0].rssi, -40 - s % 50);
  }
  // Packed, as merging reads it: the same scans (its two parts' access points numbered as one).
  const PackedDataset packed = readPackedDataset(dir_.string());
  ASSERT_EQ(packed.grid_maps.size(), 1u);
  EXPECT_EQ(packed.grid_maps[0].name(), "a");
  ASSERT_EQ(packed.grid_maps[0].size(), read.size());
  EXPECT_TRUE(packed.grid_maps[0].sameFirstScans(dataset.grid_maps[0], read.size()));
  // An error in the second part names its line in the file, in the first part its own line.
  for (const int bad_line : {2 + per_scan * (scans - 3) + 4, 2 + per_scan * 10 + 1})
  {
    write("grid_a/wifi.csv", log(bad_line));
    EXPECT_NE(readError().find("wifi.csv:" + std::to_string(bad_line) + ": rssi +5 is outside"),
              std::string::npos)
        << readError();
  }
}

TEST_F(DatasetIoTest, RefusesMalformedIdsAndBssids)
{
  write("appearance_cam/vertices.csv", "id,stamp,bssid,rssi\n-3,1,a4:2b:8c:01:02:03,-70\n");
  EXPECT_NE(readError().find("not a non-negative integer id"), std::string::npos);
  write("appearance_cam/vertices.csv", "id,stamp,bssid,rssi\n3,1,A4:2B:8C:01:02:0G!,-70\n");
  EXPECT_NE(readError().find("bssid"), std::string::npos);
}

TEST_F(DatasetIoTest, MergedCsvIsWrittenWholeAndReadBack)
{
  std::vector<VertexPlacement> placements(2);
  placements[0].appearance_map = "cam";
  placements[0].id = 17;
  placements[0].grid_map = "a";
  placements[0].position = {3.41, -0.98};
  placements[1].appearance_map = "cam";
  placements[1].id = 18;
  const std::string path = (dir_ / "merged.csv").string();
  writeMergedCsv(placements, path, false);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const auto again = readMergedCsv(path);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again[0].grid_map, "a");
  EXPECT_NEAR(again[0].position.y(), -0.98, 1e-9);
  EXPECT_FALSE(again[1].placed());
}
