#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "wifi_map_merge/merger/map_output.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;

namespace
{
GridImage grid3x2()
{
  GridImage g;
  g.name = "a";
  g.width = 3;
  g.height = 2;
  g.resolution = 0.5;
  g.origin = {-1.0, 2.0};
  g.cells = {0,  100, -1,   // row 0: the bottom row (smallest y)
             50, 19,  65};  // row 1
  return g;
}

std::string slurp(const fs::path& path)
{
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

class MapOutputTest : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("wmm_map_output_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

VertexPlacement placed(const std::string& map, VertexId id, const std::string& grid, double x,
                       double y)
{
  VertexPlacement p;
  p.appearance_map = map;
  p.id = id;
  p.grid_map = grid;
  p.position = {x, y};
  p.overlap_confidence = 0.9;
  p.position_sigma = 0.3;
  return p;
}
}  // namespace

TEST_F(MapOutputTest, MapServerFilesAreTrinaryWithTheTopRowFirst)
{
  writeMapServerFiles(grid3x2(), (dir_ / "grid_a").string());
  const cv::Mat image = cv::imread((dir_ / "grid_a" / "map.pgm").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(image.rows, 2);
  ASSERT_EQ(image.cols, 3);
  ASSERT_EQ(image.type(), CV_8UC1);
  // Image row 0 is grid row 1: 50 (between thresholds: grey), 19 (free), 65 (occupied).
  EXPECT_EQ(image.at<std::uint8_t>(0, 0), 205);
  EXPECT_EQ(image.at<std::uint8_t>(0, 1), 254);
  EXPECT_EQ(image.at<std::uint8_t>(0, 2), 0);
  EXPECT_EQ(image.at<std::uint8_t>(1, 0), 254);
  EXPECT_EQ(image.at<std::uint8_t>(1, 1), 0);
  EXPECT_EQ(image.at<std::uint8_t>(1, 2), 205);
  const std::string yaml = slurp(dir_ / "grid_a" / "map.yaml");
  EXPECT_NE(yaml.find("image: map.pgm"), std::string::npos);
  EXPECT_NE(yaml.find("resolution: 0.5"), std::string::npos);
  EXPECT_NE(yaml.find("origin: [-1, 2, 0]"), std::string::npos);
  EXPECT_NE(yaml.find("occupied_thresh: 0.65"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "grid_a" / "map.tmp.pgm"));
}

TEST_F(MapOutputTest, BadGridsAreRefusedNamingTheProblem)
{
  GridImage g = grid3x2();
  EXPECT_EQ(g.check(), "");
  g.cells.pop_back();
  EXPECT_NE(g.check().find("5 cells for a 3x2 grid"), std::string::npos) << g.check();
  g = grid3x2();
  g.cells[4] = 101;
  EXPECT_NE(g.check().find("cell 4 has value 101"), std::string::npos) << g.check();
  g = grid3x2();
  g.resolution = 0.0;
  EXPECT_NE(g.check().find("resolution"), std::string::npos);
  EXPECT_THROW(writeMapServerFiles(g, (dir_ / "bad").string()), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "map.yaml"));
}

TEST(PoseTest, AppliesRotationThenTranslation)
{
  const Eigen::Vector2d p = Pose2{1.0, 2.0, M_PI / 2}.apply({1.0, 0.0});
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
}

TEST_F(MapOutputTest, GraphMlHasEveryVertexAndOnlyEdgesBetweenThem)
{
  const std::vector<VertexPlacement> placements = {placed("cam", 1, "a", 1.5, -2.0),
                                                   placed("cam", 2, "", 0, 0)};
  writeGraphMl(placements, {{"cam", {{1, 2, 12.0}, {2, 9, 3.0}}}},
               (dir_ / "merged.graphml").string());
  const std::string xml = slurp(dir_ / "merged.graphml");
  EXPECT_NE(xml.find("<node id=\"cam/1\">"), std::string::npos);
  EXPECT_NE(xml.find("<data key=\"x\">1.5</data><data key=\"y\">-2</data>"), std::string::npos);
  EXPECT_NE(
      xml.find(
          "<node id=\"cam/2\"><data key=\"appearance_map\">cam</data><data key=\"vertex\">2</data>"
          "<data key=\"grid_map\"></data><data key=\"confidence\">"),
      std::string::npos);
  EXPECT_NE(
      xml.find("<edge source=\"cam/1\" target=\"cam/2\"><data key=\"weight\">12</data></edge>"),
      std::string::npos);
  EXPECT_EQ(xml.find("cam/9"), std::string::npos);  // its other end is unknown
}

TEST_F(MapOutputTest, PngShowsGridAndVerticesInTheirColour)
{
  GridImage g;
  g.name = "a";
  g.width = 40;
  g.height = 40;
  g.resolution = 0.1;  // 4 x 4 m from (0, 0)
  g.cells.assign(1600, 0);
  const std::vector<VertexPlacement> placements = {placed("cam", 1, "a", 2.0, 2.0),
                                                   placed("cam", 2, "", 0, 0)};
  const std::string path = (dir_ / "merged.png").string();
  renderMergedPng({g}, {{g.name, Pose2{}}}, placements, {}, path, 20.0);
  const cv::Mat image = cv::imread(path);
  ASSERT_FALSE(image.empty());
  // 1 m margins: 6 m wide; 6 m high plus the row of the vertex outside every map.
  EXPECT_EQ(image.cols, 120);
  EXPECT_GT(image.rows, 120);
  const Eigen::Vector3d c = mapColour(0);
  const cv::Vec3b at = image.at<cv::Vec3b>(60, 60);  // (2, 2) m: 1 m margin + 2 m at 20 px/m
  EXPECT_NEAR(at[2], 255 * c.x(), 2);
  EXPECT_NEAR(at[1], 255 * c.y(), 2);
  EXPECT_NEAR(at[0], 255 * c.z(), 2);
  EXPECT_EQ(image.at<cv::Vec3b>(30, 30),
            cv::Vec3b(254, 254, 254));  // a free cell, away from the vertex
  EXPECT_EQ(image.at<cv::Vec3b>(5, 5), cv::Vec3b(255, 255, 255));  // margin
}
