// `wmm simulate --grid-robots 2`: one bag per laser robot of a team with chosen overlap, each
// robot's odometry in the frame its grid map was drawn in (truth/frames.csv), read back with
// rosbag::View against the same team simulated here.
#include <gtest/gtest.h>

#include "../test_support.h"

#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "sim_ros/team_bags.h"
#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/sim/team.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;
using namespace wifi_map_merge::sim;

namespace
{
using test::readBytes;

// The team of the command below, as TeamOptions.
TeamOptions teamOptions()
{
  TeamOptions o;
  o.world = "office";
  o.seed = 4;
  o.grid_scans = 40;  // 26 s of driving a robot
  o.vertices = 6;
  o.grid_robots = 2;
  o.grid_overlap = 0.3;
  return o;
}

double yawOf(const geometry_msgs::Quaternion& q)
{
  double roll, pitch, yaw;
  tf2::Matrix3x3(tf2::Quaternion(q.x, q.y, q.z, q.w)).getRPY(roll, pitch, yaw);
  return yaw;
}

/// The data rows of a CSV file, split at commas.
std::vector<std::vector<std::string>> csvRows(const fs::path& path)
{
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line))
  {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

/// `wmm simulate --grid-robots 2` run once; the team simulated again in-process.
class SimTeamBags : public ::testing::Test
{
 protected:
  static void SetUpTestSuite()
  {
    dir_ = new test::TempDir("sim_team_bags");
    const std::string command =
        std::string(WMM_TOOL_PATH) +
        " simulate --world office --seed 4 --grid-scans 40 --vertices 6 --grid-robots 2 "
        "--grid-overlap 0.3 --no-images --quiet --out " +
        dir_->str() + "/d > " + dir_->str() + "/stdout";
    status_ = std::system(command.c_str());
    team_ = new SimulatedTeam(simulateTeam(teamOptions()));
  }
  static void TearDownTestSuite()
  {
    delete team_;
    delete dir_;
  }
  static fs::path out() { return dir_->path() / "d"; }
  static std::vector<const RobotRun*> gridRobots()
  {
    std::vector<const RobotRun*> grid;
    for (const RobotRun& r : team_->robots)
      if (!r.camera) grid.push_back(&r);
    return grid;
  }

  static test::TempDir* dir_;
  static SimulatedTeam* team_;
  static int status_;
};
test::TempDir* SimTeamBags::dir_ = nullptr;
SimulatedTeam* SimTeamBags::team_ = nullptr;
int SimTeamBags::status_ = -1;
}  // namespace

TEST_F(SimTeamBags, OneBagPerLaserRobotNamedAsTheWorldsRobots)
{
  ASSERT_EQ(status_, 0);
  std::set<std::string> bags;
  for (const auto& entry : fs::directory_iterator(out() / "bags"))
    bags.insert(entry.path().filename().string());
  EXPECT_EQ(bags,
            (std::set<std::string>{"grid_robot.bag", "grid_robot_b.bag", "camera_robot.bag"}));
  ASSERT_EQ(gridRobots().size(), 2u);
  EXPECT_EQ(sim_ros::robotNamespace(*gridRobots()[0]), "grid_robot");
  EXPECT_EQ(sim_ros::robotNamespace(*gridRobots()[1]), "grid_robot_b");
  const std::string printed = readBytes(dir_->path() / "stdout");
  EXPECT_NE(printed.find("wrote " + (out() / "bags" / "grid_robot_b.bag").string()),
            std::string::npos)
      << printed;
  EXPECT_NE(printed.find("overlap a-b: "), std::string::npos) << printed;
  for (const std::string file : {"grid_a/wifi.csv", "grid_b/wifi.csv", "grid_b/map.yaml",
                                 "truth/grid_overlap.csv", "truth/poses_grid_robot_b.csv"})
    EXPECT_TRUE(fs::exists(out() / file)) << file;
}

TEST_F(SimTeamBags, EachBagHasItsRobotsTopicsFramesAndCounts)
{
  ASSERT_EQ(status_, 0);
  for (const RobotRun* run : gridRobots())
  {
    const std::string ns = sim_ros::robotNamespace(*run);
    rosbag::Bag bag((out() / "bags" / (ns + ".bag")).string(), rosbag::bagmode::Read);
    std::map<std::string, std::string> topics;
    for (const rosbag::ConnectionInfo* c : rosbag::View(bag).getConnections())
      topics[c->topic] = c->datatype;
    EXPECT_EQ(topics,
              (std::map<std::string, std::string>{{"/" + ns + "/scan", "sensor_msgs/LaserScan"},
                                                  {"/" + ns + "/odom", "nav_msgs/Odometry"},
                                                  {"/" + ns + "/wifi", "wifi_map_merge/WifiScan"},
                                                  {"/tf", "tf2_msgs/TFMessage"},
                                                  {"/tf_static", "tf2_msgs/TFMessage"}}))
        << ns;
    // 10 Hz from the first to the last WiFi scan; one WiFi message per scan of the dataset.
    const std::size_t ticks = static_cast<std::size_t>(std::floor(
                                  (run->stamps.back() - run->stamps.front()) * 10 + 1e-6)) +
                              1;
    std::map<std::string, std::size_t> counts;
    for (const rosbag::MessageInstance& m : rosbag::View(bag))
    {
      ++counts[m.getTopic()];
      if (const auto scan = m.instantiate<sensor_msgs::LaserScan>())
      {
        EXPECT_EQ(scan->header.frame_id, ns + "/laser");
      }
      if (const auto wifi = m.instantiate<wifi_map_merge::WifiScan>())
      {
        EXPECT_EQ(wifi->header.frame_id, ns + "/base_link");
      }
      if (const auto tf = m.instantiate<tf2_msgs::TFMessage>())
      {
        ASSERT_EQ(tf->transforms.size(), 1u);
        const bool fixed = m.getTopic() == "/tf_static";
        EXPECT_EQ(tf->transforms[0].header.frame_id, ns + (fixed ? "/base_link" : "/odom"));
        EXPECT_EQ(tf->transforms[0].child_frame_id, ns + (fixed ? "/laser" : "/base_link"));
      }
    }
    EXPECT_EQ(counts["/" + ns + "/scan"], ticks) << ns;
    EXPECT_EQ(counts["/" + ns + "/odom"], ticks) << ns;
    EXPECT_EQ(counts["/tf"], ticks) << ns;
    EXPECT_EQ(counts["/tf_static"], 1u) << ns;
    // Latched under the robot's own caller id: `rosbag play` of the team's bags keeps one
    // latched /tf_static per caller id, so a late subscriber gets every robot's sensor frame.
    rosbag::View statics(bag, rosbag::TopicQuery("/tf_static"));
    ASSERT_EQ(statics.size(), 1u);
    EXPECT_EQ(statics.begin()->getConnectionHeader()->at("latching"), "1");
    EXPECT_EQ(statics.begin()->getCallerId(), "/" + ns + "/wmm_simulate");
    EXPECT_EQ(counts["/" + ns + "/wifi"], run->scans.size()) << ns;
    EXPECT_EQ(csvRows(out() / "truth" / ("poses_" + ns + ".csv")).size(), ticks) << ns;
  }
}

TEST_F(SimTeamBags, FramesCsvIsTheDrawnFramesAndEachOdometryStartsInItsOwn)
{
  ASSERT_EQ(status_, 0);
  const auto frames = csvRows(out() / "truth" / "frames.csv");
  const std::vector<const RobotRun*> grid = gridRobots();
  ASSERT_EQ(frames.size(), grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i)
  {
    const MapFrame& drawn = grid[i]->frame;
    ASSERT_EQ(frames[i].size(), 4u);
    EXPECT_EQ(frames[i][0], grid[i]->name);
    EXPECT_NEAR(std::stod(frames[i][1]), drawn.translation.x(), 1e-4);
    EXPECT_NEAR(std::stod(frames[i][2]), drawn.translation.y(), 1e-4);
    EXPECT_NEAR(std::stod(frames[i][3]), drawn.theta, 1e-6);
    // The first odometry is the true start pose moved into that robot's frame.
    const std::string ns = sim_ros::robotNamespace(*grid[i]);
    rosbag::Bag bag((out() / "bags" / (ns + ".bag")).string(), rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery("/" + ns + "/odom"));
    ASSERT_GT(view.size(), 0u);
    const auto odom = view.begin()->instantiate<nav_msgs::Odometry>();
    const Pose2 start = grid[i]->poseAt(odom->header.stamp.toSec());
    const Eigen::Vector2d in_map = drawn.toMap(start.position);
    EXPECT_NEAR(odom->pose.pose.position.x, in_map.x(), 1e-6) << ns;
    EXPECT_NEAR(odom->pose.pose.position.y, in_map.y(), 1e-6) << ns;
    EXPECT_NEAR(
        std::remainder(yawOf(odom->pose.pose.orientation) - start.heading - drawn.theta, 2 * M_PI),
        0.0, 1e-6)
        << ns;
  }
  // Two frames drawn apart, so a map built from each bag is in a frame of its own.
  EXPECT_GT((grid[0]->frame.translation - grid[1]->frame.translation).norm(), 1.0);
  // The dataset's grid maps hold the bags' WiFi scans at the true positions in those frames.
  const Dataset dataset = readDataset(out().string());
  ASSERT_EQ(dataset.grid_maps.size(), 2u);
  for (std::size_t i = 0; i < grid.size(); ++i)
  {
    EXPECT_EQ(dataset.grid_maps[i].scans.size(), grid[i]->scans.size());
    const Eigen::Vector2d first = grid[i]->frame.toMap(grid[i]->samples.front().position);
    EXPECT_NEAR((dataset.grid_maps[i].scans.front().position - first).norm(), 0.0, 2e-3);
  }
}
