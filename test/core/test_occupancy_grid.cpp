// The core's map_server files (core/occupancy_grid.h): the PGM it writes and the PGMs other
// tools write (plain or binary, comments, 16 bits), and what it refuses.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../test_support.h"
#include "wifi_map_merge/core/occupancy_grid.h"

namespace
{
using namespace wifi_map_merge;

void writeFile(const std::filesystem::path& path, const std::string& bytes)
{
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

/// A map.yaml beside `image`, map_server's usual thresholds.
std::string writeYaml(const test::TempDir& dir, const std::string& image)
{
  const std::string path = dir.str() + "/map.yaml";
  writeFile(path, "image: " + image +
                      "\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\nnegate: 0\n"
                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  return path;
}

TEST(OccupancyGridFiles, WrittenPgmIsMapServersBinaryGreyAndReadsBack)
{
  OccupancyGrid grid;
  grid.width = 3;
  grid.height = 2;
  grid.resolution = 0.25;
  grid.origin = {0.5, -1.0};
  grid.cells = {0, 100, -1, 100, 0, 0};  // row 0 is the bottom row of the image
  test::TempDir dir("occupancy_grid_write");
  writeMapServerFiles(grid, dir.str());
  const std::string pgm = test::readBytes(dir.path() / "map.pgm");
  const std::string header = "P5\n3 2\n255\n";
  ASSERT_EQ(pgm.substr(0, header.size()), header);
  ASSERT_EQ(pgm.size(), header.size() + 6);
  // Top image row = grid row 1: occupied black (0), free white (254).
  EXPECT_EQ(static_cast<unsigned char>(pgm[header.size()]), mapServerPixel(100));
  EXPECT_EQ(static_cast<unsigned char>(pgm[header.size() + 1]), mapServerPixel(0));
  const OccupancyGrid back = readMapServerFiles(dir.str() + "/map.yaml");
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.cells, grid.cells);
}

TEST(OccupancyGridFiles, PlainPgmWithCommentsIsRead)
{
  test::TempDir dir("occupancy_grid_plain");
  // A GIMP-style comment, values spread over lines, no newline at the end.
  writeFile(dir.path() / "map.pgm",
            "P2\n# CREATOR: GIMP PNM Filter\n2 2\n# maxval next\n15\n0 15\n15 8");
  const OccupancyGrid grid = readMapServerFiles(writeYaml(dir, "map.pgm"));
  ASSERT_EQ(grid.width, 2);
  ASSERT_EQ(grid.height, 2);
  // Bottom image row first: 15 (white) -> free, 8 (about half) -> unknown; top: black, white.
  const std::vector<std::int8_t> expected = {0, -1, 100, 0};
  EXPECT_EQ(grid.cells, expected);
}

TEST(OccupancyGridFiles, SixteenBitPgmIsScaled)
{
  test::TempDir dir("occupancy_grid_16");
  std::string pgm = "P5\n2 1\n65535\n";
  pgm += std::string("\x00\x00\xff\xff", 4);  // black, white; big-endian
  writeFile(dir.path() / "map.pgm", pgm);
  const OccupancyGrid grid = readMapServerFiles(writeYaml(dir, "map.pgm"));
  const std::vector<std::int8_t> expected = {100, 0};
  EXPECT_EQ(grid.cells, expected);
}

TEST(OccupancyGridFiles, OtherImagesAndBrokenPgmsAreRefusedNamingTheFile)
{
  test::TempDir dir("occupancy_grid_bad");
  writeFile(dir.path() / "map.png", "\x89PNG\r\n\x1a\n");
  const auto refused = [&](const std::string& image, const std::string& words)
  {
    try
    {
      readMapServerFiles(writeYaml(dir, image));
      ADD_FAILURE() << image << " was read";
    }
    catch (const std::runtime_error& error)
    {
      const std::string what = error.what();
      EXPECT_NE(what.find(image), std::string::npos) << what;
      EXPECT_NE(what.find(words), std::string::npos) << what;
    }
  };
  refused("map.png", "only PGM maps are read");
  writeFile(dir.path() / "short.pgm", "P5\n4 4\n255\n\x01\x02");
  refused("short.pgm", "end early");
  writeFile(dir.path() / "size.pgm", "P5\n-4 4\n255\n");
  refused("size.pgm", "width '-4'");
  writeFile(dir.path() / "over.pgm", "P2\n1 1\n10\n11\n");
  refused("over.pgm", "value '11'");
  refused("missing.pgm", "cannot read");
}
}  // namespace
