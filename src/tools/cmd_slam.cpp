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
#include "wifi_map_merge/tools/progress_bar.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
namespace gm = grid_mapper;

/// config/grid_mapper.ini, the file the launch file passes the node: the installed one, or the
/// source tree's for a devel space.
std::string defaultConfig()
{
  return packageFile("config/grid_mapper.ini", WMM_GRID_MAPPER_CONFIG);
}

/// The options of `wmm slam`; empty topics and frames follow --robot.
struct SlamArguments
{
  std::string bag, rawlog, journal, out, name = "a", config = defaultConfig(), robot;
  std::string scan_topic, wifi_topic, odom_frame, base_frame, map_frame = "map", wifi;
  gm::PipelineOptions defaults;

  explicit SlamArguments(CommandLine& cli)
  {
    cli.positional("BAG", bag, "a rosbag with the laser scans, tf and the WiFi scans", false);
    cli.option("--rawlog", rawlog, "an MRPT rawlog instead of a bag");
    cli.option("--journal", journal, "rebuild wifi.csv from a journal folder after a crash");
    cli.option("--out", out, "the folder to write (grid_<name>/ files)", true);
    cli.option("--name", name, "the map's name, [a-z0-9_]+");
    cli.option("--config", config, "the SLAM configuration (.ini)");
    cli.option("--robot", robot,
               "namespace NS: topics NS/scan, NS/wifi and frames NS/odom, NS/base_link, as in "
               "the bags of `wmm simulate` (docs/sim.md)");
    cli.option("--scan-topic", scan_topic, "the LaserScan topic (default: [NS/]scan)");
    cli.option("--wifi-topic", wifi_topic, "the WifiScan topic (default: [NS/]wifi)");
    cli.option("--odom-frame", odom_frame, "default: [NS/]odom");
    cli.option("--base-frame", base_frame, "default: [NS/]base_link");
    cli.option("--map-frame", map_frame, "the map frame");
    cli.option("--tf-timeout", defaults.tf_timeout, "s of message time a scan may wait for tf");
    cli.option("--cluster-max-diameter", defaults.wifi.clustering.max_diameter,
               "metres: largest WiFi scan cluster");
    cli.option("--wifi", wifi, "with --rawlog: the WiFi journal folder of a live run");
    cli.footer("(--config defaults to " + defaultConfig() + ")");
  }

  /// `--robot NS` prefixes topics and frames with NS/ (a namespaced robot); explicit ones win.
  std::string prefixed(const std::string& given, const std::string& name) const
  {
    return !given.empty() ? given : (robot.empty() ? "" : robot + "/") + name;
  }

  gm::PipelineOptions params() const
  {
    gm::PipelineOptions params = defaults;
    params.map_name = name;
    params.slam_config = config;
    params.odom_frame = prefixed(odom_frame, defaults.odom_frame);
    params.base_frame = prefixed(base_frame, defaults.base_frame);
    params.map_frame = map_frame;
    return params;
  }
};

/// The pipeline's warnings and errors on stderr, each on a line of its own beside the bar.
gm::Reporter reportToStderr(ProgressReporter& progress)
{
  return [&progress](gm::Severity severity, const std::string& line)
  {
    if (severity == gm::Severity::kInfo) return;
    progress.interrupt();
    std::cerr << line << "\n";
  };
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

int runBag(const std::string& bag_path, const SlamArguments& options, ProgressReporter& progress)
{
  const std::string& out = options.out;
  gm::PipelineOptions params = options.params();
  params.journal_directory = out;
  // A cache long enough for any bag: tf is only looked up at scan stamps, in order.
  tf2::BufferCore tf(ros::Duration(3600.0));
  gm::GridMapperPipeline pipeline(params, tf, reportToStderr(progress));
  const std::string scan_topic = options.prefixed(options.scan_topic, "scan");
  const std::string wifi_topic = options.prefixed(options.wifi_topic, "wifi");

  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  rosbag::View view(bag);
  auto same_topic = [](const std::string& topic, const std::string& wanted)
  { return topic == wanted || topic == "/" + wanted; };
  ProgressStage stage(progress.sinkPointer(), "slam " + bag_path, view.size());
  for (const rosbag::MessageInstance& message : view)
  {
    stage.advance();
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
  stage.finish();
  if (pipeline.counters().laser_processed + pipeline.counters().laser_rejected == 0)
  {
    std::string topics;
    for (const auto* connection : view.getConnections())
      topics += " " + connection->topic + " (" + connection->datatype + ")";
    throw std::runtime_error(bag_path + ": no sensor_msgs/LaserScan on topic '" + scan_topic +
                             "' (use --scan-topic or --robot); the bag has:" + topics);
  }
  asStage(progress, "write " + out, [&] { pipeline.save(out); });
  return summarize(pipeline, out);
}

/// A rawlog's range scan as a LaserScan in `frame` (the scan's centre angle in its angles, its
/// mount's translation on tf).
sensor_msgs::LaserScan toLaserScan(const mrpt::obs::CObservation2DRangeScan& obs, double stamp,
                                   const std::string& frame)
{
  sensor_msgs::LaserScan scan;
  scan.header.stamp.fromSec(stamp);
  scan.header.frame_id = frame;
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
  return scan;
}

/// WiFi scans journaled by a live run (wifi_journal.csv), in the rawlog's time base.
void addJournaledWifi(gm::GridMapperPipeline& pipeline, const std::string& journal_path,
                      const gm::PipelineOptions& params)
{
  const gm::WifiLog journal = gm::readJournal(journal_path, params.wifi);
  for (const auto& scan : journal.scans())
  {
    WifiScan msg;
    msg.header.stamp.fromSec(scan.stamp);
    msg.header.frame_id = params.base_frame;
    msg.access_points = gm::toAccessPointMsgs(scan.access_points);
    pipeline.addWifiScan(msg);
  }
}

/// Rawlogs carry odometry either as increments (action/observation format) or as absolute
/// CObservationOdometry poses; both are turned into an odom -> base_link tf at each scan.
int runRawlog(const std::string& rawlog_path, const SlamArguments& options,
              ProgressReporter& progress)
{
  const std::string& out = options.out;
  gm::PipelineOptions params = options.params();
  params.journal_directory = out;
  tf2::BufferCore tf(ros::Duration(3600.0));
  gm::GridMapperPipeline pipeline(params, tf, reportToStderr(progress));
  // A compressed rawlog does not tell its count of entries: one stage of one item.
  ProgressStage stage(progress.sinkPointer(), "slam " + rawlog_path, 1);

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
    pipeline.addLaserScan(toLaserScan(obs, stamp, laser_frame));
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
  if (!options.wifi.empty()) addJournaledWifi(pipeline, options.wifi, params);
  stage.finish();
  asStage(progress, "write " + out, [&] { pipeline.save(out); });
  return summarize(pipeline, out);
}

int runJournal(const std::string& journal, const SlamArguments& options)
{
  const std::string& out = options.out;
  const gm::PipelineOptions params = options.params();
  const gm::WifiLog log = gm::readJournal(journal, params.wifi);
  std::filesystem::create_directories(out);
  log.writeCsv((std::filesystem::path(out) / "wifi.csv").string(), params.map_name);
  std::cout << "slam: rebuilt wifi.csv of " << log.scans().size() << " journaled scans -> " << out
            << "\n";
  return 0;
}

int slamCommand(const CommandArgs& args)
{
  CommandLine cli("slam",
                  "The grid robot's front end offline: occupancy-grid SLAM + WiFi log of a laser "
                  "robot's bag (or rawlog), as the live node makes them; or wifi.csv rebuilt "
                  "from a journal.");
  const SlamArguments options(cli);
  const ProgressArguments progress_arguments(cli);
  if (!cli.parse(args)) return 0;
  const int inputs = !options.bag.empty() + !options.rawlog.empty() + !options.journal.empty();
  if (inputs != 1) throw UsageError("give one input: BAG, --rawlog FILE or --journal DIR");
  if (!isValidMapName(options.name)) throw std::invalid_argument("--name must match [a-z0-9_]+");
  if (!options.journal.empty()) return runJournal(options.journal, options);
  ProgressReporter progress(std::cerr, progress_arguments.mode());
  if (!options.rawlog.empty()) return runRawlog(options.rawlog, options, progress);
  return runBag(options.bag, options, progress);
}
}  // namespace

WMM_REGISTER_COMMAND("slam", "occupancy-grid SLAM + WiFi log of a laser robot's bag or rawlog",
                     slamCommand);

}  // namespace tools
}  // namespace wifi_map_merge
