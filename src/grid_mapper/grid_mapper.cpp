#include "wifi_map_merge/grid_mapper/grid_mapper.h"

#include <mrpt/config/CConfigFile.h>
#include <mrpt/maps/CMultiMetricMap.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/maps/CSimpleMap.h>
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPose3D.h>
#include <mrpt/poses/CPose3DPDF.h>
#include <mrpt/slam/CMetricMapBuilderICP.h>
#include <mrpt/system/datetime.h>
#include <fstream>
#include <stdexcept>

namespace wifi_map_merge
{
namespace grid_mapper
{
namespace
{
constexpr const char* kMappingSection = "MappingApplication";
constexpr const char* kIcpSection = "ICP";

Pose2D toPose2D(const mrpt::poses::CPose3D& pose)
{
  return {pose.x(), pose.y(), pose.yaw()};
}

void requirePositive(const std::string& file, const std::string& name, double value)
{
  if (!(value > 0.0))
    throw std::runtime_error(file + ": [" + kMappingSection + "] " + name + " must be > 0");
}
}  // namespace

struct GridMapper::Impl
{
  mrpt::slam::CMetricMapBuilderICP builder;
  std::size_t keyframes = 0;
  Pose2D pose;
  Pose2D odometry;
  bool has_pose = false;
};

GridMapper::GridMapper(const std::string& ini_file) : impl_(std::make_unique<Impl>())
{
  if (!std::ifstream(ini_file))
    throw std::runtime_error("cannot read the SLAM configuration '" + ini_file + "'");
  const mrpt::config::CConfigFile config(ini_file);
  auto& builder = impl_->builder;
  builder.ICP_options.loadFromConfigFile(config, kMappingSection);
  builder.ICP_params.loadFromConfigFile(config, kIcpSection);
  const auto& options = builder.ICP_options;
  requirePositive(ini_file, "insertionLinDistance", options.insertionLinDistance);
  requirePositive(ini_file, "insertionAngDistance_deg", options.insertionAngDistance);
  requirePositive(ini_file, "localizationLinDistance", options.localizationLinDistance);
  requirePositive(ini_file, "localizationAngDistance_deg", options.localizationAngDistance);
  builder.initialize();
  const auto* maps = builder.getCurrentlyBuiltMetricMap();
  if (maps->countMapsByClass<mrpt::maps::COccupancyGridMap2D>() == 0)
    throw std::runtime_error(ini_file + ": [" + kMappingSection +
                             "] occupancyGrid_count must be 1 (the map to publish)");
  if (!options.matchAgainstTheGrid && maps->countMapsByClass<mrpt::maps::CSimplePointsMap>() == 0)
    throw std::runtime_error(ini_file + ": [" + kMappingSection +
                             "] pointsMap_count must be 1 when matchAgainstTheGrid=false");
}

GridMapper::~GridMapper() = default;

SlamStep GridMapper::processScan(const mrpt::obs::CObservation2DRangeScan::Ptr& scan,
                                 const Pose2D& odometry, double stamp)
{
  auto& builder = impl_->builder;
  const mrpt::system::TTimeStamp time = mrpt::Clock::fromDouble(stamp);
  // The odometry observation at the scan's own stamp: the builder's pose estimator then needs
  // no velocity extrapolation to reach the scan. The builder starts at the first odometry
  // pose, so the map frame coincides with the odom frame at the first scan (map -> odom starts
  // as identity, as with gmapping): a bag's odom frame is also the grid map's frame.
  auto odo = std::make_shared<mrpt::obs::CObservationOdometry>();
  odo->timestamp = time;
  odo->odometry = mrpt::poses::CPose2D(odometry.x, odometry.y, odometry.yaw);
  builder.processObservation(odo);
  scan->timestamp = time;
  builder.processObservation(scan);

  SlamStep step;
  step.stamp = stamp;
  step.pose = toPose2D(builder.getCurrentPoseEstimation()->getMeanVal());
  const std::size_t keyframes = builder.getCurrentlyBuiltMapSize();
  step.new_keyframe = keyframes > impl_->keyframes;
  impl_->keyframes = keyframes;
  step.keyframe = keyframes == 0 ? 0 : keyframes - 1;
  impl_->pose = step.pose;
  impl_->odometry = odometry;
  impl_->has_pose = true;
  return step;
}

std::size_t GridMapper::keyframeCount() const
{
  return impl_->keyframes;
}

std::vector<Pose2D> GridMapper::keyframePoses() const
{
  mrpt::maps::CSimpleMap keyframes;
  impl_->builder.getCurrentlyBuiltMap(keyframes);
  std::vector<Pose2D> poses;
  poses.reserve(keyframes.size());
  for (std::size_t i = 0; i < keyframes.size(); ++i)
  {
    const auto [pose, frame] = keyframes.get(i);
    poses.push_back(toPose2D(pose->getMeanVal()));
  }
  return poses;
}

Pose2D GridMapper::currentPose() const
{
  return impl_->pose;
}
Pose2D GridMapper::currentOdometry() const
{
  return impl_->odometry;
}
bool GridMapper::hasPose() const
{
  return impl_->has_pose;
}

const mrpt::maps::COccupancyGridMap2D& GridMapper::grid() const
{
  return *impl_->builder.getCurrentlyBuiltMetricMap()
              ->mapByClass<mrpt::maps::COccupancyGridMap2D>();
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
