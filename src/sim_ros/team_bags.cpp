#include "team_bags.h"

#include <cv_bridge/cv_bridge.h>
#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>

#include <boost/make_shared.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

#include "conversions.h"
#include "wifi_map_merge/core/pose2.h"
#include "wifi_map_merge/sim/rng.h"

namespace wifi_map_merge
{
namespace sim_ros
{
namespace
{
namespace fs = std::filesystem;

constexpr std::uint64_t kBagStream = 0x6261677300000000ULL;  // "bags": apart from the team's

struct Frames
{
  explicit Frames(const std::string& ns)
      : odom(ns + "/odom"), base(ns + "/base_link"), laser(ns + "/laser"), camera(ns + "/camera")
  {
  }
  std::string odom, base, laser, camera;
};

/// The image noise of a frame depends on its stamp only, so the view at a vertex and the bag's
/// frame at the same instant have the same pixels.
sim::Rng imageRng(std::uint64_t seed, double stamp)
{
  return sim::Rng(
      seed ^ (static_cast<std::uint64_t>(std::llround(stamp * 1000.0)) * 0x9e3779b97f4a7c15ULL));
}

std::string format(const char* pattern, double a, double b = 0, double c = 0, double d = 0,
                   double e = 0, double f = 0, double g = 0)
{
  char line[256];
  std::snprintf(line, sizeof line, pattern, a, b, c, d, e, f, g);
  return line;
}

void writeText(const fs::path& path, const std::string& text)
{
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out.flush()) throw std::runtime_error(path.string() + ": cannot write");
}

void writePng(const fs::path& path, const cv::Mat& image)
{
  if (!cv::imwrite(path.string(), image))
    throw std::runtime_error(path.string() + ": cannot write");
}

/// Instants of a sequence start + k / rate up to `end` (inclusive, to within a microsecond).
std::vector<double> ticks(double start, double end, double rate)
{
  std::vector<double> stamps;
  for (std::size_t k = 0;; ++k)
  {
    const double stamp = start + static_cast<double>(k) / rate;
    if (stamp > end + 1e-6) break;
    stamps.push_back(stamp);
  }
  return stamps;
}

/// One robot's bag and side files; the messages are written in time order.
class RobotRecorder
{
 public:
  RobotRecorder(const sim::SimulatedTeam& team, const sim::RobotRun& robot,
                const BagOptions& options, std::uint64_t seed, const fs::path& directory)
      : team_(team),
        robot_(robot),
        options_(options),
        ns_(robotNamespace(robot)),
        frames_(ns_),
        rng_(seed),
        image_seed_(sim::Rng(seed).fork(3).next()),
        directory_(directory)
  {
    camera_params_ = options.camera;
    camera_params_.mount_height = options.camera_mount.z;
    summary_.robot = ns_;
    summary_.path = (directory / "bags" / (ns_ + ".bag")).string();
  }

  BagSummary record()
  {
    bag_.open(summary_.path, rosbag::bagmode::Write);
    sim::Rng odom_rng = rng_.fork(1), laser_rng = rng_.fork(2);
    const double start = robot_.start_stamp;
    const double end = robot_.stamps.back();
    writeStaticTransforms(start);

    sim::WheelOdometry odometry(toOdomFrame(robot_.poseAt(start)), options_.odometry, odom_rng);
    sim::Pose2 previous = odometry.estimate();
    const std::vector<double> sensor = ticks(start, end, options_.sensor_rate_hz);
    const std::vector<double> camera =
        robot_.camera ? ticks(start, end, options_.camera_rate_hz) : std::vector<double>{};
    std::size_t s = 0, w = 0, c = 0;
    // Merge the three streams by stamp; at equal stamps odometry first, then WiFi, then images.
    while (s < sensor.size() || w < robot_.stamps.size() || c < camera.size())
    {
      const double ts = s < sensor.size() ? sensor[s] : INFINITY;
      const double tw = w < robot_.stamps.size() ? robot_.stamps[w] : INFINITY;
      const double tc = c < camera.size() ? camera[c] : INFINITY;
      if (ts <= tw && ts <= tc)
      {
        const sim::Pose2& estimate = odometry.update(toOdomFrame(robot_.poseAt(ts)), odom_rng);
        writeSensorTick(ts, estimate, previous, s == 0 ? 0.0 : 1.0 / options_.sensor_rate_hz,
                        laser_rng);
        previous = estimate;
        ++s;
      }
      else if (tw <= tc)
        writeWifi(w++);
      else
        writeImage(camera[c++]);
    }
    bag_.close();
    writeText(directory_ / "truth" / ("poses_" + ns_ + ".csv"),
              "stamp,x,y,theta,odom_x,odom_y,odom_theta\n" + poses_.str());
    if (robot_.camera && options_.write_images) writeCameraFiles();
    return summary_;
  }

 private:
  /// The odom frame of a grid robot is its grid map's frame (truth/frames.csv), so that a map
  /// built from the bag is comparable with the dataset's grid_<map>; the camera robot's is the
  /// world frame.
  sim::Pose2 toOdomFrame(const sim::Pose2& world) const
  {
    if (robot_.camera) return world;
    return sim::Pose2{robot_.frame.toMap(world.position),
                      wrapAngle(world.heading + robot_.frame.theta)};
  }

  void writeStaticTransforms(double stamp)
  {
    tf2_msgs::TFMessage message;
    const ros::Time time(stamp);
    if (robot_.camera)
    {
      const Mount& m = options_.camera_mount;
      // REP 103 optical frame: z forward, x right, y down.
      message.transforms.push_back(toTransform(m.x, m.y, m.z, -M_PI / 2, 0.0, m.yaw - M_PI / 2,
                                               time, frames_.base, frames_.camera));
    }
    else
    {
      const Mount& m = options_.laser_mount;
      message.transforms.push_back(
          toTransform(m.x, m.y, m.z, 0.0, 0.0, m.yaw, time, frames_.base, frames_.laser));
    }
    // A connection header of our own replaces rosbag's: it must carry the type as well. The
    // caller id is the robot's own: rosbag play keeps one latched publisher per caller id and
    // topic, so the bags of a team played together latch every robot's static transforms, not
    // only the last bag's (a node that subscribes late would miss the others' sensor frames).
    auto header = boost::make_shared<ros::M_string>();
    (*header)["type"] = ros::message_traits::datatype(message);
    (*header)["md5sum"] = ros::message_traits::md5sum(message);
    (*header)["message_definition"] = ros::message_traits::definition(message);
    (*header)["callerid"] = "/" + ns_ + "/wmm_simulate";
    (*header)["latching"] = "1";
    bag_.write("/tf_static", time, message, header);
  }

  void writeSensorTick(double stamp, const sim::Pose2& estimate, const sim::Pose2& previous,
                       double dt, sim::Rng& laser_rng)
  {
    const ros::Time time(stamp);
    // The twist is what the wheels measured over the last period, in base_link.
    double forward = 0.0, turn = 0.0;
    if (dt > 0.0)
    {
      const Eigen::Vector2d d = estimate.position - previous.position;
      forward = (std::cos(previous.heading) * d.x() + std::sin(previous.heading) * d.y()) / dt;
      turn = wrapAngle(estimate.heading - previous.heading) / dt;
    }
    bag_.write("/" + ns_ + "/odom", time,
               toOdometry(estimate, forward, turn, time, frames_.odom, frames_.base));
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(toTransform(estimate.position.x(), estimate.position.y(), 0.0, 0.0, 0.0,
                                        estimate.heading, time, frames_.odom, frames_.base));
    bag_.write("/tf", time, tf);
    ++summary_.odometry;

    const sim::Pose2 truth = robot_.poseAt(stamp);
    poses_ << format("%.3f,%.4f,%.4f,%.5f,%.4f,%.4f,%.5f\n", stamp, truth.position.x(),
                     truth.position.y(), truth.heading, estimate.position.x(),
                     estimate.position.y(), estimate.heading);
    if (robot_.camera) return;
    const Mount& m = options_.laser_mount;
    const std::vector<float> ranges = sim::simulateLaser(
        team_.world, sim::mountedPose(truth, m.x, m.y, m.yaw), options_.laser, laser_rng);
    bag_.write(
        "/" + ns_ + "/scan", time,
        toLaserScan(ranges, options_.laser, time, frames_.laser, 1.0 / options_.sensor_rate_hz));
    ++summary_.laser_scans;
  }

  void writeWifi(std::size_t index)
  {
    const ros::Time time(robot_.stamps[index]);
    bag_.write("/" + ns_ + "/wifi", time,
               toWifiScan(robot_.scans[index], team_.radio, time, frames_.base));
    ++summary_.wifi_scans;
  }

  cv::Mat render(double stamp) const
  {
    const Mount& m = options_.camera_mount;
    sim::Rng rng = imageRng(image_seed_, stamp);
    return sim::renderView(team_.world, sim::mountedPose(robot_.poseAt(stamp), m.x, m.y, m.yaw),
                           camera_params_, rng);
  }

  void writeImage(double stamp)
  {
    const ros::Time time(stamp);
    const cv::Mat image = render(stamp);
    std_msgs::Header header;
    header.stamp = time;
    header.frame_id = frames_.camera;
    bag_.write("/" + ns_ + "/camera/image_raw", time,
               *cv_bridge::CvImage(header, "mono8", image).toImageMsg());
    bag_.write("/" + ns_ + "/camera/camera_info", time,
               toCameraInfo(camera_params_, time, frames_.camera));
    if (options_.write_images)
    {
      const fs::path images = directory_ / "camera" / "images";
      fs::create_directories(images);
      char name[32];
      std::snprintf(name, sizeof name, "%06zu.png", summary_.images);
      writePng(images / name, image);
      const sim::Pose2 pose = sim::mountedPose(robot_.poseAt(stamp), options_.camera_mount.x,
                                               options_.camera_mount.y, options_.camera_mount.yaw);
      stamps_ << name << format(",%.3f\n", stamp);
      image_poses_ << name
                   << format(",%.3f,%.4f,%.4f,%.5f\n", stamp, pose.position.x(), pose.position.y(),
                             pose.heading);
    }
    ++summary_.images;
  }

  /// stamps.csv and images.csv of the frames, wifi.csv of the scans, and the views at the
  /// vertices for the dataset's appearance_<name>/images/.
  void writeCameraFiles()
  {
    const fs::path camera = directory_ / "camera";
    fs::create_directories(camera / "images");
    writeText(camera / "images" / "stamps.csv", "file,stamp\n" + stamps_.str());
    writeText(camera / "images.csv", "file,stamp,x,y,theta\n" + image_poses_.str());
    std::ostringstream wifi;
    wifi << "stamp,bssid,rssi\n";
    for (std::size_t i = 0; i < robot_.stamps.size(); ++i)
    {
      const std::string stamp = format("%.3f", robot_.stamps[i]);
      if (robot_.scans[i].empty()) wifi << stamp << ",,\n";
      for (const WifiReading& r : team_.radio.toReadings(robot_.scans[i]))
        wifi << stamp << "," << r.bssid << format(",%.0f\n", r.rssi);
    }
    writeText(camera / "wifi.csv", wifi.str());
    const fs::path vertex_images = directory_ / ("appearance_" + robot_.name) / "images";
    fs::create_directories(vertex_images);
    for (std::size_t i = 0; i < robot_.stamps.size(); ++i)
      writePng(vertex_images / (std::to_string(i) + ".png"), render(robot_.stamps[i]));
  }

  const sim::SimulatedTeam& team_;
  const sim::RobotRun& robot_;
  const BagOptions& options_;
  const std::string ns_;
  const Frames frames_;
  sim::Rng rng_;
  const std::uint64_t image_seed_;
  const fs::path directory_;
  sim::CameraOptions camera_params_;
  rosbag::Bag bag_;
  BagSummary summary_;
  std::ostringstream poses_, stamps_, image_poses_;
};
}  // namespace

void BagOptions::validate() const
{
  const auto require = [](bool ok, const std::string& what)
  {
    if (!ok) throw std::invalid_argument("simulate: " + what);
  };
  require(sensor_rate_hz > 0.0 && sensor_rate_hz <= 100.0, "sensor-rate must be in (0, 100] Hz");
  require(camera_rate_hz > 0.0 && camera_rate_hz <= 30.0, "camera-rate must be in (0, 30] Hz");
  require(laser.beams >= 2 && laser.angle_max > laser.angle_min,
          "laser needs >= 2 beams and angle_max > angle_min");
  require(laser.range_min >= 0.0 && laser.range_max > laser.range_min,
          "laser range_max must exceed range_min");
  require(camera.width >= 16 && camera.height >= 16, "camera image must be at least 16x16");
  require(camera_mount.z > 0.0 && camera_mount.z < camera.wall_height,
          "camera height must be inside the walls' height");
}

std::string robotNamespace(const sim::RobotRun& robot)
{
  if (robot.camera) return "camera_robot";
  return robot.name == "a" ? "grid_robot" : "grid_robot_" + robot.name;
}

std::vector<BagSummary> writeTeamBags(const sim::SimulatedTeam& team, const BagOptions& options,
                                      std::uint64_t seed, const std::string& directory)
{
  options.validate();
  const fs::path root(directory);
  fs::create_directories(root / "bags");
  fs::create_directories(root / "truth");
  sim::Rng streams(seed ^ kBagStream);
  std::vector<BagSummary> summaries;
  for (const sim::RobotRun& robot : team.robots)
  {
    if (robot.stamps.empty())
      throw std::invalid_argument("simulate: robot " + robot.name + " has no scan");
    const std::uint64_t robot_seed = streams.fork(summaries.size() + 1).next();
    summaries.push_back(RobotRecorder(team, robot, options, robot_seed, root).record());
  }
  return summaries;
}

}  // namespace sim_ros
}  // namespace wifi_map_merge
