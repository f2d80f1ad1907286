// wifi_logger's health on /diagnostics (docs/wifi_logger.md, "Diagnostics"): the WiFi scan
// rate, the scans logged and refused, the tf lookups that failed, the map -> odom jumps. The
// statuses are built by free functions (tested without a node); WifiLoggerDiagnostics
// publishes them through diagnostic_updater.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <ros/ros.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>

namespace wifi_map_merge
{
class InputRate;
class QuietUpdater;
}  // namespace wifi_map_merge

namespace wifi_map_merge::wifi_logger
{
/// What wifi_logger's statuses are made of, read under the node's lock.
struct WifiLoggerHealth
{
  std::size_t logged = 0;   ///< WiFi scans accepted into the log
  std::size_t refused = 0;  ///< WiFi scans refused (empty frame, time going back, no reading)
  // As of the last ~wifi_map update:
  std::size_t placed = 0;
  std::size_t pending = 0;  ///< waiting for their transforms
  std::size_t failed = 0;   ///< tf lookups failed: transforms gone, the scan cannot be placed
  std::size_t jumps = 0;    ///< map -> odom jumps (SLAM corrections) applied to earlier scans
};

/// "tf": WARN when more scans failed their tf lookups than at the previous report
/// (`failed_before`), OK otherwise.
diagnostic_msgs::DiagnosticStatus wifiLoggerTfStatus(const WifiLoggerHealth& health,
                                                     std::size_t failed_before);

/// Publishes "WiFi scans" (rate, logged, refused) and "tf" every ~diagnostic_period s (ROS
/// time). Reads ~diagnostics_min_wifi_rate (Hz, default 0.1); throws std::invalid_argument
/// naming it.
class WifiLoggerDiagnostics
{
 public:
  WifiLoggerDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh,
                        std::function<WifiLoggerHealth()> health);
  ~WifiLoggerDiagnostics();
  void onWifiScan();

 private:
  void update(const ros::TimerEvent&);

  std::function<WifiLoggerHealth()> health_;
  std::unique_ptr<QuietUpdater> updater_;
  std::unique_ptr<InputRate> wifi_rate_;
  std::mutex mutex_;  ///< what follows
  WifiLoggerHealth latest_;
  std::size_t failed_before_ = 0;
  ros::Timer timer_;
};

}  // namespace wifi_map_merge::wifi_logger
