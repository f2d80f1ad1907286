// The simulated team's rosbags read back with rosbag::View: every topic's content against the
// simulation that wrote it, the camera files, determinism, and bad options.
#include <gtest/gtest.h>

#include "../test_support.h"

#include <cv_bridge/cv_bridge.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "sim_ros/team_bags.h"
#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/sim/team.h"

namespace fs = std::filesystem;
using namespace wifi_map_merge;
using namespace wifi_map_merge::sim;
using wifi_map_merge::sim_ros::BagOptions;
using wifi_map_merge::sim_ros::writeTeamBags;

namespace
{
using test::readBytes;

/// Temporary directories of this file.
class TempDir : public test::TempDir
{
 public:
  explicit TempDir(const std::string& tag) : test::TempDir("sim_bags_" + tag) {}
};

TeamOptions smallTeam(const std::string& world = "office", std::uint64_t seed = 5)
{
  TeamOptions o;
  o.world = world;
  o.seed = seed;
  o.grid_scans = 40;  // 26 s of driving at 1.5 Hz
  o.vertices = 12;    // 22 s at one vertex per 2 s
  return o;
}

double yawOf(const geometry_msgs::Quaternion& q)
{
  double roll, pitch, yaw;
  tf2::Matrix3x3(tf2::Quaternion(q.x, q.y, q.z, q.w)).getRPY(roll, pitch, yaw);
  return yaw;
}

/// The team and its bags, written once for the round-trip tests.
class SimBags : public ::testing::Test
{
 protected:
  static void SetUpTestSuite()
  {
    dir_ = new TempDir("roundtrip");
    team_ = new SimulatedTeam(simulateTeam(smallTeam()));
    writeSimulatedDataset(team_->data, dir_->str());
    summaries_ =
        new std::vector<sim_ros::BagSummary>(writeTeamBags(*team_, BagOptions{}, 5, dir_->str()));
  }
  static void TearDownTestSuite()
  {
    delete summaries_;
    delete team_;
    delete dir_;
  }
  static const RobotRun& robot(bool camera)
  {
    for (const RobotRun& r : team_->robots)
      if (r.camera == camera) return r;
    throw std::runtime_error("no such robot");
  }
  static fs::path bagPath(const std::string& robot)
  {
    return dir_->path() / "bags" / (robot + ".bag");
  }

  static TempDir* dir_;
  static SimulatedTeam* team_;
  static std::vector<sim_ros::BagSummary>* summaries_;
};
TempDir* SimBags::dir_ = nullptr;
SimulatedTeam* SimBags::team_ = nullptr;
std::vector<sim_ros::BagSummary>* SimBags::summaries_ = nullptr;
}  // namespace

TEST_F(SimBags, OneBagPerRobotWithTheDocumentedTopics)
{
  ASSERT_EQ(summaries_->size(), 2u);
  EXPECT_EQ(summaries_->at(0).robot, "grid_robot");
  EXPECT_EQ(summaries_->at(1).robot, "camera_robot");
  const std::map<std::string, std::map<std::string, std::string>> expected{
      {"grid_robot",
       {{"/grid_robot/scan", "sensor_msgs/LaserScan"},
        {"/grid_robot/odom", "nav_msgs/Odometry"},
        {"/grid_robot/wifi", "wifi_map_merge/WifiScan"},
        {"/tf", "tf2_msgs/TFMessage"},
        {"/tf_static", "tf2_msgs/TFMessage"}}},
      {"camera_robot",
       {{"/camera_robot/camera/image_raw", "sensor_msgs/Image"},
        {"/camera_robot/camera/camera_info", "sensor_msgs/CameraInfo"},
        {"/camera_robot/odom", "nav_msgs/Odometry"},
        {"/camera_robot/wifi", "wifi_map_merge/WifiScan"},
        {"/tf", "tf2_msgs/TFMessage"},
        {"/tf_static", "tf2_msgs/TFMessage"}}}};
  for (const auto& [robot, topics] : expected)
  {
    rosbag::Bag bag(bagPath(robot).string(), rosbag::bagmode::Read);
    rosbag::View view(bag);
    std::map<std::string, std::string> found;
    for (const rosbag::ConnectionInfo* c : view.getConnections()) found[c->topic] = c->datatype;
    EXPECT_EQ(found, topics) << robot;
    // Bag time is the header stamp and never goes back.
    ros::Time previous(0.0);
    for (const rosbag::MessageInstance& m : view)
    {
      EXPECT_GE(m.getTime(), previous) << m.getTopic();
      previous = m.getTime();
    }
  }
}

TEST_F(SimBags, LaserRangesAreTheFloorPlanSeenFromTheTruePose)
{
  const RobotRun& grid = robot(false);
  const BagOptions options;
  rosbag::Bag bag(bagPath("grid_robot").string(), rosbag::bagmode::Read);
  std::size_t scans = 0, checked = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/grid_robot/scan")))
  {
    const auto scan = m.instantiate<sensor_msgs::LaserScan>();
    ASSERT_TRUE(scan);
    ++scans;
    EXPECT_EQ(scan->header.frame_id, "grid_robot/laser");
    ASSERT_EQ(scan->ranges.size(), static_cast<std::size_t>(options.laser.beams));
    EXPECT_FLOAT_EQ(scan->angle_min, options.laser.angle_min);
    EXPECT_FLOAT_EQ(scan->range_max, options.laser.range_max);
    const Pose2 laser = mountedPose(grid.poseAt(scan->header.stamp.toSec()), options.laser_mount.x,
                                    options.laser_mount.y, options.laser_mount.yaw);
    for (std::size_t i = 0; i < scan->ranges.size(); i += 20)
    {
      RayHit hit;
      const double angle = laser.heading + scan->angle_min + i * scan->angle_increment;
      if (!team_->world.castRay(laser.position, angle, options.laser.range_max, &hit))
      {
        EXPECT_TRUE(std::isinf(scan->ranges[i]));
        continue;
      }
      // 6 sigma of the range noise; a beam a few mm from the maximum may fall either side.
      if (hit.range < options.laser.range_max - 0.1)
      {
        EXPECT_NEAR(scan->ranges[i], hit.range, 6 * options.laser.range_sigma) << "beam " << i;
        ++checked;
      }
    }
  }
  EXPECT_EQ(scans, summaries_->at(0).laser_scans);
  // 10 Hz from the first to the last WiFi scan.
  EXPECT_EQ(scans, static_cast<std::size_t>(
                       std::floor((grid.stamps.back() - grid.stamps.front()) * 10 + 1e-6)) +
                       1);
  EXPECT_GT(checked, scans * 10);
}

TEST_F(SimBags, OdometryDriftsFromTheTruthInTheMapFrameAndTfAgrees)
{
  const RobotRun& grid = robot(false);
  rosbag::Bag bag(bagPath("grid_robot").string(), rosbag::bagmode::Read);
  std::map<double, geometry_msgs::Transform> tf;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/tf")))
  {
    const auto message = m.instantiate<tf2_msgs::TFMessage>();
    ASSERT_EQ(message->transforms.size(), 1u);
    EXPECT_EQ(message->transforms[0].header.frame_id, "grid_robot/odom");
    EXPECT_EQ(message->transforms[0].child_frame_id, "grid_robot/base_link");
    tf[message->transforms[0].header.stamp.toSec()] = message->transforms[0].transform;
  }
  double worst = 0.0, last = 0.0, speed_sum = 0.0;
  std::size_t count = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/grid_robot/odom")))
  {
    const auto odom = m.instantiate<nav_msgs::Odometry>();
    ++count;
    EXPECT_EQ(odom->header.frame_id, "grid_robot/odom");
    EXPECT_EQ(odom->child_frame_id, "grid_robot/base_link");
    const double stamp = odom->header.stamp.toSec();
    ASSERT_EQ(tf.count(stamp), 1u);
    EXPECT_DOUBLE_EQ(tf[stamp].translation.x, odom->pose.pose.position.x);
    EXPECT_DOUBLE_EQ(tf[stamp].translation.y, odom->pose.pose.position.y);
    // The odom frame is the grid map's frame: the pose is the truth moved there, plus drift.
    const Pose2 truth = grid.poseAt(stamp);
    const Eigen::Vector2d in_map = grid.frame.toMap(truth.position);
    const double error = std::hypot(odom->pose.pose.position.x - in_map.x(),
                                    odom->pose.pose.position.y - in_map.y());
    const double heading_error = std::remainder(
        yawOf(odom->pose.pose.orientation) - truth.heading - grid.frame.theta, 2 * M_PI);
    EXPECT_LT(std::abs(heading_error), 0.2) << stamp;
    worst = std::max(worst, error);
    last = error;
    if (count > 1) speed_sum += odom->twist.twist.linear.x;
  }
  EXPECT_EQ(count, tf.size());
  // The twist is the measured speed: about the driving speed on average (not at lap ends).
  EXPECT_NEAR(speed_sum / (count - 1), grid.speed, 0.05);
  EXPECT_GT(last, 1e-3) << "wheel odometry drifts";
  EXPECT_LT(worst, 1.0) << "but not by metres over 26 s";
}

TEST_F(SimBags, WifiMessagesAreTheDatasetsScans)
{
  for (const RobotRun& run : team_->robots)
  {
    const std::string ns = sim_ros::robotNamespace(run);
    rosbag::Bag bag(bagPath(ns).string(), rosbag::bagmode::Read);
    std::size_t i = 0;
    for (const rosbag::MessageInstance& m :
         rosbag::View(bag, rosbag::TopicQuery("/" + ns + "/wifi")))
    {
      const auto scan = m.instantiate<wifi_map_merge::WifiScan>();
      ASSERT_LT(i, run.scans.size());
      EXPECT_EQ(scan->header.frame_id, ns + "/base_link");
      EXPECT_NEAR(scan->header.stamp.toSec(), run.stamps[i], 1e-6);
      const std::vector<WifiReading> expected = team_->radio.toReadings(run.scans[i]);
      ASSERT_EQ(scan->access_points.size(), expected.size());
      for (std::size_t k = 0; k < expected.size(); ++k)
      {
        EXPECT_EQ(scan->access_points[k].bssid, expected[k].bssid);
        EXPECT_FLOAT_EQ(scan->access_points[k].rssi, expected[k].rssi);
        const AccessPoint& ap = team_->radio.accessPoints().at(run.scans[i][k].access_point);
        EXPECT_EQ(scan->access_points[k].ssid, ap.ssid);
        EXPECT_EQ(scan->access_points[k].frequency, ap.frequency_mhz);
      }
      ++i;
    }
    EXPECT_EQ(i, run.scans.size()) << ns;
  }
  // The dataset's grid_a/wifi.csv holds the same scans at the true positions.
  const Dataset dataset = readDataset(dir_->str());
  EXPECT_EQ(dataset.grid_maps.at(0).scans.size(), robot(false).scans.size());
}

TEST_F(SimBags, ImagesAreTheFilesAndCameraInfoDescribesThem)
{
  const RobotRun& camera = robot(true);
  const BagOptions options;
  rosbag::Bag bag(bagPath("camera_robot").string(), rosbag::bagmode::Read);
  std::size_t images = 0, infos = 0;
  std::vector<double> stamps;
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery("/camera_robot/camera/image_raw")))
  {
    const auto image = m.instantiate<sensor_msgs::Image>();
    EXPECT_EQ(image->encoding, "mono8");
    EXPECT_EQ(image->header.frame_id, "camera_robot/camera");
    EXPECT_EQ(static_cast<int>(image->width), options.camera.width);
    EXPECT_EQ(static_cast<int>(image->height), options.camera.height);
    char name[32];
    std::snprintf(name, sizeof name, "%06zu.png", images);
    const cv::Mat file =
        cv::imread((dir_->path() / "camera" / "images" / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(file.empty()) << name;
    EXPECT_EQ(cv::norm(cv_bridge::toCvCopy(image)->image, file, cv::NORM_L1), 0.0) << name;
    stamps.push_back(image->header.stamp.toSec());
    ++images;
  }
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery("/camera_robot/camera/camera_info")))
  {
    const auto info = m.instantiate<sensor_msgs::CameraInfo>();
    ASSERT_LT(infos, stamps.size());
    EXPECT_EQ(info->header.stamp.toSec(), stamps[infos]);
    EXPECT_NEAR(info->K[0], options.camera.fx(), 1e-9);
    EXPECT_NEAR(info->K[2], options.camera.cx(), 1e-9);
    ++infos;
  }
  EXPECT_EQ(infos, images);
  EXPECT_EQ(images, summaries_->at(1).images);
  EXPECT_EQ(images, static_cast<std::size_t>(
                        std::floor(camera.stamps.back() - camera.stamps.front() + 1e-6)) +
                        1);
  // stamps.csv lists the same frames for `wmm appearance --images`; images.csv the true poses.
  std::ifstream csv(dir_->path() / "camera" / "images" / "stamps.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "file,stamp");
  std::size_t rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, images);
  // The view at each vertex is the bag frame at the vertex's stamp (one frame per second,
  // a vertex every 2 s).
  const cv::Mat vertex = cv::imread((dir_->path() / "appearance_cam" / "images" / "3.png").string(),
                                    cv::IMREAD_UNCHANGED);
  const cv::Mat frame = cv::imread((dir_->path() / "camera" / "images" / "000006.png").string(),
                                   cv::IMREAD_UNCHANGED);
  ASSERT_NEAR(camera.stamps[3], stamps[6], 1e-9);
  EXPECT_EQ(cv::norm(vertex, frame, cv::NORM_L1), 0.0);
}

TEST_F(SimBags, StaticTransformsAreLatchedAndPlaceTheSensors)
{
  const BagOptions options;
  for (const std::string robot : {"grid_robot", "camera_robot"})
  {
    rosbag::Bag bag(bagPath(robot).string(), rosbag::bagmode::Read);
    rosbag::View view(bag, rosbag::TopicQuery("/tf_static"));
    ASSERT_EQ(view.size(), 1u) << robot;
    const rosbag::View::iterator first = view.begin();
    EXPECT_EQ(first->getConnectionHeader()->at("latching"), "1");
    const auto message = first->instantiate<tf2_msgs::TFMessage>();
    ASSERT_EQ(message->transforms.size(), 1u);
    const geometry_msgs::TransformStamped& t = message->transforms[0];
    EXPECT_EQ(t.header.frame_id, robot + "/base_link");
    const geometry_msgs::Quaternion& q = t.transform.rotation;
    const tf2::Matrix3x3 rotation(tf2::Quaternion(q.x, q.y, q.z, q.w));
    if (robot == "grid_robot")
    {
      EXPECT_EQ(t.child_frame_id, "grid_robot/laser");
      EXPECT_DOUBLE_EQ(t.transform.translation.x, options.laser_mount.x);
      EXPECT_NEAR(yawOf(q), 0.0, 1e-12);
    }
    else
    {
      EXPECT_EQ(t.child_frame_id, "camera_robot/camera");
      EXPECT_DOUBLE_EQ(t.transform.translation.z, options.camera_mount.z);
      // Optical frame: its z axis is the robot's forward x, its x axis the robot's right.
      const tf2::Vector3 forward = rotation * tf2::Vector3(0, 0, 1);
      const tf2::Vector3 right = rotation * tf2::Vector3(1, 0, 0);
      EXPECT_NEAR(forward.x(), 1.0, 1e-9);
      EXPECT_NEAR(right.y(), -1.0, 1e-9);
    }
  }
}

TEST_F(SimBags, TruePosesAreWrittenAtTheSensorRate)
{
  std::ifstream in(dir_->path() / "truth" / "poses_grid_robot.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "stamp,x,y,theta,odom_x,odom_y,odom_theta");
  std::size_t rows = 0;
  double x = 0, y = 0, stamp = 0;
  while (std::getline(in, line))
  {
    if (rows == 0) std::sscanf(line.c_str(), "%lf,%lf,%lf", &stamp, &x, &y);
    ++rows;
  }
  EXPECT_EQ(rows, summaries_->at(0).odometry);
  const Pose2 start = robot(false).poseAt(stamp);
  EXPECT_NEAR(x, start.position.x(), 1e-3);
  EXPECT_NEAR(y, start.position.y(), 1e-3);
}

TEST(SimBagsDeterminism, SameSeedSameBytesOtherSeedOtherBytes)
{
  TempDir a("seed_a"), b("seed_b"), c("seed_c");
  const TeamOptions team = smallTeam("hall", 9);
  writeTeamBags(simulateTeam(team), BagOptions{}, team.seed, a.str());
  writeTeamBags(simulateTeam(team), BagOptions{}, team.seed, b.str());
  BagOptions no_images;
  no_images.write_images = false;
  const TeamOptions other = smallTeam("hall", 10);
  writeTeamBags(simulateTeam(other), no_images, other.seed, c.str());
  for (const std::string file : {"bags/grid_robot.bag", "bags/camera_robot.bag",
                                 "truth/poses_grid_robot.csv", "camera/images/000003.png"})
  {
    const std::string first = readBytes(a.path() / file);
    EXPECT_GT(first.size(), 1000u) << file;
    EXPECT_EQ(first, readBytes(b.path() / file)) << file;
    EXPECT_NE(first, readBytes(c.path() / file)) << file;
  }
  EXPECT_EQ(readBytes(a.path() / "camera/wifi.csv"), readBytes(b.path() / "camera/wifi.csv"));
  EXPECT_FALSE(fs::exists(c.path() / "camera")) << "no image files without write_images";
}

TEST(SimBagsOptions, BadOptionsAreRefusedByName)
{
  const auto message = [](const BagOptions& options)
  {
    try
    {
      options.validate();
    }
    catch (const std::invalid_argument& error)
    {
      return std::string(error.what());
    }
    return std::string();
  };
  BagOptions o;
  EXPECT_EQ(message(o), "");
  o.sensor_rate_hz = 0.0;
  EXPECT_NE(message(o).find("sensor-rate"), std::string::npos);
  o = BagOptions{};
  o.camera_rate_hz = -1.0;
  EXPECT_NE(message(o).find("camera-rate"), std::string::npos);
  o = BagOptions{};
  o.camera_mount.z = 5.0;
  EXPECT_NE(message(o).find("camera height"), std::string::npos);
}

TEST(SimBagsCommand, SimulateWritesBagsDatasetAndCameraFiles)
{
  TempDir dir("cli");
  const std::string tool = WMM_TOOL_PATH;
  const std::string ok = tool +
                         " simulate --world two_wing --seed 3 --grid-scans 20 --vertices 6 --out " +
                         dir.str() + "/d > /dev/null";
  ASSERT_EQ(std::system(ok.c_str()), 0);
  for (const std::string file :
       {"bags/grid_robot.bag", "bags/grid_robot_b.bag", "bags/camera_robot.bag", "grid_a/wifi.csv",
        "grid_b/wifi.csv", "appearance_cam/vertices.csv", "appearance_cam/images/5.png",
        "camera/images.csv", "camera/wifi.csv", "camera/images/stamps.csv",
        "truth/poses_camera_robot.csv"})
    EXPECT_TRUE(fs::exists(dir.path() / "d" / file)) << file;
  EXPECT_EQ(readDataset(dir.str() + "/d").grid_maps.size(), 2u);
  const std::string bad = tool + " simulate --world hall --sensor-rate 0 --out " + dir.str() +
                          "/e 2> " + dir.str() + "/err";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_NE(readBytes(dir.path() / "err").find("sensor-rate"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "e"));
}
