// rostest of the grid_mapper node (test/grid_mapper/grid_mapper.test): plays the synthetic bag
// to it as a test publisher (with /clock, once the node has subscribed, so no message is lost
// to start-up), then checks by content: the published map against the room's walls, map -> odom
// on tf against the true end pose, the WiFi map against the truth, save_map's files, and that
// offline `wmm slam` on the same bag gives the same wifi.csv as the live node.
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/utils.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "synthetic_room.h"
#include "wifi_map_merge/SaveMap.h"
#include "wifi_map_merge/WifiMap.h"
#include "wifi_map_merge/WifiMapUpdate.h"
#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/grid_mapper/scan_checks.h"

namespace
{
namespace syn = wifi_map_merge::grid_mapper::synthetic;
using wifi_map_merge::WifiMap;

struct TruthRow
{
  double stamp, x, y;
};
std::vector<TruthRow> readTruth(const std::string& path)
{
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<TruthRow> rows;
  while (std::getline(in, line))
  {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    TruthRow row{};
    fields >> row.stamp >> row.x >> row.y;
    rows.push_back(row);
  }
  return rows;
}

int cellValue(const nav_msgs::OccupancyGrid& map, double x, double y)
{
  const int col =
      static_cast<int>(std::floor((x - map.info.origin.position.x) / map.info.resolution));
  const int row =
      static_cast<int>(std::floor((y - map.info.origin.position.y) / map.info.resolution));
  if (col < 0 || row < 0 || col >= static_cast<int>(map.info.width) ||
      row >= static_cast<int>(map.info.height))
    return -1;
  return map.data[row * map.info.width + col];
}

bool occupiedNear(const nav_msgs::OccupancyGrid& map, double x, double y, double radius)
{
  for (double dx = -radius; dx <= radius + 1e-9; dx += map.info.resolution)
    for (double dy = -radius; dy <= radius + 1e-9; dy += map.info.resolution)
      if (cellValue(map, x + dx, y + dy) >= 65) return true;
  return false;
}

/// Wall points the laser saw from somewhere along the true path (hidden box faces excluded).
std::vector<std::pair<double, double>> visibleWallPoints()
{
  const auto walls = syn::segments();
  std::vector<std::pair<double, double>> points;
  for (const auto& s : walls)
  {
    const double length = std::hypot(s.x1 - s.x0, s.y1 - s.y0);
    for (double d = 0.05; d < length - 0.05; d += 0.05)
    {
      const double x = s.x0 + (s.x1 - s.x0) * d / length, y = s.y0 + (s.y1 - s.y0) * d / length;
      for (double t = 0; t < syn::loopDuration(); t += 0.5)
      {
        const auto p = syn::truthAt(t);
        const double distance = std::hypot(x - p.x, y - p.y);
        const double hit = syn::rayCast(p.x, p.y, std::atan2(y - p.y, x - p.x), walls);
        if (distance < 7.5 && std::abs(hit - distance) < 0.02)
        {
          points.emplace_back(x, y);
          break;
        }
      }
    }
  }
  return points;
}

/// What the node published while the bag played and after.
struct LoopOutputs
{
  std::mutex mutex;
  nav_msgs::OccupancyGrid::ConstPtr map;
  WifiMap::ConstPtr wifi_map;
  /// The map a merger holds: the newest whole wifi_map and the wifi_map_updates after it.
  std::size_t held_scans = 0;
  std::size_t wholes = 0, updates = 0, gaps = 0;
  geometry_msgs::Transform last_odom;  ///< odom -> base_link at the end of the loop
  ros::Time last_stamp;                ///< of the bag's last message
};

/// Plays the bag to the node as fast as replay_speed allows, with /clock, once it subscribed.
void playBag(ros::NodeHandle& nh, const std::string& bag_path, ros::Publisher& clock_pub,
             LoopOutputs& outputs)
{
  auto scan_pub = nh.advertise<sensor_msgs::LaserScan>("scan", 100);
  auto wifi_pub = nh.advertise<wifi_map_merge::WifiScan>("wifi", 100);
  auto tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  auto tf_static_pub = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 10, true);
  // Liveness bound only (the node loading), not a performance threshold.
  for (int i = 0;
       i < 1200 && (scan_pub.getNumSubscribers() == 0 || wifi_pub.getNumSubscribers() == 0 ||
                    tf_pub.getNumSubscribers() == 0);
       ++i)
    ros::WallDuration(0.05).sleep();
  ASSERT_GT(scan_pub.getNumSubscribers(), 0u) << "grid_mapper never subscribed to scan";
  ros::WallDuration(0.5).sleep();

  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  const double replay_speed = 2.0;
  ros::Time last = view.getBeginTime();
  rosgraph_msgs::Clock clock;
  for (const rosbag::MessageInstance& message : view)
  {
    ros::WallDuration((message.getTime() - last).toSec() / replay_speed).sleep();
    last = message.getTime();
    clock.clock = message.getTime();
    clock_pub.publish(clock);
    const std::string& topic = message.getTopic();
    if (topic == "/scan")
      scan_pub.publish(message.instantiate<sensor_msgs::LaserScan>());
    else if (topic == "/wifi")
      wifi_pub.publish(message.instantiate<wifi_map_merge::WifiScan>());
    else if (topic == "/tf")
    {
      const auto odom = message.instantiate<tf2_msgs::TFMessage>();
      outputs.last_odom = odom->transforms.at(0).transform;
      tf_pub.publish(odom);
    }
    else if (topic == "/tf_static")
      tf_static_pub.publish(message.instantiate<tf2_msgs::TFMessage>());
  }
  outputs.last_stamp = last;
}

/// Map -> odom composed with the last odometry is the robot's pose in the map at the end of
/// the loop, which is the start pose (the origin, facing +x), despite the odometry's drift.
void expectEndPoseAtStart(const tf2_ros::Buffer& tf_buffer,
                          const geometry_msgs::Transform& last_odom)
{
  tf2::Transform map_from_odom, odom_from_base;
  tf2::fromMsg(tf_buffer.lookupTransform("map", "odom", ros::Time(0)).transform, map_from_odom);
  tf2::fromMsg(last_odom, odom_from_base);
  const tf2::Transform end_pose = map_from_odom * odom_from_base;
  std::cout << "end pose in map: " << end_pose.getOrigin().x() << ", " << end_pose.getOrigin().y()
            << ", yaw " << tf2::getYaw(end_pose.getRotation())
            << " (odometry: " << last_odom.translation.x << ", " << last_odom.translation.y
            << ")\n";
  EXPECT_NEAR(end_pose.getOrigin().x(), 0.0, 0.1);
  EXPECT_NEAR(end_pose.getOrigin().y(), 0.0, 0.1);
  EXPECT_NEAR(tf2::getYaw(end_pose.getRotation()), 0.0, 0.05);
  EXPECT_GT(std::hypot(last_odom.translation.x, last_odom.translation.y), 0.2)
      << "the bag's odometry should have drifted (otherwise this checks nothing)";
}

/// The WiFi map: exactly the good scans (bad ones refused), each near the true position.
void expectWifiMapMatchesTruth(const WifiMap& wifi, const std::vector<TruthRow>& truth)
{
  EXPECT_EQ(wifi.map_name, "loop");
  EXPECT_EQ(wifi.header.frame_id, "map");
  ASSERT_EQ(wifi.scans.size(), truth.size());
  double sum_squared = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i)
  {
    const auto& scan = wifi.scans[i];
    EXPECT_NEAR(scan.stamp.toSec(), truth[i].stamp, 1e-3);
    const double error = std::hypot(scan.x - truth[i].x, scan.y - truth[i].y);
    sum_squared += error * error;
    worst = std::max(worst, error);
    EXPECT_LT(error, 0.3) << "scan " << i << " at " << truth[i].stamp;
    EXPECT_LT(scan.cluster, wifi.cluster_centroids.size());
    ASSERT_FALSE(scan.access_points.empty());
    for (const auto& ap : scan.access_points)
    {
      EXPECT_TRUE(wifi_map_merge::grid_mapper::normalizeBssid(ap.bssid) == ap.bssid) << ap.bssid;
      EXPECT_TRUE(std::isfinite(ap.rssi) && ap.rssi >= -120 && ap.rssi <= 0) << ap.rssi;
    }
  }
  const double rmse = std::sqrt(sum_squared / truth.size());
  std::cout << "WiFi positions vs truth: RMSE " << rmse << " m, worst " << worst << " m\n";
  EXPECT_LT(rmse, 0.2);
}

/// The map: occupied cells on the walls the laser saw, free cells along the path.
void expectMapMatchesWalls(const nav_msgs::OccupancyGrid& map)
{
  const auto wall_points = visibleWallPoints();
  ASSERT_GT(wall_points.size(), 200u);
  std::size_t on_wall = 0;
  for (const auto& [x, y] : wall_points) on_wall += occupiedNear(map, x, y, 0.1);
  const double wall_fraction = double(on_wall) / wall_points.size();
  std::size_t path_occupied = 0, path_points = 0;
  for (double t = 0; t < syn::loopDuration(); t += 0.2, ++path_points)
  {
    const auto p = syn::truthAt(t);
    path_occupied += cellValue(map, p.x, p.y) >= 65;
  }
  std::cout << "map: " << 100 * wall_fraction << " % of " << wall_points.size()
            << " visible wall points have an occupied cell within 0.1 m; " << path_occupied
            << " of " << path_points << " path points occupied\n";
  EXPECT_GT(wall_fraction, 0.9);
  EXPECT_EQ(path_occupied, 0u);
}

/// save_map writes the contract files, and offline `wmm slam` on the same bag gives the live
/// result: same scans at the same places.
void expectSavedFilesMatchOfflineSlam(const std::string& bag_path, std::size_t good_scans)
{
  const auto out =
      std::filesystem::temp_directory_path() / ("wmm_grid_rostest_" + std::to_string(::getpid()));
  wifi_map_merge::SaveMap save;
  save.request.directory = (out / "grid_loop").string();
  ASSERT_TRUE(ros::service::call("save_map", save));
  EXPECT_TRUE(save.response.success) << save.response.message;
  EXPECT_TRUE(std::filesystem::is_regular_file(out / "grid_loop" / "map.pgm"));
  EXPECT_TRUE(std::filesystem::is_regular_file(out / "grid_loop" / "map.yaml"));
  const auto saved =
      wifi_map_merge::readGridWifiCsv((out / "grid_loop" / "wifi.csv").string(), "loop");
  EXPECT_EQ(saved.scans.size(), good_scans);

  const std::string command = std::string(WMM_TOOL_PATH) + " slam " + bag_path +
                              " --name loop --out " + (out / "offline").string() + " > " +
                              (out / "offline.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const auto offline =
      wifi_map_merge::readGridWifiCsv((out / "offline" / "wifi.csv").string(), "loop");
  ASSERT_EQ(offline.scans.size(), saved.scans.size());
  for (std::size_t i = 0; i < saved.scans.size(); ++i)
  {
    EXPECT_DOUBLE_EQ(offline.scans[i].stamp, saved.scans[i].stamp);
    EXPECT_NEAR((offline.scans[i].position - saved.scans[i].position).norm(), 0.0, 1e-3)
        << "scan " << i;
    EXPECT_EQ(offline.scans[i].readings.size(), saved.scans[i].readings.size());
  }
  std::filesystem::remove_all(out);
}

/// The whole wifi_map, and its updates checked against the scans a merger would hold.
std::vector<ros::Subscriber> subscribeWifiMaps(ros::NodeHandle& nh, LoopOutputs& outputs)
{
  ros::Subscriber wifi_sub = nh.subscribe<WifiMap>("wifi_map", 1,
                                                   [&outputs](const WifiMap::ConstPtr& m)
                                                   {
                                                     std::lock_guard<std::mutex> l(outputs.mutex);
                                                     outputs.wifi_map = m;
                                                     outputs.held_scans = m->scans.size();
                                                     ++outputs.wholes;
                                                   });
  ros::Subscriber updates_sub = nh.subscribe<wifi_map_merge::WifiMapUpdate>(
      "wifi_map_updates", 16,
      [&outputs](const wifi_map_merge::WifiMapUpdate::ConstPtr& m)
      {
        std::lock_guard<std::mutex> l(outputs.mutex);
        ++outputs.updates;
        if (outputs.wholes == 0 || m->first_scan != outputs.held_scans)
          ++outputs.gaps;
        else
          outputs.held_scans += m->scans.size();
      });
  return {wifi_sub, updates_sub};
}

TEST(GridMapperNode, MapsTheLoopPublishesMapToOdomAndTheWifiMap)
{
  ros::init(ros::M_string(), "grid_mapper_rostest");
  ros::NodeHandle nh;
  std::string bag_path;
  ASSERT_TRUE(nh.getParam("grid_mapper_rostest/bag", bag_path));
  const std::string data_dir = std::filesystem::path(bag_path).parent_path().string();
  const auto truth = readTruth(data_dir + "/loop_wifi_truth.csv");
  ASSERT_GT(truth.size(), 20u);

  ros::AsyncSpinner spinner(2);
  spinner.start();
  LoopOutputs outputs;
  auto map_sub =
      nh.subscribe<nav_msgs::OccupancyGrid>("map", 1,
                                            [&](const nav_msgs::OccupancyGrid::ConstPtr& m)
                                            {
                                              std::lock_guard<std::mutex> l(outputs.mutex);
                                              outputs.map = m;
                                            });
  const std::vector<ros::Subscriber> wifi_subs = subscribeWifiMaps(nh, outputs);
  auto clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  ASSERT_NO_FATAL_FAILURE(playBag(nh, bag_path, clock_pub, outputs));

  // Keep the clock going so the node's timers publish the final map and WiFi map.
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);
  bool map_to_odom = false;
  WifiMap::ConstPtr final_wifi;
  nav_msgs::OccupancyGrid::ConstPtr final_map;
  rosgraph_msgs::Clock clock;
  clock.clock = outputs.last_stamp;
  for (int i = 0; i < 2400; ++i)
  {
    clock.clock += ros::Duration(0.1);
    clock_pub.publish(clock);
    ros::WallDuration(0.05).sleep();
    map_to_odom = map_to_odom || tf_buffer.canTransform("map", "odom", ros::Time(0));
    std::lock_guard<std::mutex> lock(outputs.mutex);
    if (outputs.wifi_map && outputs.wifi_map->scans.size() >= truth.size() && outputs.map &&
        outputs.map->header.stamp > outputs.last_stamp + ros::Duration(2.0) && map_to_odom)
    {
      final_wifi = outputs.wifi_map;
      final_map = outputs.map;
      break;
    }
  }
  ASSERT_TRUE(map_to_odom) << "no map -> odom on tf";
  expectEndPoseAtStart(tf_buffer, outputs.last_odom);
  ASSERT_TRUE(final_map) << "no map published after the bag";
  ASSERT_TRUE(final_wifi) << "the WiFi map never had all " << truth.size() << " good scans"
                          << (outputs.wifi_map
                                  ? ", last had " + std::to_string(outputs.wifi_map->scans.size())
                                  : "");
  expectWifiMapMatchesTruth(*final_wifi, truth);
  {
    // Between two whole maps only the added scans were sent, each after the map held then;
    // the whole map came again within wifi_map_full_period of the last one.
    std::lock_guard<std::mutex> lock(outputs.mutex);
    std::cout << "wifi_map: " << outputs.wholes << " whole, " << outputs.updates << " updates\n";
    EXPECT_EQ(outputs.gaps, 0u);
  }
  expectMapMatchesWalls(*final_map);
  expectSavedFilesMatchOfflineSlam(bag_path, truth.size());
}

}  // namespace
