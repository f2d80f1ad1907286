#include "wifi_map_merge/grid_mapper/grid_mapper_ros.h"

#include <geometry_msgs/TransformStamped.h>
#include <cstdlib>
#include <filesystem>

#include "wifi_map_merge/grid_mapper/conversions.h"
#include "wifi_map_merge/ros_parameter.h"
#include "wifi_map_merge/ros_save_service.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
namespace
{
std::string defaultOutputDirectory(const std::string& map_name)
{
  const char* ros_home = std::getenv("ROS_HOME");
  const char* home = std::getenv("HOME");
  const std::filesystem::path base =
      ros_home ? ros_home : (std::filesystem::path(home ? home : "/tmp") / ".ros");
  return (base / "wifi_map_merge" / ("grid_" + map_name)).string();
}
}  // namespace

RosOptions readParams(const ros::NodeHandle& pnh)
{
  RosOptions params;
  PipelineOptions& p = params.pipeline;
  p.map_name = readParameter(pnh, "map_name", p.map_name);
  p.map_frame = readParameter(pnh, "map_frame", p.map_frame);
  p.odom_frame = readParameter(pnh, "odom_frame", p.odom_frame);
  p.base_frame = readParameter(pnh, "base_frame", p.base_frame);
  p.slam_config = readParameter(pnh, "slam_config", p.slam_config);
  p.tf_timeout = readParameter(pnh, "tf_timeout", p.tf_timeout);
  p.log_throttle_period = readParameter(pnh, "log_throttle_period", p.log_throttle_period);
  p.wifi.max_interpolation_gap =
      readParameter(pnh, "max_interpolation_gap", p.wifi.max_interpolation_gap);
  p.wifi.max_extrapolation = readParameter(pnh, "max_extrapolation", p.wifi.max_extrapolation);
  p.wifi.clustering.max_diameter =
      readParameter(pnh, "cluster_max_diameter", p.wifi.clustering.max_diameter);
  p.wifi.clustering.min_size = static_cast<std::size_t>(readParameterAtLeast(
      pnh, "cluster_min_size", static_cast<int>(p.wifi.clustering.min_size), 1));
  params.output_directory = readParameter<std::string>(pnh, "output_directory", "");
  params.journal = readParameter(pnh, "journal", params.journal);
  params.save_on_shutdown = readParameter(pnh, "save_on_shutdown", params.save_on_shutdown);
  params.map_publish_rate =
      readParameterAtLeast(pnh, "map_publish_rate", params.map_publish_rate, 0.0, true);
  params.wifi_map_publish_rate =
      readParameterAtLeast(pnh, "wifi_map_publish_rate", params.wifi_map_publish_rate, 0.0, true);
  params.wifi_map_full_period =
      readParameterAtLeast(pnh, "wifi_map_full_period", params.wifi_map_full_period, 0.0);
  params.tf_publish_rate =
      readParameterAtLeast(pnh, "tf_publish_rate", params.tf_publish_rate, 0.0, true);
  params.transform_tolerance =
      readParameterAtLeast(pnh, "transform_tolerance", params.transform_tolerance, 0.0);

  validate(p);
  if (params.output_directory.empty()) params.output_directory = defaultOutputDirectory(p.map_name);
  if (params.journal) p.journal_directory = params.output_directory;
  return params;
}

GridMapperRos::GridMapperRos(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : params_(readParams(private_nh)), tf_listener_(tf_buffer_)
{
  auto sink = [](Severity severity, const std::string& line)
  {
    if (severity == Severity::kError)
      ROS_ERROR_STREAM(line);
    else if (severity == Severity::kWarning)
      ROS_WARN_STREAM(line);
    else
      ROS_INFO_STREAM(line);
  };
  pipeline_ = std::make_unique<GridMapperPipeline>(params_.pipeline, tf_buffer_, sink);
  map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  wifi_map_pub_ = std::make_unique<WifiMapPublisher>(nh, params_.wifi_map_full_period);
  scan_sub_ = nh.subscribe("scan", 50, &GridMapperRos::onLaserScan, this);
  wifi_sub_ = nh.subscribe("wifi", 50, &GridMapperRos::onWifiScan, this);
  save_srv_ = nh.advertiseService("save_map", &GridMapperRos::onSaveMap, this);
  process_timer_ = nh.createTimer(ros::Duration(0.05), &GridMapperRos::onProcessTimer, this);
  map_timer_ = nh.createTimer(ros::Duration(1.0 / params_.map_publish_rate),
                              &GridMapperRos::onMapTimer, this);
  wifi_map_timer_ = nh.createTimer(ros::Duration(1.0 / params_.wifi_map_publish_rate),
                                   &GridMapperRos::onWifiMapTimer, this);
  tf_timer_ =
      nh.createTimer(ros::Duration(1.0 / params_.tf_publish_rate), &GridMapperRos::onTfTimer, this);
  diagnostics_ =
      std::make_unique<GridMapperDiagnostics>(nh, private_nh, params_.pipeline.tf_timeout,
                                              [this]
                                              {
                                                std::lock_guard<std::mutex> lock(mutex_);
                                                GridMapperHealth health = map_health_;
                                                health.counters = pipeline_->counters();
                                                health.queued_scans = pipeline_->queuedScans();
                                                return health;
                                              });
  ROS_INFO_STREAM("grid_mapper: map '" << params_.pipeline.map_name << "', SLAM config "
                                       << params_.pipeline.slam_config << ", saving to "
                                       << params_.output_directory);
}

GridMapperRos::~GridMapperRos()
{
  if (!params_.save_on_shutdown) return;
  try
  {
    save(params_.output_directory);
  }
  catch (const std::exception& error)
  {
    // The journal in output_directory still holds every WiFi scan and SLAM pose.
    ROS_ERROR_STREAM("grid_mapper: saving on shutdown failed: " << error.what());
  }
}

void GridMapperRos::save(const std::string& directory)
{
  std::lock_guard<std::mutex> lock(mutex_);
  pipeline_->save(directory);
  const auto& counters = pipeline_->counters();
  ROS_INFO_STREAM("grid_mapper: saved map.yaml, map.pgm, wifi.csv to "
                  << directory << " (" << counters.laser_processed << " laser scans, "
                  << counters.wifi_accepted << " WiFi scans accepted, " << counters.wifi_rejected
                  << " refused)");
}

void GridMapperRos::processQueued()
{
  if (!pipeline_->processReady().empty()) publishMapToOdom();
}

void GridMapperRos::onLaserScan(const sensor_msgs::LaserScan::ConstPtr& scan)
{
  diagnostics_->onLaserScan();
  std::lock_guard<std::mutex> lock(mutex_);
  pipeline_->addLaserScan(*scan);
  processQueued();
}

void GridMapperRos::onWifiScan(const WifiScan::ConstPtr& scan)
{
  diagnostics_->onWifiScan();
  std::lock_guard<std::mutex> lock(mutex_);
  pipeline_->addWifiScan(*scan);
}

void GridMapperRos::onProcessTimer(const ros::TimerEvent&)
{
  std::lock_guard<std::mutex> lock(mutex_);
  processQueued();
}

void GridMapperRos::onMapTimer(const ros::TimerEvent&)
{
  std::lock_guard<std::mutex> lock(mutex_);
  // Refreshed at ~map_publish_rate (stamped now) once the first scan is in, changed or not,
  // so a late subscriber and a stale-map watchdog both see a live map.
  if (pipeline_->counters().laser_processed == 0) return;
  const nav_msgs::OccupancyGrid grid = pipeline_->occupancyGrid(ros::Time::now());
  map_pub_.publish(grid);
  map_health_.map_width = grid.info.width;
  map_health_.map_height = grid.info.height;
  map_health_.map_resolution = grid.info.resolution;
}

void GridMapperRos::onWifiMapTimer(const ros::TimerEvent&)
{
  std::lock_guard<std::mutex> lock(mutex_);
  pipeline_->refreshKeyframes();
  // Republished whenever a scan was added or a SLAM correction moved one, not otherwise.
  wifi_map_pub_->publish(pipeline_->wifiMapMsg(ros::Time::now(), false));
}

void GridMapperRos::onTfTimer(const ros::TimerEvent&)
{
  std::lock_guard<std::mutex> lock(mutex_);
  publishMapToOdom();
}

void GridMapperRos::publishMapToOdom()
{
  const auto map_to_odom = pipeline_->mapToOdom();
  if (!map_to_odom) return;
  geometry_msgs::TransformStamped transform;
  transform.header.frame_id = params_.pipeline.map_frame;
  transform.child_frame_id = params_.pipeline.odom_frame;
  // Future-dated like gmapping/slam_toolbox so that lookups at "now" find it.
  transform.header.stamp = ros::Time::now() + ros::Duration(params_.transform_tolerance);
  // tf2 drops (and warns about) a second transform at the same stamp: with simulated time the
  // clock may not advance between two sends.
  if (transform.header.stamp <= last_tf_stamp_) return;
  last_tf_stamp_ = transform.header.stamp;
  transform.transform = toTransformMsg(*map_to_odom);
  tf_broadcaster_.sendTransform(transform);
}

bool GridMapperRos::onSaveMap(SaveMap::Request& request, SaveMap::Response& response)
{
  return answerSaveMap("grid_mapper", request, params_.output_directory, response,
                       [this](const std::string& directory) { save(directory); });
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
