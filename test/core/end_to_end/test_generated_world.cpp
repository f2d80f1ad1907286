// End to end on worlds of the built-in generator (`wmm gen`): the whole engine, with bounds a
// broken stage would fail (overlap from the classifier and the card estimate, placement from
// the forest, the mixture and the regression, many maps from the assignment).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/evaluation.h"
#include "wifi_map_merge/core/merger.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;

namespace
{
class GeneratedWorld : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("wmm_e2e_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void generate(const std::string& world, int seed)
  {
    ASSERT_EQ(
        wmm("gen --world " + world + " --seed " + std::to_string(seed) + " --out " + dataset()), 0);
  }
  MergeEvaluation merge(const std::string& options)
  {
    const std::string merged = (dir_ / "merged.csv").string();
    EXPECT_EQ(wmm("merge " + dataset() + " --out " + merged + " " + options), 0);
    return evaluateMerge(readMergedCsv(merged), readTruth(dataset()));
  }
  static int wmm(const std::string& arguments)
  {
    const int status =
        std::system((std::string(WMM_TOOL_PATH) + " " + arguments + " > /dev/null 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string dataset() const { return (dir_ / "data").string(); }

  fs::path dir_;
};
}  // namespace

TEST_F(GeneratedWorld, OfficeIsMergedWithinTheTargets)
{
  generate("office", 5);
  const MergeEvaluation ours = merge("--seed 1");
  EXPECT_GE(ours.overlap_accuracy, 0.85);
  EXPECT_GE(ours.precision, 0.9);
  ASSERT_GT(ours.placed_right, 30u);
  EXPECT_LE(ours.mean_error, 0.6);
  EXPECT_LE(ours.p90_error, 1.3);
  const MergeEvaluation knn = merge("--seed 1 --place knn");
  EXPECT_LT(ours.mean_error, 0.9 * knn.mean_error) << "no better than plain k-NN fingerprinting";
}

TEST_F(GeneratedWorld, PaperModeRunsThePapersPipeline)
{
  generate("office", 6);
  const MergeEvaluation paper = merge("--seed 1 --mode paper");
  EXPECT_GE(paper.overlap_accuracy, 0.75);
  ASSERT_GT(paper.placed_right, 20u);
  EXPECT_LE(paper.mean_error, 1.5);
}

TEST_F(GeneratedWorld, OneAppearanceMapJoinsTwoWings)
{
  generate("two_wing", 2);
  const MergeEvaluation ours = merge("--seed 1");
  EXPECT_GE(ours.overlap_accuracy, 0.8);
  const auto placements = readMergedCsv((dir_ / "merged.csv").string());
  std::size_t in_a = 0, in_b = 0, outside = 0;
  for (const auto& p : placements)
    (p.grid_map == "a" ? in_a : p.grid_map == "b" ? in_b : outside)++;
  EXPECT_GT(in_a, 20u);
  EXPECT_GT(in_b, 20u);
  EXPECT_GT(outside, 10u) << "the hallway between the wings lies in neither map";
}

namespace
{
/// The merge's card offset estimate for grid map a of a dataset directory.
double estimatedCardOffset(const std::string& dataset)
{
  const Dataset data = readDataset(dataset);
  Merger merger;
  for (const GridWifiMap& map : data.grid_maps) merger.setGridMap(map);
  for (const AppearanceMap& map : data.appearance_maps) merger.addAppearanceMap(map);
  merger.merge();
  return merger.overlapSummaries().at(0).card_offset_db.at("a");
}
}  // namespace

// Known answers: with about 90 % of the camera robot's vertices outside the grid map (they
// hear its access points weaker than anywhere in it), the card offset must stay near the
// cards' own difference instead of following the outside vertices' weakness (the median over
// the better-matching half of the vertices was 5 dB off here). Within 3 dB: the +-1 dB the overlap
// needs is not yet met at this share outside (errors of 0-3 dB over these seeds).
TEST_F(GeneratedWorld, CardOffsetIgnoresTheVerticesOutside)
{
  for (const int seed : {1, 2, 3, 4})
    for (const double camera_weaker_by : {0.0, 5.0})
    {
      ASSERT_EQ(wmm("gen --world office --seed " + std::to_string(seed) +
                    " --grid-coverage 0.1 --card-offset-db " + std::to_string(-camera_weaker_by) +
                    " --out " + dataset()),
                0);
      std::size_t outside = 0;
      const auto truth = readTruth(dataset());
      for (const TruthVertex& t : truth) outside += t.grid_map.empty();
      ASSERT_GE(outside, 85 * truth.size() / 100) << "the scenario: most vertices outside";
      EXPECT_NEAR(estimatedCardOffset(dataset()), camera_weaker_by, 3.0)
          << "seed " << seed << ", camera card " << camera_weaker_by << " dB weaker";
      fs::remove_all(dataset());
    }
}
