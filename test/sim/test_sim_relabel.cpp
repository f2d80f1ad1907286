// Truth for appearance graphs built from the camera files: vertex stamps -> true poses.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "wifi_map_merge/sim/relabel.h"
#include "wifi_map_merge/sim/team.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;
using namespace wifi_map_merge::sim;

namespace
{
class RelabelTest : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("wmm_sim_relabel_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    TeamOptions o;
    o.world = "office";
    o.seed = 6;
    o.grid_scans = 300;
    o.vertices = 60;
    team_ = std::make_unique<SimulatedTeam>(simulateTeam(o));
    writeSimulatedDataset(team_->data, dir_.string());
    // The camera robot's true poses at 10 Hz, as `wmm simulate` writes them.
    const RobotRun& camera = team_->robots.back();
    std::ofstream poses(dir_ / "truth" / "poses_camera_robot.csv");
    poses << "stamp,x,y,theta,odom_x,odom_y,odom_theta\n";
    for (double t = camera.stamps.front(); t <= camera.stamps.back() + 1e-6; t += 0.1)
    {
      const Pose2 p = camera.poseAt(t);
      char line[160];
      std::snprintf(line, sizeof line, "%.3f,%.4f,%.4f,%.5f,0,0,0\n", t, p.position.x(),
                    p.position.y(), p.heading);
      poses << line;
    }
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  std::unique_ptr<SimulatedTeam> team_;
};

std::string errorOf(const std::string& directory)
{
  try
  {
    relabelFromPoses(directory, 2.0);
  }
  catch (const std::exception& error)
  {
    return error.what();
  }
  return "";
}
}  // namespace

TEST_F(RelabelTest, VerticesAtTheSimulationsStampsGetTheSimulationsTruth)
{
  fs::remove(dir_ / "truth" / "appearance_cam.csv");
  const std::vector<TruthVertex> truth = relabelFromPoses(dir_.string(), 2.0);
  const std::vector<TruthVertex> read = readTruth(dir_.string());
  ASSERT_EQ(truth.size(), team_->data.truth.size());
  ASSERT_EQ(read.size(), truth.size());
  std::size_t inside = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
  {
    const TruthVertex& expected = team_->data.truth[i];
    EXPECT_EQ(read[i].id, expected.id);
    EXPECT_EQ(read[i].grid_map, expected.grid_map) << "vertex " << i;
    EXPECT_NEAR((read[i].world - expected.world).norm(), 0.0, 2e-3);
    if (!expected.grid_map.empty())
    {
      EXPECT_NEAR((read[i].position - expected.position).norm(), 0.0, 2e-3);
    }
    inside += expected.grid_map.empty() ? 0 : 1;
  }
  EXPECT_GT(inside, 0u);
  EXPECT_LT(inside, truth.size()) << "the camera robot also goes where the grid robot never went";
}

TEST_F(RelabelTest, BadTruthFilesAndStampsAreNamed)
{
  std::ofstream(dir_ / "truth" / "poses_camera_robot.csv", std::ios::app) << "oops,1,2,3,0,0,0\n";
  const std::string error = errorOf(dir_.string());
  EXPECT_NE(error.find("poses_camera_robot.csv"), std::string::npos) << error;
  EXPECT_NE(error.find("stamp"), std::string::npos) << error;

  std::ofstream(dir_ / "truth" / "poses_camera_robot.csv", std::ios::trunc)
      << "stamp,x,y,theta,odom_x,odom_y,odom_theta\n500.0,1,2,0,0,0,0\n501.0,1,2,0,0,0,0\n";
  EXPECT_NE(errorOf(dir_.string()).find("outside the recorded poses"), std::string::npos);

  fs::remove(dir_ / "truth" / "frames.csv");
  EXPECT_NE(errorOf(dir_.string()).find("frames.csv"), std::string::npos);
}
