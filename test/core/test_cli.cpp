// `wmm merge` and `wmm eval` as a user runs them: bad input of each kind is refused with the
// file, the line and the reason, a non-zero exit and no result file; good input merges.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "../test_support.h"
#include "synthetic_radio.h"
#include "wifi_map_merge/core/dataset_io.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;

namespace
{
struct CommandRun
{
  int status = -1;
  std::string output;  ///< stdout and stderr
};

CommandRun run(const std::string& arguments)
{
  CommandRun result;
  std::tie(result.status, result.output) =
      test::runCommand(std::string(WMM_TOOL_PATH) + " " + arguments);
  return result;
}

class WmmCli : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("wmm_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    test::SyntheticRadio radio(-5, 45, -5, 8, 5.0, 3);
    Dataset dataset;
    dataset.grid_maps.push_back(radio.gridMap("a", 0, 20, 0, 3));
    auto points = test::segment({2, 1}, {18, 1}, 20);
    const auto outside = test::segment({32, 1}, {42, 1}, 10);
    points.insert(points.end(), outside.begin(), outside.end());
    dataset.appearance_maps.push_back(radio.chain("cam", points));
    writeDataset(dataset, dir_.string());
    std::vector<TruthVertex> truth;
    for (std::size_t i = 0; i < points.size(); ++i)
      truth.push_back({"cam", i, i < 20 ? "a" : "", points[i], points[i]});
    writeTruth(truth, dir_.string());
  }
  void TearDown() override { fs::remove_all(dir_); }

  void overwrite(const std::string& relative, const std::string& content)
  {
    std::ofstream(dir_ / relative) << content;
  }
  std::string merged() const { return (dir_ / "merged.csv").string(); }
  CommandRun merge() const
  {
    return run("merge " + dir_.string() + " --out " + merged() + " --trees 30");
  }

  fs::path dir_;
};
}  // namespace

TEST_F(WmmCli, MergesAndEvaluatesAGoodDataset)
{
  const CommandRun merged_run = merge();
  ASSERT_EQ(merged_run.status, 0) << merged_run.output;
  ASSERT_TRUE(fs::exists(merged()));
  const CommandRun eval = run("eval " + dir_.string() + " " + merged());
  ASSERT_EQ(eval.status, 0) << eval.output;
  EXPECT_NE(eval.output.find("overlap_accuracy: "), std::string::npos);
  const auto placements = readMergedCsv(merged());
  EXPECT_EQ(placements.size(), 30u);
}

TEST_F(WmmCli, RefusesABadRssiNamingFileAndLine)
{
  overwrite(
      "grid_a/wifi.csv",
      "stamp,x,y,bssid,rssi\n1.0,0,0,02:00:00:00:00:01,-50\n2.0,1,0,02:00:00:00:00:01,loud\n");
  const CommandRun r = merge();
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("grid_a/wifi.csv:3"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(merged()));
}

TEST_F(WmmCli, RefusesAMissingHeaderColumn)
{
  overwrite("appearance_cam/vertices.csv", "id,stamp,bssid\n0,1.0,02:00:00:00:00:01\n");
  const CommandRun r = merge();
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("vertices.csv:1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(merged()));
}

TEST_F(WmmCli, RefusesAnEdgeToAnUnknownVertex)
{
  std::ofstream(dir_ / "appearance_cam/edges.csv", std::ios::app) << "0,999,10\n";
  const CommandRun r = merge();
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("edges.csv"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("999"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(merged()));
}

TEST_F(WmmCli, RefusesADatasetWithoutGridMaps)
{
  fs::remove_all(dir_ / "grid_a");
  const CommandRun r = merge();
  EXPECT_NE(r.status, 0);
  EXPECT_FALSE(fs::exists(merged()));
}

TEST_F(WmmCli, RefusesABadOptionNamingIt)
{
  const CommandRun r = run("merge " + dir_.string() + " --out " + merged() + " --occ forest");
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("forest"), std::string::npos) << r.output;
  const CommandRun k = run("merge " + dir_.string() + " --out " + merged() + " --k zero");
  EXPECT_NE(k.status, 0);
  EXPECT_NE(k.output.find("k"), std::string::npos) << k.output;
  const CommandRun power =
      run("merge " + dir_.string() + " --out " + merged() + " --distance-power -1");
  EXPECT_NE(power.status, 0);
  EXPECT_NE(power.output.find("--distance-power"), std::string::npos) << power.output;
  const CommandRun method =
      run("merge " + dir_.string() + " --out " + merged() + " --refine-method median");
  EXPECT_NE(method.status, 0);
  EXPECT_NE(method.output.find("--refine-method"), std::string::npos) << method.output;
  const CommandRun cap = run("merge " + dir_.string() + " --out " + merged() + " --excess-cap -2");
  EXPECT_NE(cap.status, 0);
  EXPECT_NE(cap.output.find("--excess-cap"), std::string::npos) << cap.output;
  EXPECT_FALSE(fs::exists(merged()));
}

TEST_F(WmmCli, PrintsUsageForMissingArguments)
{
  EXPECT_EQ(run("merge").status, 2);
  EXPECT_EQ(run("eval " + dir_.string()).status, 2);
  EXPECT_NE(run("no-such-command").status, 0);
}

// Piped (popen), `wmm merge` prints a line per stage start and end; --quiet prints none; the
// merge is the same byte for byte.
TEST_F(WmmCli, ShowsProgressUnlessQuietAndMergesTheSame)
{
  auto contents = [](const std::string& path)
  {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const CommandRun shown = merge();
  ASSERT_EQ(shown.status, 0) << shown.output;
  for (const std::string& line : std::vector<std::string>{
           "read " + dir_.string() + ": started\n", "train a: forest: started (30)\n",
           "train a: calibration: done in ", "evaluate cam: started (30)\n", "place cam: done in "})
    EXPECT_NE(shown.output.find(line), std::string::npos) << line << " in\n" << shown.output;
  EXPECT_EQ(shown.output.find('\r'), std::string::npos) << "no bar when piped";
  const std::string with_progress = contents(merged());
  const CommandRun quiet =
      run("merge " + dir_.string() + " --out " + merged() + " --trees 30 --quiet");
  ASSERT_EQ(quiet.status, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("started"), std::string::npos) << quiet.output;
  EXPECT_EQ(quiet.output.find("done in"), std::string::npos) << quiet.output;
  EXPECT_NE(quiet.output.find("appearance map 'cam'"), std::string::npos) << "the summary stays";
  EXPECT_FALSE(with_progress.empty());
  EXPECT_EQ(contents(merged()), with_progress);
}
