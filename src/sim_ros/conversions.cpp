#include "conversions.h"

#include <tf2/LinearMath/Quaternion.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

namespace wifi_map_merge
{
namespace sim_ros
{
sensor_msgs::LaserScan toLaserScan(const std::vector<float>& ranges,
                                   const sim::LaserOptions& params, const ros::Time& stamp,
                                   const std::string& frame, double scan_time)
{
  sensor_msgs::LaserScan scan;
  scan.header.stamp = stamp;
  scan.header.frame_id = frame;
  scan.angle_min = static_cast<float>(params.angle_min);
  scan.angle_max = static_cast<float>(params.angle_max);
  scan.angle_increment = static_cast<float>(params.angleIncrement());
  scan.time_increment = 0.0f;  // the simulated sweep is instantaneous
  scan.scan_time = static_cast<float>(scan_time);
  scan.range_min = static_cast<float>(params.range_min);
  scan.range_max = static_cast<float>(params.range_max);
  scan.ranges = ranges;
  return scan;
}

nav_msgs::Odometry toOdometry(const sim::Pose2& pose, double forward_speed, double turn_rate,
                              const ros::Time& stamp, const std::string& frame,
                              const std::string& child_frame)
{
  nav_msgs::Odometry odometry;
  odometry.header.stamp = stamp;
  odometry.header.frame_id = frame;
  odometry.child_frame_id = child_frame;
  odometry.pose.pose.position.x = pose.position.x();
  odometry.pose.pose.position.y = pose.position.y();
  tf2::Quaternion q;
  q.setRPY(0.0, 0.0, pose.heading);
  odometry.pose.pose.orientation = tf2::toMsg(q);
  odometry.twist.twist.linear.x = forward_speed;
  odometry.twist.twist.angular.z = turn_rate;
  // Diagonal covariances: x, y, yaw uncertain, the rest of the planar robot fixed.
  for (const int i : {0, 7}) odometry.pose.covariance[i] = 0.01;
  for (const int i : {14, 21, 28}) odometry.pose.covariance[i] = 1e6;
  odometry.pose.covariance[35] = 0.005;
  odometry.twist.covariance[0] = 0.001;
  odometry.twist.covariance[35] = 0.001;
  return odometry;
}

geometry_msgs::TransformStamped toTransform(double x, double y, double z, double roll, double pitch,
                                            double yaw, const ros::Time& stamp,
                                            const std::string& parent, const std::string& child)
{
  geometry_msgs::TransformStamped transform;
  transform.header.stamp = stamp;
  transform.header.frame_id = parent;
  transform.child_frame_id = child;
  transform.transform.translation.x = x;
  transform.transform.translation.y = y;
  transform.transform.translation.z = z;
  tf2::Quaternion q;
  q.setRPY(roll, pitch, yaw);
  transform.transform.rotation = tf2::toMsg(q);
  return transform;
}

wifi_map_merge::WifiScan toWifiScan(const std::vector<sim::ApReading>& readings,
                                    const sim::RadioModel& radio, const ros::Time& stamp,
                                    const std::string& frame)
{
  wifi_map_merge::WifiScan scan;
  scan.header.stamp = stamp;
  scan.header.frame_id = frame;
  for (const sim::ApReading& reading : readings)
  {
    const sim::AccessPoint& ap = radio.accessPoints().at(reading.access_point);
    wifi_map_merge::WifiAccessPoint out;
    out.bssid = ap.bssid;
    out.ssid = ap.ssid;
    out.frequency = ap.frequency_mhz;
    out.rssi = static_cast<float>(reading.rssi);
    scan.access_points.push_back(out);
  }
  return scan;
}

sensor_msgs::CameraInfo toCameraInfo(const sim::CameraOptions& params, const ros::Time& stamp,
                                     const std::string& frame)
{
  sensor_msgs::CameraInfo info;
  info.header.stamp = stamp;
  info.header.frame_id = frame;
  info.width = static_cast<std::uint32_t>(params.width);
  info.height = static_cast<std::uint32_t>(params.height);
  info.distortion_model = "plumb_bob";
  info.D = {0.0, 0.0, 0.0, 0.0, 0.0};
  // Square pixels: the renderer uses one focal length for rows and columns.
  const double f = params.fx();
  info.K = {f, 0.0, params.cx(), 0.0, f, params.cy(), 0.0, 0.0, 1.0};
  info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  info.P = {f, 0.0, params.cx(), 0.0, 0.0, f, params.cy(), 0.0, 0.0, 0.0, 1.0, 0.0};
  return info;
}

}  // namespace sim_ros
}  // namespace wifi_map_merge
