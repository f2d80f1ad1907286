// ROS glue of the grid robot's front end (one class, wrapped by the node `grid_mapper` and the
// nodelet `wifi_map_merge/GridMapperNodelet`). Subscribes `scan` (sensor_msgs/LaserScan),
// `wifi` (wifi_map_merge/WifiScan) and tf (odom -> base_link); publishes `map`
// (nav_msgs/OccupancyGrid, latched), `wifi_map` (wifi_map_merge/WifiMap, latched) and
// map -> odom on tf; serves `save_map` (wifi_map_merge/SaveMap). Parameters: docs/grid_mapper.md.
#pragma once

#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "wifi_map_merge/SaveMap.h"
#include "wifi_map_merge/grid_mapper/grid_mapper_diagnostics.h"
#include "wifi_map_merge/grid_mapper/pipeline.h"
#include "wifi_map_merge/grid_mapper/wifi_map_publisher.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
struct RosOptions
{
  PipelineOptions pipeline;
  std::string output_directory;  ///< where save_map saves by default, and the journal
  bool journal = true;
  bool save_on_shutdown = true;
  double map_publish_rate = 0.5;  ///< Hz
  double wifi_map_publish_rate = 1.0;
  /// s, at most, between two whole wifi_map (the scans added between go on wifi_map_updates);
  /// 0: every change whole.
  double wifi_map_full_period = 30.0;
  double tf_publish_rate = 20.0;
  double transform_tolerance = 0.1;  ///< s added to map -> odom stamps
};

/// Reads every parameter from the private node handle; throws std::invalid_argument naming
/// the parameter to fix.
RosOptions readParams(const ros::NodeHandle& private_nh);

class GridMapperRos
{
 public:
  GridMapperRos(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~GridMapperRos();  ///< saves when ~save_on_shutdown

  /// Saves map.yaml, map.pgm, wifi.csv (and trajectory.csv) to `directory`.
  void save(const std::string& directory);

 private:
  void onLaserScan(const sensor_msgs::LaserScan::ConstPtr& scan);
  void onWifiScan(const WifiScan::ConstPtr& scan);
  void onProcessTimer(const ros::TimerEvent&);
  void onMapTimer(const ros::TimerEvent&);
  void onWifiMapTimer(const ros::TimerEvent&);
  void onTfTimer(const ros::TimerEvent&);
  bool onSaveMap(SaveMap::Request& request, SaveMap::Response& response);
  void processQueued();
  void publishMapToOdom();

  RosOptions params_;
  std::mutex mutex_;  ///< nodelet callbacks may run on several threads
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  std::unique_ptr<GridMapperPipeline> pipeline_;
  GridMapperHealth map_health_;                         ///< the size of the last ~map, under mutex_
  std::unique_ptr<GridMapperDiagnostics> diagnostics_;  ///< /diagnostics; reads pipeline_
  ros::Subscriber scan_sub_, wifi_sub_;
  ros::Publisher map_pub_;
  std::unique_ptr<WifiMapPublisher> wifi_map_pub_;
  ros::ServiceServer save_srv_;
  ros::Timer process_timer_, map_timer_, wifi_map_timer_, tf_timer_;
  ros::Time last_tf_stamp_;  ///< of the last map -> odom sent
};

}  // namespace grid_mapper
}  // namespace wifi_map_merge
