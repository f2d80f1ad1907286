// The grid mapper's health on /diagnostics (docs/grid_mapper.md, "Diagnostics"): the laser and
// WiFi scan rates, the scans dropped for want of tf, the map's size. The statuses are built by
// free functions (tested without a node); GridMapperDiagnostics publishes them through
// diagnostic_updater.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <ros/ros.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>

#include "wifi_map_merge/grid_mapper/pipeline.h"

namespace wifi_map_merge
{
class InputRate;
class QuietUpdater;
}  // namespace wifi_map_merge

namespace wifi_map_merge::grid_mapper
{
/// What the grid mapper's statuses are made of, read under the node's lock.
struct GridMapperHealth
{
  PipelineCounters counters;
  std::size_t queued_scans = 0;  ///< laser scans waiting for their tf
  std::uint32_t map_width = 0;   ///< cells of the last ~map published; 0: none yet
  std::uint32_t map_height = 0;
  double map_resolution = 0.0;  ///< m per cell
};

/// "tf": WARN when laser scans were dropped since the previous report (`dropped_before`) for
/// want of odom -> base -> laser within tf_timeout s.
diagnostic_msgs::DiagnosticStatus gridMapperTfStatus(const GridMapperHealth& health,
                                                     std::size_t dropped_before, double tf_timeout);
/// "map": its size in cells and metres; WARN while no map is published yet.
diagnostic_msgs::DiagnosticStatus gridMapperMapStatus(const GridMapperHealth& health);

/// Publishes "laser scans", "WiFi scans" (rates and counters), "tf" and "map" every
/// ~diagnostic_period s (ROS time). Reads ~diagnostics_min_scan_rate (Hz, default 1) and
/// ~diagnostics_min_wifi_rate (Hz, default 0.1); throws std::invalid_argument naming them.
class GridMapperDiagnostics
{
 public:
  GridMapperDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh, double tf_timeout,
                        std::function<GridMapperHealth()> health);
  ~GridMapperDiagnostics();
  void onLaserScan();
  void onWifiScan();

 private:
  void update(const ros::TimerEvent&);

  std::function<GridMapperHealth()> health_;
  double tf_timeout_;
  std::unique_ptr<QuietUpdater> updater_;
  std::unique_ptr<InputRate> laser_rate_;
  std::unique_ptr<InputRate> wifi_rate_;
  std::mutex mutex_;  ///< what follows
  GridMapperHealth latest_;
  std::size_t dropped_before_ = 0;
  ros::Timer timer_;
};

}  // namespace wifi_map_merge::grid_mapper
