// Everything the grid robot's front end does with its messages, shared by the live node and
// the offline `wmm slam`: checks each LaserScan and WifiScan, looks odometry up in a tf buffer
// at each scan's stamp, runs the SLAM, places WiFi scans, journals, and saves the contract
// files. It neither subscribes nor publishes: the ROS glue (GridMapperRos) and the bag reader
// feed it the same messages in the same order, so both give the same result.
#pragma once

#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wifi_map_merge/WifiMap.h"
#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/grid_mapper/grid_mapper.h"
#include "wifi_map_merge/grid_mapper/wifi_log.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
struct PipelineOptions
{
  std::string map_name = "a";     ///< grid_<map_name>, [a-z0-9_]+
  std::string map_frame = "map";  ///< REP-105 frames
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  std::string slam_config;  ///< MRPT .ini (config/grid_mapper.ini)
  WifiLogOptions wifi;
  double tf_timeout = 1.0;           ///< s of message time a scan may wait for its tf
  double log_throttle_period = 5.0;  ///< s between two log lines of the same kind
  std::string journal_directory;     ///< empty: no journal
};

/// Throws std::invalid_argument naming the parameter (as the node calls it) to fix.
void validate(const PipelineOptions& params);

enum class Severity
{
  kInfo,
  kWarning,
  kError
};
using Reporter = std::function<void(Severity, const std::string&)>;

/// Repeats of one kind of problem are reported once per period of message time, with a count
/// of those left out, so a broken sensor cannot flood the log.
class ThrottledReporter
{
 public:
  ThrottledReporter(Reporter sink, double period) : sink_(std::move(sink)), period_(period) {}
  void report(Severity severity, const std::string& kind, double stamp, const std::string& text);

 private:
  struct Kind
  {
    double last_reported = 0.0;
    std::size_t suppressed = 0;
  };
  Reporter sink_;
  double period_;
  double clock_ = -1e300;  ///< latest stamp seen: time going backwards must not unthrottle
  std::map<std::string, Kind> kinds_;
};

/// Appends every accepted WiFi scan and every SLAM pose to CSV files as they come, flushed
/// line by line, so a crash loses nothing (wmm slam --journal rebuilds wifi.csv from them).
class Journal
{
 public:
  explicit Journal(const std::string& directory);  ///< keeps a previous journal aside
  void append(const WifiScanRecord& scan);
  void append(const SlamStep& step);

  static constexpr const char* kWifiFile = "wifi_journal.csv";
  static constexpr const char* kTrajectoryFile = "trajectory_journal.csv";

 private:
  std::ofstream wifi_;
  std::ofstream trajectory_;
};

/// Reads a journal back into a WiFi log (poses as journaled). Throws InputError.
WifiLog readJournal(const std::string& directory, const WifiLogOptions& params);

struct PipelineCounters
{
  std::size_t laser_processed = 0;
  std::size_t laser_rejected = 0;
  std::size_t laser_tf_dropped = 0;  ///< of laser_rejected: no tf within tf_timeout
  std::size_t wifi_accepted = 0;
  std::size_t wifi_rejected = 0;
  std::size_t access_points_dropped = 0;
};

class GridMapperPipeline
{
 public:
  /// Throws std::invalid_argument / std::runtime_error for bad parameters or configuration.
  GridMapperPipeline(const PipelineOptions& params, const tf2::BufferCore& tf, Reporter reporter);

  /// Checks and queues a scan until its odometry is in the tf buffer.
  void addLaserScan(const sensor_msgs::LaserScan& scan);
  /// Runs the SLAM on every queued scan whose tf is known; drops (and reports) a scan whose
  /// tf is still unknown tf_timeout after it. Returns what was processed.
  std::vector<SlamStep> processReady();
  /// Checks, journals and logs a WiFi scan; false when it was refused.
  bool addWifiScan(const WifiScan& scan);

  /// Reads the SLAM's current keyframe poses into the WiFi log (after a correction).
  void refreshKeyframes();
  WifiLog::Snapshot wifiSnapshot(bool final_pose) const;
  WifiMap wifiMapMsg(const ros::Time& stamp, bool final_pose) const;
  nav_msgs::OccupancyGrid occupancyGrid(const ros::Time& stamp) const;
  /// map -> odom from the latest SLAM pose and its odometry; empty before the first scan.
  std::optional<Pose2D> mapToOdom() const;
  /// map.pgm, map.yaml, wifi.csv (scans after the last pose decided) and trajectory.csv.
  void save(const std::string& directory);

  const PipelineOptions& params() const { return params_; }
  const PipelineCounters& counters() const { return counters_; }
  const WifiLog& wifiLog() const { return wifi_log_; }
  std::size_t queuedScans() const { return queue_.size(); }
  /// Latest stamp of any message received (the clock of throttled logging).
  double latestStamp() const { return latest_stamp_; }

 private:
  struct QueuedScan
  {
    sensor_msgs::LaserScan scan;
  };
  bool tfReady(const QueuedScan& queued, std::string* error) const;
  SlamStep process(const QueuedScan& queued);

  PipelineOptions params_;
  const tf2::BufferCore& tf_;
  ThrottledReporter log_;
  GridMapper mapper_;
  WifiLog wifi_log_;
  std::unique_ptr<Journal> journal_;
  std::deque<QueuedScan> queue_;
  std::optional<double> last_laser_stamp_;
  std::optional<double> last_wifi_stamp_;
  double latest_stamp_ = 0.0;
  PipelineCounters counters_;
};

}  // namespace grid_mapper
}  // namespace wifi_map_merge
