// Occupancy-grid SLAM of the laser robot: mrpt::slam::CMetricMapBuilderICP fed with laser
// scans and the odometry pose at each scan's stamp, configured from an MRPT .ini file
// (config/grid_mapper.ini documents every parameter). ROS-free; MRPT types are only forward
// declared here so that including this header stays cheap.
#pragma once

#include <mrpt/obs/obs_frwds.h>
#include <memory>
#include <string>
#include <vector>

#include "wifi_map_merge/grid_mapper/pose2d.h"

namespace mrpt::maps
{
class COccupancyGridMap2D;
}

namespace wifi_map_merge
{
namespace grid_mapper
{
/// What one processed scan did.
struct SlamStep
{
  double stamp = 0.0;
  Pose2D pose;                ///< SLAM pose (map frame) at the scan's stamp
  std::size_t keyframe = 0;   ///< keyframe this pose was estimated against
  bool new_keyframe = false;  ///< the scan was inserted into the map as a new keyframe
};

class GridMapper
{
 public:
  /// Reads the [MappingApplication] and [ICP] sections of `ini_file`; throws
  /// std::runtime_error naming the file and the parameter to fix.
  explicit GridMapper(const std::string& ini_file);
  ~GridMapper();
  GridMapper(const GridMapper&) = delete;
  GridMapper& operator=(const GridMapper&) = delete;

  /// One laser scan (its sensorPose already set) with the odometry pose at its timestamp.
  SlamStep processScan(const std::shared_ptr<mrpt::obs::CObservation2DRangeScan>& scan,
                       const Pose2D& odometry, double stamp);

  std::size_t keyframeCount() const;
  /// Current poses of every keyframe, read back from the map builder (they are where a SLAM
  /// correction would show).
  std::vector<Pose2D> keyframePoses() const;
  /// Latest SLAM pose and odometry pose fed with it (for map -> odom).
  Pose2D currentPose() const;
  Pose2D currentOdometry() const;
  bool hasPose() const;

  const mrpt::maps::COccupancyGridMap2D& grid() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace grid_mapper
}  // namespace wifi_map_merge
