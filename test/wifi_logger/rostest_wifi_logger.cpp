// rostests of wifi_logger on the simulated team's grid robot bag (`wmm simulate`, made at test
// time), played by the test itself with /clock as test/grid_mapper/rostest_grid_mapper.cpp
// does:
// - MatchesGridMapper (wifi_logger_vs_grid_mapper.test): grid_mapper is the SLAM that
//   publishes map -> odom; wifi_logger's wifi.csv must hold the same scans at the same
//   positions as grid_mapper's own (within 0.05 m, compared per stamp).
// - FollowsAMapToOdomJump (wifi_logger_jump.test): the test is the SLAM and publishes map ->
//   odom, the identity first and a correction J halfway; the scans logged before J must move by it.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_msgs/TFMessage.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>

#include "wifi_map_merge/SaveMap.h"
#include "wifi_map_merge/WifiMap.h"
#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/core/dataset_io.h"

namespace
{
namespace fs = std::filesystem;
using wifi_map_merge::WifiMap;

const std::string kOdom = "grid_robot/odom", kBase = "grid_robot/base_link";

fs::path tempDir(const std::string& tag)
{
  const fs::path dir =
      fs::temp_directory_path() / ("wmm_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// The office team (~world) with a short grid robot run (~grid_scans WiFi scans, 150 by
/// default: 100 s), no camera images.
std::string simulateBag(const fs::path& dir)
{
  const int scans = ros::param::param("~grid_scans", 150);
  const std::string world = ros::param::param<std::string>("~world", "office");
  const std::string command = std::string(WMM_TOOL_PATH) + " simulate --world " + world +
                              " --seed 1 " + "--grid-scans " + std::to_string(scans) +
                              " --vertices 20 --no-images --out " + (dir / "sim").string() + " > " +
                              (dir / "simulate.log").string() + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return (dir / "sim" / "bags" / "grid_robot.bag").string();
}

geometry_msgs::TransformStamped mapToOdom(const ros::Time& stamp, double x, double y, double yaw)
{
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = "map";
  t.child_frame_id = kOdom;
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  tf2::Quaternion q;
  q.setRPY(0, 0, yaw);
  t.transform.rotation = tf2::toMsg(q);
  return t;
}

/// Publishes a bag's messages on their own topics with /clock, at twice the bag's speed.
class Player
{
 public:
  explicit Player(ros::NodeHandle& nh)
  {
    clock_pub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
    scan_pub_ = nh.advertise<sensor_msgs::LaserScan>("/grid_robot/scan", 100);
    wifi_pub_ = nh.advertise<wifi_map_merge::WifiScan>("/grid_robot/wifi", 100);
    tf_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
    tf_static_pub_ = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 10, true);
  }

  /// Waits (a liveness bound only) until the nodes under test subscribed.
  bool waitForSubscribers(bool scan)
  {
    for (int i = 0; i < 1200; ++i)
    {
      if (wifi_pub_.getNumSubscribers() > 0 && tf_pub_.getNumSubscribers() > 0 &&
          (!scan || scan_pub_.getNumSubscribers() > 0))
      {
        ros::WallDuration(0.5).sleep();
        return true;
      }
      ros::WallDuration(0.05).sleep();
    }
    return false;
  }

  /// Plays the bag; `on_odom` may add transforms to each /tf message (the SLAM's map -> odom).
  void play(const std::string& path,
            const std::function<void(const ros::Time&, tf2_msgs::TFMessage&)>& on_tf)
  {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    ros::Time last = view.getBeginTime();
    for (const rosbag::MessageInstance& message : view)
    {
      ros::WallDuration((message.getTime() - last).toSec() / 2.0).sleep();
      last = message.getTime();
      clock_.clock = message.getTime();
      clock_pub_.publish(clock_);
      const std::string& topic = message.getTopic();
      if (topic == "/grid_robot/scan")
        scan_pub_.publish(message.instantiate<sensor_msgs::LaserScan>());
      else if (topic == "/grid_robot/wifi")
      {
        const auto wifi = message.instantiate<wifi_map_merge::WifiScan>();
        wifi_stamps.push_back(wifi->header.stamp.toSec());
        wifi_pub_.publish(wifi);
      }
      else if (topic == "/tf")
      {
        auto tf = *message.instantiate<tf2_msgs::TFMessage>();
        for (const auto& t : tf.transforms) odom.setTransform(t, "bag");
        if (on_tf) on_tf(message.getTime(), tf);
        tf_pub_.publish(tf);
      }
      else if (topic == "/tf_static")
        tf_static_pub_.publish(message.instantiate<tf2_msgs::TFMessage>());
    }
  }

  /// Keeps the clock going (`seconds` of sim time) so the nodes' timers run after the bag.
  void runClock(double seconds, const std::function<void(const ros::Time&)>& each = {})
  {
    for (double t = 0.0; t < seconds; t += 0.1)
    {
      clock_.clock += ros::Duration(0.1);
      clock_pub_.publish(clock_);
      if (each) each(clock_.clock);
      ros::WallDuration(0.05).sleep();
    }
  }

  void publishTf(const geometry_msgs::TransformStamped& t)
  {
    tf2_msgs::TFMessage msg;
    msg.transforms.push_back(t);
    tf_pub_.publish(msg);
  }

  /// Where the robot was in odom at `stamp`, from the bag's own odometry; a stamp up to
  /// max_extrapolation (0.25 s) after the last odometry takes that one, as wifi_logger does.
  Eigen::Vector2d odomAt(double stamp) const
  {
    const ros::Time newest = odom.lookupTransform(kOdom, kBase, ros::Time(0)).header.stamp;
    const ros::Time at =
        stamp > newest.toSec() && stamp - newest.toSec() <= 0.25 ? newest : ros::Time(stamp);
    const auto t = odom.lookupTransform(kOdom, kBase, at);
    return Eigen::Vector2d(t.transform.translation.x, t.transform.translation.y);
  }

  tf2::BufferCore odom{ros::Duration(10000.0)};  ///< the bag's odom -> base_link
  std::vector<double> wifi_stamps;

 private:
  rosgraph_msgs::Clock clock_;
  ros::Publisher clock_pub_, scan_pub_, wifi_pub_, tf_pub_, tf_static_pub_;
};

wifi_map_merge::GridWifiMap save(const std::string& service, const fs::path& directory)
{
  wifi_map_merge::SaveMap save;
  save.request.directory = directory.string();
  EXPECT_TRUE(ros::service::call(service, save)) << service;
  EXPECT_TRUE(save.response.success) << save.response.message;
  return wifi_map_merge::readGridWifiCsv((directory / "wifi.csv").string(), "a");
}

ros::Time midTime(const std::string& bag_path)
{
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  return view.getBeginTime() + (view.getEndTime() - view.getBeginTime()) * 0.5;
}

void initRos()
{
  if (!ros::isInitialized()) ros::init(ros::M_string(), "wifi_logger_rostest");
}

/// The q-quantile (0..1) of `values` (nearest rank).
double quantile(std::vector<double> values, double q)
{
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[static_cast<std::size_t>(q * (values.size() - 1) + 0.5)];
}

TEST(WifiLoggerRostest, MatchesGridMapper)
{
  initRos();
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const fs::path dir = tempDir("wifi_logger_vs_grid");
  const std::string bag = simulateBag(dir);
  Player player(nh);
  ASSERT_TRUE(player.waitForSubscribers(true)) << "grid_mapper or wifi_logger never subscribed";
  player.play(bag, {});
  player.runClock(3.0);
  const auto grid = save("/grid_robot/save_map", dir / "grid_mapper");
  const auto logged = save("/grid_robot/wifi_logger/save_map", dir / "wifi_logger");
  ASSERT_GT(grid.scans.size(), 100u);

  std::map<double, Eigen::Vector2d> by_stamp;
  for (const auto& scan : logged.scans) by_stamp[scan.stamp] = scan.position;
  std::vector<double> differences;
  for (const auto& scan : grid.scans)
  {
    const auto it = by_stamp.find(scan.stamp);
    if (it == by_stamp.end()) continue;
    differences.push_back((it->second - scan.position).norm());
    EXPECT_LT(differences.back(), 0.05) << "scan at " << scan.stamp << " s";
  }
  ASSERT_FALSE(differences.empty());
  std::ostringstream summary;
  summary << differences.size() << " common scans of " << grid.scans.size() << " (grid_mapper) / "
          << logged.scans.size() << " (wifi_logger), of " << player.wifi_stamps.size()
          << " in the bag; difference median " << quantile(differences, 0.5) << " m, p90 "
          << quantile(differences, 0.9) << " m, max " << quantile(differences, 1.0) << " m, "
          << std::count_if(differences.begin(), differences.end(),
                           [](double d) { return d > 0.0015; })
          << " scans more than 1.5 mm apart (wifi.csv keeps mm)";
  std::cout << "wifi_logger vs grid_mapper: " << summary.str() << "\n";
  RecordProperty("summary", summary.str());
  // Every scan grid_mapper placed is in wifi_logger's log too.
  EXPECT_EQ(differences.size(), grid.scans.size());
  fs::remove_all(dir);
}

TEST(WifiLoggerRostest, FollowsAMapToOdomJump)
{
  initRos();
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  std::mutex mutex;
  WifiMap::ConstPtr latest;
  auto sub = nh.subscribe<WifiMap>("/grid_robot/wifi_map", 1,
                                   [&](const WifiMap::ConstPtr& m)
                                   {
                                     std::lock_guard<std::mutex> lock(mutex);
                                     latest = m;
                                   });
  const fs::path dir = tempDir("wifi_logger_jump");
  const std::string bag = simulateBag(dir);
  const ros::Time jump_time = midTime(bag);
  const double jx = 1.0, jy = -0.5, jyaw = 0.3;

  Player player(nh);
  ASSERT_TRUE(player.waitForSubscribers(false)) << "wifi_logger never subscribed";
  WifiMap::ConstPtr before_jump;
  player.play(bag,
              [&](const ros::Time& stamp, tf2_msgs::TFMessage& tf)
              {
                const bool jumped = stamp >= jump_time;
                if (jumped && !before_jump)
                {
                  std::lock_guard<std::mutex> lock(mutex);
                  before_jump = latest;
                }
                tf.transforms.push_back(jumped ? mapToOdom(stamp, jx, jy, jyaw)
                                               : mapToOdom(stamp, 0, 0, 0));
              });
  player.runClock(3.0,
                  [&](const ros::Time& now) { player.publishTf(mapToOdom(now, jx, jy, jyaw)); });
  const auto logged = save("/grid_robot/save_map", dir / "wifi_logger");

  auto odomAt = [&](double stamp) { return player.odomAt(stamp); };
  const Eigen::Rotation2Dd rotation(jyaw);
  auto jumped = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d
  { return rotation * p + Eigen::Vector2d(jx, jy); };

  ASSERT_TRUE(before_jump) << "no wifi_map before the jump";
  ASSERT_GT(before_jump->scans.size(), 10u);
  std::map<double, Eigen::Vector2d> final_positions;
  for (const auto& scan : logged.scans) final_positions[scan.stamp] = scan.position;
  double worst_before = 0.0, worst_after = 0.0;
  for (const auto& scan : before_jump->scans)
  {
    const double stamp = std::round(scan.stamp.toSec() * 1000.0) / 1000.0;  // wifi.csv's mm/ms
    const Eigen::Vector2d odom = odomAt(scan.stamp.toSec());
    worst_before = std::max(worst_before, (Eigen::Vector2d(scan.x, scan.y) - odom).norm());
    const auto it = final_positions.find(stamp);
    ASSERT_NE(it, final_positions.end()) << "scan at " << stamp << " s lost after the jump";
    worst_after = std::max(worst_after, (it->second - jumped(odom)).norm());
  }
  std::size_t after_count = 0;
  double worst_later = 0.0;
  for (const auto& scan : logged.scans)
  {
    if (scan.stamp < before_jump->scans.back().stamp.toSec() + 1e-3) continue;
    ++after_count;
    worst_later = std::max(worst_later, (scan.position - jumped(odomAt(scan.stamp))).norm());
  }
  std::ostringstream summary;
  summary << before_jump->scans.size() << " scans logged before the jump, at odom within "
          << worst_before << " m; after it at J * odom within " << worst_after << " m; "
          << after_count << " later scans within " << worst_later << " m of J * odom; "
          << logged.scans.size() << " of " << player.wifi_stamps.size() << " bag scans saved";
  std::cout << "jump: " << summary.str() << "\n";
  RecordProperty("summary", summary.str());
  EXPECT_EQ(logged.scans.size(), player.wifi_stamps.size());
  EXPECT_LT(worst_before, 0.01);
  EXPECT_LT(worst_after, 0.01);
  EXPECT_LT(worst_later, 0.01);
  EXPECT_GT(after_count, 10u);
  fs::remove_all(dir);
}

}  // namespace
