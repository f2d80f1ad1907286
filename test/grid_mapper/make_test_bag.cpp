// Writes the grid mapper's synthetic test bag and its ground truth:
//   wmm_grid_mapper_make_bag test/data/grid_mapper
// gives loop.bag (LaserScan `scan` 10 Hz, tf odom -> base_link 20 Hz with drifting odometry,
// tf_static base_link -> laser, WifiScan `wifi` 1 Hz including one bad scan of each kind),
// loop_trajectory_truth.csv (stamp,x,y,yaw at every laser stamp) and loop_wifi_truth.csv
// (stamp,x,y of every WiFi scan the grid mapper must keep) and loop_walls.csv (the floor plan).
// Deterministic (fixed seed).
#include <rosbag/bag.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <random>

#include "synthetic_room.h"
#include "wifi_map_merge/WifiScan.h"

namespace
{
namespace syn = wifi_map_merge::grid_mapper::synthetic;
constexpr double kT0 = 100.0;  // bag time of the start (0 is an invalid ROS time)
constexpr double kLaserPeriod = 0.1;
constexpr double kOdomPeriod = 0.05;
constexpr double kWifiPeriod = 1.0;
constexpr int kBeams = 180;
constexpr double kLaserX = 0.1;  // laser mounted 10 cm ahead of base_link

geometry_msgs::TransformStamped transform(double stamp, const std::string& parent,
                                          const std::string& child, double x, double y, double yaw)
{
  geometry_msgs::TransformStamped t;
  t.header.stamp.fromSec(stamp);
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = x;
  t.transform.translation.y = y;
  t.transform.rotation.z = std::sin(yaw / 2);
  t.transform.rotation.w = std::cos(yaw / 2);
  return t;
}

struct Writer
{
  rosbag::Bag bag;
  std::mt19937 rng{42};
  std::ofstream wifi_truth;

  double gauss(double sigma) { return std::normal_distribution<double>(0.0, sigma)(rng); }

  void laser(double t, const syn::TruthPose& pose, const std::vector<syn::Segment>& walls,
             bool all_nan)
  {
    sensor_msgs::LaserScan scan;
    scan.header.stamp.fromSec(kT0 + t);
    scan.header.frame_id = "laser";
    scan.angle_increment = static_cast<float>(2 * M_PI / kBeams);
    scan.angle_min = static_cast<float>(-M_PI);
    scan.angle_max = static_cast<float>(-M_PI + (kBeams - 1) * scan.angle_increment);
    scan.range_min = 0.1f;
    scan.range_max = 8.0f;
    scan.scan_time = kLaserPeriod;
    const double lx = pose.x + kLaserX * std::cos(pose.yaw),
                 ly = pose.y + kLaserX * std::sin(pose.yaw);
    std::uniform_real_distribution<double> uniform(0, 1);
    for (int i = 0; i < kBeams; ++i)
    {
      const double angle = pose.yaw + scan.angle_min + i * scan.angle_increment;
      double range = syn::rayCast(lx, ly, angle, walls) + gauss(0.01);
      if (all_nan || uniform(rng) < 0.01) range = std::numeric_limits<double>::quiet_NaN();
      scan.ranges.push_back(static_cast<float>(range));
    }
    bag.write("/scan", scan.header.stamp, scan);
  }

  void wifi(double receive, double stamp, const std::string& frame,
            std::vector<wifi_map_merge::WifiAccessPoint> aps)
  {
    wifi_map_merge::WifiScan scan;
    scan.header.stamp.fromSec(kT0 + stamp);
    scan.header.frame_id = frame;
    scan.access_points = std::move(aps);
    ros::Time when;
    when.fromSec(kT0 + receive);
    bag.write("/wifi", when, scan);
  }

  std::vector<wifi_map_merge::WifiAccessPoint> heard(const syn::TruthPose& pose)
  {
    std::vector<wifi_map_merge::WifiAccessPoint> aps;
    for (const auto& ap : syn::accessPoints())
    {
      const double rssi = std::round(syn::meanRssi(ap, pose.x, pose.y) + gauss(2.0));
      if (rssi < -90) continue;  // too weak to be heard
      wifi_map_merge::WifiAccessPoint msg;
      msg.bssid = ap.bssid;
      msg.ssid = ap.ssid;
      msg.frequency = ap.frequency;
      msg.rssi = static_cast<float>(rssi);
      aps.push_back(msg);
    }
    return aps;
  }
};
/// The scan whose frame tf does not know: refused.
constexpr int kUnknownFrameTick = 25;

/// Spoils the WiFi scans of a few ticks the way real drivers do; returns whether the grid
/// mapper must keep the scan (a refused one is left out of the truth).
bool spoilScan(int wifi_tick, std::vector<wifi_map_merge::WifiAccessPoint>& aps)
{
  switch (wifi_tick)
  {
    case 5:  // NaN RSSI everywhere: refused
      for (auto& ap : aps) ap.rssi = std::numeric_limits<float>::quiet_NaN();
      return false;
    case 9:  // one RSSI out of range: that access point left out, the scan kept
      aps.front().rssi = 7.0f;
      return true;
    case 13:  // empty: refused
      aps.clear();
      return false;
    case 17:  // malformed BSSIDs: refused
      for (auto& ap : aps) ap.bssid = "a4:2b:8c:00:00";
      return false;
    case 21:  // upper-case BSSIDs are normalised, the scan kept
      for (auto& ap : aps)
        for (auto& c : ap.bssid) c = static_cast<char>(std::toupper(c));
      return true;
    case kUnknownFrameTick:  // unknown frame: refused
      return false;
    default:
      return true;
  }
}

/// The floor plan, for test/grid_mapper/evaluate_quality.py (same columns as maps/*_walls.csv).
void writeFloorPlan(const std::string& path, const std::vector<syn::Segment>& walls)
{
  std::ofstream plan(path);
  plan << "x0,y0,x1,y1\n" << std::fixed << std::setprecision(3);
  for (const auto& s : walls) plan << s.x0 << "," << s.y0 << "," << s.x1 << "," << s.y1 << "\n";
}
}  // namespace

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: wmm_grid_mapper_make_bag OUT_DIR\n";
    return 2;
  }
  const std::string dir = argv[1];
  Writer w;
  w.bag.open(dir + "/loop.bag", rosbag::bagmode::Write);
  w.bag.setCompression(rosbag::compression::BZ2);
  w.wifi_truth.open(dir + "/loop_wifi_truth.csv");
  w.wifi_truth << "stamp,x,y\n" << std::fixed << std::setprecision(4);
  std::ofstream trajectory_truth(dir + "/loop_trajectory_truth.csv");
  trajectory_truth << "stamp,x,y,yaw\n" << std::fixed << std::setprecision(4);

  const auto walls = syn::segments();
  writeFloorPlan(dir + "/loop_walls.csv", walls);
  tf2_msgs::TFMessage static_tf;
  static_tf.transforms.push_back(transform(kT0, "base_link", "laser", kLaserX, 0.0, 0.0));
  w.bag.write("/tf_static", ros::Time(kT0), static_tf);

  // Odometry: integrated with a 3 % speed gain, a yaw-rate gain and bias, and noise.
  double ox = 0, oy = 0, oyaw = 0;
  const double duration = syn::loopDuration();
  const double dt = 0.005;
  int odom_tick = 0, laser_tick = 0, wifi_tick = 0;
  const double laser_offset = 0.003, wifi_offset = 0.537;
  for (double t = 0.0; t <= duration + 1e-9; t += dt)
  {
    const syn::TruthPose truth = syn::truthAt(t);
    if (t >= odom_tick * kOdomPeriod - 1e-9)
    {
      tf2_msgs::TFMessage odom;
      odom.transforms.push_back(transform(kT0 + t, "odom", "base_link", ox, oy, oyaw));
      w.bag.write("/tf", odom.transforms[0].header.stamp, odom);
      ++odom_tick;
    }
    if (t >= laser_tick * kLaserPeriod + laser_offset - 1e-9)
    {
      const double stamp = laser_tick * kLaserPeriod + laser_offset;
      const bool all_nan = laser_tick == 150;  // one scan without any valid range
      w.laser(stamp, syn::truthAt(stamp), walls, all_nan);
      if (!all_nan)
      {
        const auto p = syn::truthAt(stamp);
        trajectory_truth << kT0 + stamp << "," << p.x << "," << p.y << "," << p.yaw << "\n";
      }
      ++laser_tick;
    }
    const double wifi_stamp = wifi_tick * kWifiPeriod + wifi_offset;
    if (t >= wifi_stamp + 0.2 && wifi_stamp < duration - 0.5)  // received 0.2 s after the scan
    {
      const auto p = syn::truthAt(wifi_stamp);
      auto aps = w.heard(p);
      const bool kept = spoilScan(wifi_tick, aps);
      w.wifi(t, wifi_stamp, wifi_tick == kUnknownFrameTick ? "wifi_antenna_unknown" : "base_link",
             aps);
      if (kept) w.wifi_truth << kT0 + wifi_stamp << "," << p.x << "," << p.y << "\n";
      if (wifi_tick == 30)  // time going backwards: a stale copy of an old scan, refused
        w.wifi(t + 0.05, wifi_stamp - 2.5, "base_link", w.heard(syn::truthAt(wifi_stamp - 2.5)));
      ++wifi_tick;
    }
    // Integrate the odometry to t + dt.
    const double v = truth.v * 1.03 + (truth.v > 0 ? w.gauss(0.01) : 0.0);
    const double yaw_rate = truth.w * 0.97 + (truth.v > 0 ? 0.015 + w.gauss(0.01) : 0.0);
    ox += v * std::cos(oyaw) * dt;
    oy += v * std::sin(oyaw) * dt;
    oyaw = std::atan2(std::sin(oyaw + yaw_rate * dt), std::cos(oyaw + yaw_rate * dt));
  }
  w.bag.close();
  std::cout << "wrote " << dir << "/loop.bag: " << laser_tick << " laser scans, " << wifi_tick
            << " WiFi scans, " << odom_tick << " odometry transforms\n";
  return 0;
}
