// Free functions from the simulation's plain data to ROS messages (private to wmm_simulate).
#pragma once

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/LaserScan.h>

#include <string>
#include <vector>

#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/sim/camera.h"
#include "wifi_map_merge/sim/radio.h"
#include "wifi_map_merge/sim/sensors.h"

namespace wifi_map_merge
{
namespace sim_ros
{
sensor_msgs::LaserScan toLaserScan(const std::vector<float>& ranges,
                                   const sim::LaserOptions& params, const ros::Time& stamp,
                                   const std::string& frame, double scan_time);

/// Pose in `frame`, twist in `child_frame` (REP 105).
nav_msgs::Odometry toOdometry(const sim::Pose2& pose, double forward_speed, double turn_rate,
                              const ros::Time& stamp, const std::string& frame,
                              const std::string& child_frame);

geometry_msgs::TransformStamped toTransform(double x, double y, double z, double roll, double pitch,
                                            double yaw, const ros::Time& stamp,
                                            const std::string& parent, const std::string& child);

wifi_map_merge::WifiScan toWifiScan(const std::vector<sim::ApReading>& readings,
                                    const sim::RadioModel& radio, const ros::Time& stamp,
                                    const std::string& frame);

sensor_msgs::CameraInfo toCameraInfo(const sim::CameraOptions& params, const ros::Time& stamp,
                                     const std::string& frame);

}  // namespace sim_ros
}  // namespace wifi_map_merge
