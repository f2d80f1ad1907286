// `wmm slam BAG --out DIR [--name NAME]`, `wmm slam --rawlog FILE [--wifi JOURNAL_DIR] --out DIR`
// and `wmm slam --journal DIR --out DIR`: the grid robot's front end offline. A bag goes
// through the same GridMapperPipeline as the live node, message by message in bag order, so
// it gives the live result.
#include <mrpt/io/CFileGZInputStream.h>
#include <mrpt/obs/CActionCollection.h>
#include <mrpt/obs/CActionRobotMovement2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/obs/CRawlog.h>
#include <mrpt/obs/CSensoryFrame.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/serialization/CArchive.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2/buffer_core.h>
#include <tf2_msgs/TFMessage.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/grid_mapper/conversions.h"
#include "wifi_map_merge/grid_mapper/pipeline.h"
#include "wifi_map_merge/tools/command.h"
#include "wifi_map_merge/tools/package_files.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
namespace gm = grid_mapper;

constexpr const char* kUsage =
    "usage: wmm slam BAG --out DIR [--name NAME] [--config INI] [--robot NS] [--scan-topic T]\n"
    "                [--wifi-topic T] [--odom-frame F] [--base-frame F] [--map-frame F]\n"
    "                (--robot NS: topics NS/scan, NS/wifi and frames NS/odom, NS/base_link, as\n"
    "                 in the bags of `wmm simulate`, docs/sim.md)\n"
    "       wmm slam --rawlog FILE --out DIR [--wifi JOURNAL_DIR] [--name NAME] [--config INI]\n"
    "       wmm slam --journal DIR --out DIR [--name NAME]   (rebuild wifi.csv after a crash)\n";

/// config/grid_mapper.ini, the file the launch file passes the node: the installed one, or the
/// source tree's for a devel space.
std::string defaultConfig()
{
  return packageFile("config/grid_mapper.ini", WMM_GRID_MAPPER_CONFIG);
}

/// `--robot NS` prefixes topics and frames with NS/ (a namespaced robot); explicit options win.
std::string robotPrefix(const OptionParser& options)
{
  const std::string robot = options.get("robot", "");
  return robot.empty() ? "" : robot + "/";
}

gm::PipelineParams paramsFrom(const OptionParser& options)
{
  gm::PipelineParams params;
  const std::string prefix = robotPrefix(options);
  params.map_name = options.get("name", "a");
  params.slam_config = options.get("config", defaultConfig());
  params.odom_frame = options.get("odom-frame", prefix + params.odom_frame);
  params.base_frame = options.get("base-frame", prefix + params.base_frame);
  params.map_frame = options.get("map-frame", params.map_frame);
  params.tf_timeout = options.getDouble("tf-timeout", params.tf_timeout);
  params.wifi.clustering.max_diameter =
      options.getDouble("cluster-max-diameter", params.wifi.clustering.max_diameter);
  return params;
}

void reportToStderr(gm::Severity severity, const std::string& line)
{
  if (severity != gm::Severity::kInfo) std::cerr << line << "\n";
}

int summarize(const gm::GridMapperPipeline& pipeline, const std::string& out)
{
  const auto& c = pipeline.counters();
  std::cout << "slam: " << c.laser_processed << " laser scans (" << c.laser_rejected
            << " refused), " << c.wifi_accepted << " WiFi scans (" << c.wifi_rejected
            << " refused, " << c.access_points_dropped << " access points left out) -> " << out
            << "\n";
  return 0;
}

void addTf(tf2::BufferCore& tf, const tf2_msgs::TFMessage& msg, bool is_static)
{
  for (const auto& transform : msg.transforms) tf.setTransform(transform, "bag", is_static);
}

int runBag(const std::string& bag_path, const OptionParser& options)
{
  const std::string out = options.get("out", "");
  gm::PipelineParams params = paramsFrom(options);
  params.journal_directory = out;
  // A cache long enough for any bag: tf is only looked up at scan stamps, in order.
  tf2::BufferCore tf(ros::Duration(3600.0));
  gm::GridMapperPipeline pipeline(params, tf, reportToStderr);
  const std::string scan_topic = options.get("scan-topic", robotPrefix(options) + "scan");
  const std::string wifi_topic = options.get("wifi-topic", robotPrefix(options) + "wifi");

  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  auto same_topic = [](const std::string& topic, const std::string& wanted)
  { return topic == wanted || topic == "/" + wanted; };
  for (const rosbag::MessageInstance& message : view)
  {
    const std::string& topic = message.getTopic();
    if (same_topic(topic, "tf") || same_topic(topic, "tf_static"))
    {
      if (const auto msg = message.instantiate<tf2_msgs::TFMessage>())
        addTf(tf, *msg, same_topic(topic, "tf_static"));
    }
    else if (same_topic(topic, scan_topic))
    {
      if (const auto msg = message.instantiate<sensor_msgs::LaserScan>())
        pipeline.addLaserScan(*msg);
    }
    else if (same_topic(topic, wifi_topic))
    {
      if (const auto msg = message.instantiate<WifiScan>()) pipeline.addWifiScan(*msg);
    }
    pipeline.processReady();
  }
  pipeline.processReady();
  if (pipeline.counters().laser_processed + pipeline.counters().laser_rejected == 0)
  {
    std::string topics;
    for (const auto* connection : view.getConnections())
      topics += " " + connection->topic + " (" + connection->datatype + ")";
    throw std::runtime_error(bag_path + ": no sensor_msgs/LaserScan on topic '" + scan_topic +
                             "' (use --scan-topic or --robot); the bag has:" + topics);
  }
  pipeline.save(out);
  return summarize(pipeline, out);
}

/// Rawlogs carry odometry either as increments (action/observation format) or as absolute
/// CObservationOdometry poses; both are turned into an odom -> base_link tf at each scan.
int runRawlog(const std::string& rawlog_path, const OptionParser& options)
{
  const std::string out = options.get("out", "");
  gm::PipelineParams params = paramsFrom(options);
  params.journal_directory = out;
  tf2::BufferCore tf(ros::Duration(3600.0));
  gm::GridMapperPipeline pipeline(params, tf, reportToStderr);

  mrpt::io::CFileGZInputStream file;
  if (!file.open(rawlog_path)) throw std::runtime_error("cannot read rawlog " + rawlog_path);
  auto archive = mrpt::serialization::archiveFrom(file);
  mrpt::poses::CPose2D odometry;
  std::size_t entry = 0;
  auto publishOdometry = [&](double stamp)
  {
    geometry_msgs::TransformStamped odom;
    odom.header.stamp.fromSec(stamp);
    odom.header.frame_id = params.odom_frame;
    odom.child_frame_id = params.base_frame;
    odom.transform.translation.x = odometry.x();
    odom.transform.translation.y = odometry.y();
    odom.transform.rotation.z = std::sin(odometry.phi() / 2);
    odom.transform.rotation.w = std::cos(odometry.phi() / 2);
    tf.setTransform(odom, "rawlog");
  };
  auto feedScan = [&](const mrpt::obs::CObservation2DRangeScan& obs)
  {
    const double stamp = mrpt::Clock::toDouble(obs.timestamp);
    publishOdometry(stamp);
    const std::string laser_frame = obs.sensorLabel.empty() ? "laser" : obs.sensorLabel;
    geometry_msgs::TransformStamped mount;
    mount.header.frame_id = params.base_frame;
    mount.child_frame_id = laser_frame;
    mount.transform.translation.x = obs.sensorPose.x();
    mount.transform.translation.y = obs.sensorPose.y();
    mount.transform.rotation.w = 1.0;
    // The scan's own centre angle goes into the LaserScan angles below.
    tf.setTransform(mount, "rawlog", true);
    sensor_msgs::LaserScan scan;
    scan.header.stamp.fromSec(stamp);
    scan.header.frame_id = laser_frame;
    const std::size_t n = obs.getScanSize();
    const double yaw = obs.sensorPose.yaw();
    scan.angle_min = static_cast<float>(yaw - obs.aperture / 2);
    scan.angle_increment = n > 1 ? obs.aperture / (n - 1) : 0.0f;
    scan.angle_max = scan.angle_min + scan.angle_increment * (n - 1);
    scan.range_min = 0.01f;
    scan.range_max = obs.maxRange;
    for (std::size_t i = 0; i < n; ++i)
      scan.ranges.push_back(obs.getScanRangeValidity(i) ? obs.getScanRange(i)
                                                        : std::numeric_limits<float>::quiet_NaN());
    if (!obs.rightToLeft) std::reverse(scan.ranges.begin(), scan.ranges.end());
    pipeline.addLaserScan(scan);
    pipeline.processReady();
  };
  for (;;)
  {
    mrpt::obs::CActionCollection::Ptr action;
    mrpt::obs::CSensoryFrame::Ptr frame;
    mrpt::obs::CObservation::Ptr observation;
    if (!mrpt::obs::CRawlog::getActionObservationPairOrObservation(archive, action, frame,
                                                                   observation, entry))
      break;
    if (observation)
    {
      if (const auto odo = std::dynamic_pointer_cast<mrpt::obs::CObservationOdometry>(observation))
        odometry = odo->odometry;
      else if (const auto laser =
                   std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(observation))
        feedScan(*laser);
      continue;
    }
    if (action)
      if (const auto motion = action->getBestMovementEstimation())
        odometry = odometry + motion->poseChange->getMeanVal();
    if (frame)
      for (const auto& obs : *frame)
        if (const auto laser = std::dynamic_pointer_cast<mrpt::obs::CObservation2DRangeScan>(obs))
          feedScan(*laser);
  }
  if (options.has("wifi"))
  {
    // WiFi scans journaled by a live run (wifi_journal.csv), in the rawlog's time base.
    const gm::WifiLog journal = gm::readJournal(options.get("wifi", ""), params.wifi);
    for (const auto& scan : journal.scans())
    {
      WifiScan msg;
      msg.header.stamp.fromSec(scan.stamp);
      msg.header.frame_id = params.base_frame;
      msg.access_points = gm::toAccessPointMsgs(scan.access_points);
      pipeline.addWifiScan(msg);
    }
  }
  pipeline.save(out);
  return summarize(pipeline, out);
}

int runJournal(const std::string& journal, const OptionParser& options)
{
  const std::string out = options.get("out", "");
  const gm::PipelineParams params = paramsFrom(options);
  const gm::WifiLog log = gm::readJournal(journal, params.wifi);
  std::filesystem::create_directories(out);
  log.writeCsv((std::filesystem::path(out) / "wifi.csv").string(), params.map_name);
  std::cout << "slam: rebuilt wifi.csv of " << log.scans().size() << " journaled scans -> " << out
            << "\n";
  return 0;
}

int slamCommand(const CommandArgs& args)
{
  const OptionParser options(args);
  const std::string out = options.get("out", "");
  const std::size_t inputs =
      options.positional().size() + options.has("rawlog") + options.has("journal");
  if (options.has("help") || out.empty() || inputs != 1)
  {
    std::cerr << kUsage << "(--config defaults to " << defaultConfig() << ")\n";
    return options.has("help") ? 0 : 2;
  }
  if (!isValidMapName(options.get("name", "a")))
    throw std::invalid_argument("--name must match [a-z0-9_]+");
  if (options.has("rawlog")) return runRawlog(options.get("rawlog", ""), options);
  if (options.has("journal")) return runJournal(options.get("journal", ""), options);
  return runBag(options.positional().front(), options);
}
}  // namespace

WMM_REGISTER_COMMAND("slam", "occupancy-grid SLAM + WiFi log of a laser robot's bag or rawlog",
                     slamCommand);

}  // namespace tools
}  // namespace wifi_map_merge
