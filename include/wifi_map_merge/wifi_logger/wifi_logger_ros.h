// ROS glue of wifi_logger (one class, wrapped by the node `wifi_logger` and the nodelet
// `wifi_map_merge/WifiLoggerNodelet`): the WiFi log of a robot running any SLAM. Subscribes
// `wifi` (wifi_map_merge/WifiScan) and tf (map_frame -> odom_frame -> base_frame, whoever
// publishes them); publishes `wifi_map` (wifi_map_merge/WifiMap, latched, when it changed);
// serves `save_map` (wifi_map_merge/SaveMap: wifi.csv). Parameters: docs/wifi_logger.md.
#pragma once

#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "wifi_map_merge/SaveMap.h"
#include "wifi_map_merge/WifiMap.h"
#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/grid_mapper/wifi_map_publisher.h"
#include "wifi_map_merge/wifi_logger/tf_wifi_log.h"
#include "wifi_map_merge/wifi_logger/wifi_logger_diagnostics.h"

namespace wifi_map_merge
{
namespace wifi_logger
{
struct RosOptions
{
  std::string map_name = "a";  ///< grid_<map_name>, [a-z0-9_]+
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";
  TfWifiLogOptions log;
  double tf_cache_time = 3600.0;       ///< s of tf history kept to re-read the scans' poses
  double wifi_map_publish_rate = 1.0;  ///< Hz
  double wifi_map_full_period = 30.0;  ///< s between whole wifi_map at most (grid_mapper's)
  double log_throttle_period = 5.0;    ///< s between two log lines of the same kind
  std::string output_directory;        ///< save_map's default and the save on shutdown
  bool save_on_shutdown = true;
};

/// Reads and validates every ~parameter (ros_parameter.h); throws std::invalid_argument naming
/// the parameter to fix.
RosOptions readParams(const ros::NodeHandle& private_nh);

/// The running SLAM's transforms from a tf2 buffer.
class TfBufferSource : public TransformSource
{
 public:
  TfBufferSource(const tf2_ros::Buffer& buffer, const RosOptions& params);
  Lookup odomToBase(double stamp) const override;
  Lookup mapToOdom(double stamp) const override;
  std::optional<std::pair<double, Pose2D>> latestMapToOdom() const override;
  std::optional<std::pair<double, Pose2D>> latestOdomToBase() const override;

 private:
  std::optional<std::pair<double, Pose2D>> newest(const std::string& target,
                                                  const std::string& source) const;
  Lookup lookup(const std::string& target, const std::string& source, double stamp) const;
  const tf2_ros::Buffer& buffer_;
  const RosOptions& params_;
};

class WifiLoggerRos
{
 public:
  WifiLoggerRos(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~WifiLoggerRos();  ///< saves when ~save_on_shutdown

  /// Writes `directory`/wifi.csv (every scan decided: the newest map -> odom for those after it).
  void save(const std::string& directory);

 private:
  void onWifiScan(const WifiScan::ConstPtr& scan);
  void onPublishTimer(const ros::TimerEvent&);
  bool onSaveMap(SaveMap::Request& request, SaveMap::Response& response);

  RosOptions params_;
  std::mutex mutex_;  ///< nodelet callbacks may run on several threads
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  TfBufferSource source_;
  TfWifiLog log_;
  std::optional<double> last_stamp_;
  ros::Subscriber wifi_sub_;
  std::unique_ptr<grid_mapper::WifiMapPublisher> wifi_map_pub_;
  ros::ServiceServer save_srv_;
  ros::Timer publish_timer_;
  std::size_t accepted_ = 0, refused_ = 0;
  WifiLoggerHealth placement_;  ///< placed, pending, failed, jumps at the last publish timer
  std::unique_ptr<WifiLoggerDiagnostics> diagnostics_;  ///< /diagnostics; reads the above
};

}  // namespace wifi_logger
}  // namespace wifi_map_merge
