// `wmm appearance` end to end: stamped images and a WiFi log in, an appearance folder out that
// the engine's reader accepts; bad input gives a non-zero status and no folder.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "wifi_map_merge/appearance/synthetic_scenes.h"
#include "wifi_map_merge/core/dataset_io.h"

namespace app = wifi_map_merge::appearance;
namespace fs = std::filesystem;

namespace
{
class OfflineCommand : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    root_ = fs::temp_directory_path() / ("wmm_app_cmd_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "images");
  }
  void TearDown() override { fs::remove_all(root_); }

  /// Six frames of one place named <stamp>.png (or listed in stamps.csv) and their WiFi.
  void writeInput(bool with_stamps_csv, const std::string& bad_rssi = "")
  {
    const auto frames = app::SyntheticWorld(71).sequence(6, 40.0);
    std::ofstream stamps;
    if (with_stamps_csv)
    {
      stamps.open(root_ / "images" / "stamps.csv");
      stamps << "file,stamp\n";
    }
    std::ofstream wifi(root_ / "wifi.csv");
    wifi << "stamp,bssid,rssi\n";
    for (std::size_t i = 0; i < frames.size(); ++i)
    {
      const std::string stamp = std::to_string(10 + i) + ".500";
      const std::string name =
          with_stamps_csv ? "frame_" + std::to_string(i) + ".png" : stamp + ".png";
      ASSERT_TRUE(cv::imwrite((root_ / "images" / name).string(), frames[i]));
      if (with_stamps_csv) stamps << name << "," << stamp << "\n";
      wifi << 10 + i << ".40,a4:2b:8c:01:02:03," << -50 - static_cast<int>(i) << "\n";
      wifi << 10 + i << ".40,a4:2b:8c:01:02:04," << (i == 3 && !bad_rssi.empty() ? bad_rssi : "-70")
           << "\n";
    }
  }

  int run(const std::string& extra = "")
  {
    const std::string command = std::string(WMM_TOOL_PATH) + " appearance --images " +
                                (root_ / "images").string() + " --wifi " +
                                (root_ / "wifi.csv").string() + " --out " + out().string() + " " +
                                extra + " > " + (root_ / "log.txt").string() + " 2>&1";
    return std::system(command.c_str());
  }

  std::string log() const
  {
    std::ifstream in(root_ / "log.txt");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

  fs::path out() const { return root_ / "appearance_cam"; }

  fs::path root_;
};
}  // namespace

TEST_F(OfflineCommand, WritesAFolderTheEngineReads)
{
  writeInput(false);
  ASSERT_EQ(run("--threshold 25"), 0) << log();
  const auto map = wifi_map_merge::readAppearanceMap(out().string(), "cam");
  ASSERT_EQ(map.vertices.size(), 6u);
  EXPECT_DOUBLE_EQ(map.vertices[0].stamp, 10.5);
  ASSERT_EQ(map.vertices[2].readings.size(), 2u);
  EXPECT_DOUBLE_EQ(map.vertices[2].readings[0].rssi, -52.0);
  EXPECT_GE(map.edges.size(), 5u);  // at least the consecutive frames
  for (const auto& edge : map.edges) EXPECT_GE(edge.weight, 25.0);
  for (int id = 0; id < 6; ++id)
    EXPECT_TRUE(fs::exists(out() / "images" / (std::to_string(id) + ".png"))) << id;
}

TEST_F(OfflineCommand, ReadsStampsCsv)
{
  writeInput(true);
  ASSERT_EQ(run("--image-format jpg"), 0) << log();
  const auto map = wifi_map_merge::readAppearanceMap(out().string(), "cam");
  ASSERT_EQ(map.vertices.size(), 6u);
  EXPECT_DOUBLE_EQ(map.vertices[5].stamp, 15.5);
  EXPECT_TRUE(fs::exists(out() / "images" / "5.jpg"));
}

TEST_F(OfflineCommand, BadRssiIsRefusedWithItsLineAndNothingIsWritten)
{
  writeInput(false, "nan");
  EXPECT_NE(run(), 0);
  EXPECT_NE(log().find("wifi.csv:9"), std::string::npos) << log();
  EXPECT_FALSE(fs::exists(out()));
}

TEST_F(OfflineCommand, OutputMustBeAnAppearanceFolder)
{
  writeInput(false);
  const std::string command = std::string(WMM_TOOL_PATH) + " appearance --images " +
                              (root_ / "images").string() + " --wifi " +
                              (root_ / "wifi.csv").string() + " --out " +
                              (root_ / "maps").string() + " > /dev/null 2>&1";
  EXPECT_NE(std::system(command.c_str()), 0);
  EXPECT_FALSE(fs::exists(root_ / "maps"));
}

TEST_F(OfflineCommand, BadOptionIsNamedAsTypedAndNothingIsWritten)
{
  writeInput(false);
  EXPECT_NE(run("--threshold 0"), 0);
  EXPECT_NE(log().find("--threshold must be >= 1"), std::string::npos) << log();
  EXPECT_NE(run("--candidates 8 --max-candidates 4"), 0);
  EXPECT_NE(log().find("--max-candidates must be >= candidates"), std::string::npos) << log();
  EXPECT_FALSE(fs::exists(out()));
}
