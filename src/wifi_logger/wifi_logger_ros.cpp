#include "wifi_map_merge/wifi_logger/wifi_logger_ros.h"

#include <tf2/utils.h>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/grid_mapper/wifi_msgs.h"
#include "wifi_map_merge/ros_parameter.h"
#include "wifi_map_merge/ros_save_service.h"

namespace wifi_map_merge
{
namespace wifi_logger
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

void require(bool ok, const std::string& message)
{
  if (!ok) throw std::invalid_argument(message);
}

void validateFrames(const RosOptions& p)
{
  for (const auto& [name, frame] :
       {std::pair{"~map_frame", p.map_frame}, std::pair{"~odom_frame", p.odom_frame},
        std::pair{"~base_frame", p.base_frame}})
    require(!frame.empty() && frame.front() != '/',
            std::string("parameter ") + name + " must be a non-empty frame id without '/'");
  require(
      p.map_frame != p.odom_frame && p.odom_frame != p.base_frame && p.map_frame != p.base_frame,
      "parameters ~map_frame, ~odom_frame and ~base_frame must be three different frames");
}

Pose2D toPose(const geometry_msgs::Transform& transform)
{
  return {transform.translation.x, transform.translation.y, tf2::getYaw(transform.rotation)};
}
}  // namespace

RosOptions readParams(const ros::NodeHandle& pnh)
{
  RosOptions p;
  p.map_name = readParameter(pnh, "map_name", p.map_name);
  p.map_frame = readParameter(pnh, "map_frame", p.map_frame);
  p.odom_frame = readParameter(pnh, "odom_frame", p.odom_frame);
  p.base_frame = readParameter(pnh, "base_frame", p.base_frame);
  p.log.jump_distance = readParameter(pnh, "jump_distance", p.log.jump_distance);
  p.log.jump_angle = readParameter(pnh, "jump_angle", p.log.jump_angle);
  p.log.max_extrapolation = readParameter(pnh, "max_extrapolation", p.log.max_extrapolation);
  p.log.clustering.max_diameter =
      readParameter(pnh, "cluster_max_diameter", p.log.clustering.max_diameter);
  const int min_size =
      readParameter(pnh, "cluster_min_size", static_cast<int>(p.log.clustering.min_size));
  require(min_size >= 1, "parameter ~cluster_min_size must be >= 1");
  p.log.clustering.min_size = static_cast<std::size_t>(min_size);
  p.tf_cache_time = readParameter(pnh, "tf_cache_time", p.tf_cache_time);
  p.wifi_map_publish_rate = readParameter(pnh, "wifi_map_publish_rate", p.wifi_map_publish_rate);
  p.wifi_map_full_period =
      readParameterAtLeast(pnh, "wifi_map_full_period", p.wifi_map_full_period, 0.0);
  p.log_throttle_period = readParameter(pnh, "log_throttle_period", p.log_throttle_period);
  p.output_directory = readParameter(pnh, "output_directory", p.output_directory);
  p.save_on_shutdown = readParameter(pnh, "save_on_shutdown", p.save_on_shutdown);

  require(isValidMapName(p.map_name),
          "parameter ~map_name '" + p.map_name + "' must match [a-z0-9_]+");
  validateFrames(p);
  require(p.tf_cache_time > 0.0, "parameter ~tf_cache_time must be > 0 seconds");
  require(p.wifi_map_publish_rate > 0.0, "parameter ~wifi_map_publish_rate must be > 0 Hz");
  require(p.log_throttle_period >= 0.0, "parameter ~log_throttle_period must be >= 0 seconds");
  try
  {
    validate(p.log);
  }
  catch (const std::invalid_argument& error)
  {
    throw std::invalid_argument(std::string("parameter ~") + error.what());
  }
  if (p.output_directory.empty()) p.output_directory = defaultOutputDirectory(p.map_name);
  return p;
}

// ---------------------------------------------------------------------------------------------
TfBufferSource::TfBufferSource(const tf2_ros::Buffer& buffer, const RosOptions& params)
    : buffer_(buffer), params_(params)
{
}

Lookup TfBufferSource::lookup(const std::string& target, const std::string& source,
                              double stamp) const
{
  Lookup result;
  const ros::Time time(stamp);
  std::string error;
  if (buffer_.canTransform(target, source, time, &error))
  {
    result.state = Lookup::State::kFound;
    result.pose = toPose(buffer_.lookupTransform(target, source, time).transform);
    return result;
  }
  // Not held at this stamp: still to come when after the newest transform held, gone otherwise.
  result.why = target + " <- " + source + ": " + error;
  result.state = Lookup::State::kNotYet;
  const auto latest = newest(target, source);
  if (latest && stamp < latest->first) result.state = Lookup::State::kGone;
  return result;
}

Lookup TfBufferSource::odomToBase(double stamp) const
{
  return lookup(params_.odom_frame, params_.base_frame, stamp);
}

Lookup TfBufferSource::mapToOdom(double stamp) const
{
  return lookup(params_.map_frame, params_.odom_frame, stamp);
}

std::optional<std::pair<double, Pose2D>> TfBufferSource::newest(const std::string& target,
                                                                const std::string& source) const
{
  if (!buffer_.canTransform(target, source, ros::Time(0))) return std::nullopt;
  const auto latest = buffer_.lookupTransform(target, source, ros::Time(0));
  return std::pair{latest.header.stamp.toSec(), toPose(latest.transform)};
}

std::optional<std::pair<double, Pose2D>> TfBufferSource::latestMapToOdom() const
{
  return newest(params_.map_frame, params_.odom_frame);
}

std::optional<std::pair<double, Pose2D>> TfBufferSource::latestOdomToBase() const
{
  return newest(params_.odom_frame, params_.base_frame);
}

// ---------------------------------------------------------------------------------------------
WifiLoggerRos::WifiLoggerRos(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : params_(readParams(private_nh)),
      tf_buffer_(ros::Duration(params_.tf_cache_time)),
      tf_listener_(tf_buffer_),
      source_(tf_buffer_, params_),
      log_(params_.log)
{
  wifi_map_pub_ = std::make_unique<grid_mapper::WifiMapPublisher>(nh, params_.wifi_map_full_period);
  wifi_sub_ = nh.subscribe("wifi", 50, &WifiLoggerRos::onWifiScan, this);
  save_srv_ = nh.advertiseService("save_map", &WifiLoggerRos::onSaveMap, this);
  publish_timer_ = nh.createTimer(ros::Duration(1.0 / params_.wifi_map_publish_rate),
                                  &WifiLoggerRos::onPublishTimer, this);
  diagnostics_ = std::make_unique<WifiLoggerDiagnostics>(nh, private_nh,
                                                         [this]
                                                         {
                                                           std::lock_guard<std::mutex> lock(mutex_);
                                                           WifiLoggerHealth health = placement_;
                                                           health.logged = accepted_;
                                                           health.refused = refused_;
                                                           return health;
                                                         });
  ROS_INFO_STREAM("wifi_logger: map '" << params_.map_name << "', poses from tf "
                                       << params_.map_frame << " -> " << params_.odom_frame
                                       << " -> " << params_.base_frame << ", saving to "
                                       << params_.output_directory);
}

WifiLoggerRos::~WifiLoggerRos()
{
  if (!params_.save_on_shutdown) return;
  try
  {
    save(params_.output_directory);
  }
  catch (const std::exception& error)
  {
    ROS_ERROR_STREAM("wifi_logger: saving on shutdown failed: " << error.what());
  }
}

void WifiLoggerRos::onWifiScan(const WifiScan::ConstPtr& scan)
{
  diagnostics_->onWifiScan();
  std::lock_guard<std::mutex> lock(mutex_);
  const double stamp = scan->header.stamp.toSec();
  std::ostringstream where;
  where.precision(12);
  where << "WiFi scan at " << stamp << " s (frame '" << scan->header.frame_id << "')";
  if (scan->header.frame_id.empty())
  {
    ++refused_;
    ROS_WARN_STREAM_THROTTLE(params_.log_throttle_period,
                             "wifi_logger: refused " << where.str() << ": empty frame_id");
    return;
  }
  const grid_mapper::WifiScanCheck check =
      grid_mapper::checkWifiScan(stamp, grid_mapper::toReadings(*scan), last_stamp_);
  if (!check.accepted)
  {
    ++refused_;
    ROS_WARN_STREAM_THROTTLE(params_.log_throttle_period,
                             "wifi_logger: refused " << where.str() << ": " << check.rejection);
    return;
  }
  for (const auto& dropped : check.dropped)
    ROS_WARN_STREAM_THROTTLE(params_.log_throttle_period,
                             "wifi_logger: " << where.str() << ": left out " << dropped);
  last_stamp_ = stamp;
  log_.addScan(*check.accepted);
  ++accepted_;
}

void WifiLoggerRos::onPublishTimer(const ros::TimerEvent&)
{
  std::lock_guard<std::mutex> lock(mutex_);
  log_.update(source_);
  const WifiSnapshot snapshot = log_.snapshot(params_.map_name, source_, false, &placement_.jumps);
  placement_.placed = snapshot.map.scans.size();
  placement_.pending = snapshot.pending;
  placement_.failed = snapshot.unplaced.size();
  // Republished whenever a scan was added (an update) or moved (whole), not otherwise.
  wifi_map_pub_->publish(
      grid_mapper::toWifiMapMsg(snapshot, log_.scans(), params_.map_frame, ros::Time::now()));
}

void WifiLoggerRos::save(const std::string& directory)
{
  std::lock_guard<std::mutex> lock(mutex_);
  log_.update(source_);
  std::size_t jumps = 0;
  const WifiSnapshot snapshot = log_.snapshot(params_.map_name, source_, true, &jumps);
  for (const auto& why : snapshot.unplaced)
    ROS_WARN_STREAM("wifi_logger: WiFi scan left out of wifi.csv: " << why);
  writeGridWifiCsv(snapshot.map, (std::filesystem::path(directory) / "wifi.csv").string());
  ROS_INFO_STREAM("wifi_logger: saved wifi.csv to "
                  << directory << " (" << snapshot.map.scans.size() << " scans placed, "
                  << snapshot.unplaced.size() << " left out, " << refused_ << " refused, " << jumps
                  << " map -> odom jumps)");
}

bool WifiLoggerRos::onSaveMap(SaveMap::Request& request, SaveMap::Response& response)
{
  return answerSaveMap("wifi_logger", request, params_.output_directory, response,
                       [this](const std::string& directory) { save(directory); });
}

}  // namespace wifi_logger
}  // namespace wifi_map_merge
