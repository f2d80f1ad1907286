// `wmm align --method features` as a user runs it: a grid map that is another one moved by a
// known offset is found there; a missing map.yaml or an unknown method is refused, named.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "../test_support.h"
#include "wifi_map_merge/core/grid_alignment.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;

namespace
{
std::pair<int, std::string> run(const std::string& arguments)
{
  return test::runCommand(std::string(WMM_TOOL_PATH) + " " + arguments);
}

class AlignFeaturesCli : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("wmm_align_features_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    const auto [status, output] =
        run("gen --world office --seed 2 --grid-scans 300 --vertices 10 --grid-robots 2 "
            "--grid-overlap 0.3 --out " +
            dir_.string());
    ASSERT_EQ(status, 0) << output;
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};
}  // namespace

TEST_F(AlignFeaturesCli, FindsAGridMovedByAKnownOffset)
{
  // grid_b := grid_a with its origin moved by (3, -2): b's frame is at (-3, 2) in a's.
  std::ifstream in(dir_ / "grid_a" / "map.yaml");
  std::ostringstream yaml;
  std::string line;
  while (std::getline(in, line))
  {
    double x = 0, y = 0, yaw = 0;
    if (std::sscanf(line.c_str(), "origin: [%lf, %lf, %lf]", &x, &y, &yaw) == 3)
      yaml << "origin: [" << x + 3.0 << ", " << y - 2.0 << ", " << yaw << "]\n";
    else
      yaml << line << "\n";
  }
  std::ofstream(dir_ / "grid_b" / "map.yaml") << yaml.str();
  fs::copy_file(dir_ / "grid_a" / "map.pgm", dir_ / "grid_b" / "map.pgm",
                fs::copy_options::overwrite_existing);
  const fs::path out = dir_ / "transforms.csv";
  const auto [status, output] =
      run("align " + dir_.string() + " --method features --out " + out.string());
  ASSERT_EQ(status, 0) << output;
  const auto rows = readTransformsCsv(out.string());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].map, "b");
  ASSERT_EQ(rows[0].parent, "a") << output;
  EXPECT_NEAR(rows[0].pose.x, -3.0, 0.05);
  EXPECT_NEAR(rows[0].pose.y, 2.0, 0.05);
  EXPECT_NEAR(rows[0].pose.yaw, 0.0, 0.005);
}

TEST_F(AlignFeaturesCli, RefusesAMissingGridOrMethodNamingIt)
{
  const fs::path out = dir_ / "transforms.csv";
  auto [status, output] = run("align " + dir_.string() + " --method sift --out " + out.string());
  EXPECT_NE(status, 0);
  EXPECT_NE(output.find("--method"), std::string::npos) << output;
  fs::remove(dir_ / "grid_b" / "map.yaml");
  std::tie(status, output) =
      run("align " + dir_.string() + " --method features --out " + out.string());
  EXPECT_NE(status, 0);
  EXPECT_NE(output.find("grid_b/map.yaml"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out));
}
