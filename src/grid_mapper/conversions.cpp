#include "wifi_map_merge/grid_mapper/conversions.h"

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/ros1bridge/map.h>
#include <mrpt/ros1bridge/pose.h>
#include <mrpt/ros1bridge/time.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

namespace wifi_map_merge
{
namespace grid_mapper
{
namespace
{
tf2::Transform toTf(const geometry_msgs::Transform& transform)
{
  tf2::Transform tf;
  tf2::fromMsg(transform, tf);
  return tf;
}
}  // namespace

Pose2D toPose2D(const geometry_msgs::Transform& transform)
{
  const mrpt::poses::CPose3D pose = mrpt::ros1bridge::fromROS(toTf(transform));
  return {pose.x(), pose.y(), pose.yaw()};
}

geometry_msgs::Transform toTransformMsg(const Pose2D& pose)
{
  const mrpt::poses::CPose3D mrpt_pose(pose.x, pose.y, 0.0, pose.yaw, 0.0, 0.0);
  return tf2::toMsg(mrpt::ros1bridge::toROS_tfTransform(mrpt_pose));
}

LaserScanGeometry geometryOf(const sensor_msgs::LaserScan& scan)
{
  return {scan.angle_min, scan.angle_max, scan.angle_increment, scan.range_min, scan.range_max};
}

std::shared_ptr<mrpt::obs::CObservation2DRangeScan> toMrptScan(
    const sensor_msgs::LaserScan& scan, const geometry_msgs::Transform& sensor_pose)
{
  // Written by hand rather than with mrpt::ros1bridge::fromROS(LaserScan): that one maps ROS
  // beams to MRPT beams through a truncated floating-point index, which can shift a whole
  // scan by one beam (a rotation of angle_increment). MRPT beams span [-aperture/2,
  // +aperture/2] around the sensor's x axis, so a scan whose angles are not centred on 0 is
  // expressed exactly by turning the sensor pose by the centre angle instead.
  auto obs = std::make_shared<mrpt::obs::CObservation2DRangeScan>();
  const std::size_t count = scan.ranges.size();
  const double aperture = static_cast<double>(scan.angle_increment) * (count - 1);
  const double centre = scan.angle_min + 0.5 * aperture;
  obs->sensorLabel = scan.header.frame_id;
  obs->timestamp = mrpt::ros1bridge::fromROS(scan.header.stamp);
  obs->rightToLeft = true;
  obs->aperture = static_cast<float>(aperture);
  obs->maxRange = scan.range_max;
  obs->sensorPose = mrpt::ros1bridge::fromROS(toTf(sensor_pose)) +
                    mrpt::poses::CPose3D(0.0, 0.0, 0.0, centre, 0.0, 0.0);
  obs->resizeScan(count);
  for (std::size_t i = 0; i < count; ++i)
  {
    const float range = scan.ranges[i];
    const bool valid = std::isfinite(range) && range >= scan.range_min && range < scan.range_max;
    obs->setScanRange(i, valid ? range : scan.range_max);
    obs->setScanRangeValidity(i, valid);
  }
  return obs;
}

nav_msgs::OccupancyGrid toOccupancyGridMsg(const mrpt::maps::COccupancyGridMap2D& grid,
                                           const std::string& frame_id, const ros::Time& stamp)
{
  std_msgs::Header header;
  header.frame_id = frame_id;
  header.stamp = stamp;
  nav_msgs::OccupancyGrid msg;
  mrpt::ros1bridge::toROS(grid, msg, header);
  return msg;
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
