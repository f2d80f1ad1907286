// `wmm align` on simulated two-wing teams whose grid maps share no ground: "no common ground"
// and no transform. These two have false signal matches at one small place; when 3 matches
// there were enough to try the headings on the grids (8bd5cbe), both got a transform 2.8 m off
// at confidence 0.87 and 0.89 (README, "Grid alignment").
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "../test_support.h"
#include "wifi_map_merge/core/grid_alignment.h"

using namespace wifi_map_merge;

TEST(AlignWifiCli, TwoWingTeamsThatShareNoGroundGetNoTransform)
{
  const std::string wmm = WMM_TOOL_PATH;
  for (const int seed : {7, 11})
  {
    const test::TempDir dir("align_wifi");
    auto [status, output] =
        test::runCommand(wmm + " gen --world two_wing --seed " + std::to_string(seed) +
                         " --grid-robots 2 --grid-overlap 0 --out " + dir.str());
    ASSERT_EQ(status, 0) << output;
    const std::string out = (dir.path() / "transforms.csv").string();
    std::tie(status, output) =
        test::runCommand(wmm + " align " + dir.str() + " --method wifi --out " + out);
    ASSERT_EQ(status, 0) << output;
    std::smatch matches;
    ASSERT_TRUE(std::regex_search(output, matches, std::regex("(\\d+) signal matches"))) << output;
    EXPECT_GT(std::stoi(matches[1]), 0) << "seed " << seed << ": no false match to refuse\n"
                                        << output;
    for (const MapTransform& row : readTransformsCsv(out))
      EXPECT_FALSE(row.aligned()) << "seed " << seed << ": map '" << row.map << "' put in '"
                                  << row.parent << "'\n"
                                  << output;
    EXPECT_NE(output.find("no common ground"), std::string::npos) << output;
  }
}
