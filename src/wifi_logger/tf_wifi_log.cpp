#include "wifi_map_merge/wifi_logger/tf_wifi_log.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace wifi_map_merge
{
namespace wifi_logger
{
void validate(const TfWifiLogOptions& params)
{
  if (!(params.jump_distance > 0.0) || !std::isfinite(params.jump_distance))
    throw std::invalid_argument("jump_distance must be > 0 metres");
  if (!(params.jump_angle > 0.0) || !std::isfinite(params.jump_angle))
    throw std::invalid_argument("jump_angle must be > 0 radians");
  if (!(params.max_extrapolation >= 0.0) || !std::isfinite(params.max_extrapolation))
    throw std::invalid_argument("max_extrapolation must be >= 0 seconds");
  if (!(params.clustering.max_diameter > 0.0))
    throw std::invalid_argument("cluster_max_diameter must be > 0 metres");
  if (params.clustering.min_size == 0) throw std::invalid_argument("cluster_min_size must be >= 1");
}

TfWifiLog::TfWifiLog(const TfWifiLogOptions& params) : params_(params)
{
  validate(params_);
}

void TfWifiLog::addScan(const WifiScanRecord& scan)
{
  if (!std::isfinite(scan.stamp) || (!scans_.empty() && scan.stamp <= scans_.back().stamp))
    throw std::invalid_argument("WiFi scan stamps must increase");
  scans_.push_back(scan);
  transforms_.emplace_back();
}

void TfWifiLog::update(const TransformSource& source)
{
  for (std::size_t i = 0; i < scans_.size(); ++i)
  {
    Transforms& held = transforms_[i];
    const double stamp = scans_[i].stamp;
    const Lookup odom = source.odomToBase(stamp);
    if (odom.state == Lookup::State::kFound)
      held.odom_to_base = odom.pose;
    else if (!held.odom_to_base)
    {
      held.odom_state = odom.state;
      held.odom_why = odom.why;
    }
    const Lookup correction = source.mapToOdom(stamp);
    if (correction.state == Lookup::State::kFound) held.map_to_odom = correction.pose;
  }
}

bool TfWifiLog::isJump(const Pose2D& jump, const Pose2D& robot) const
{
  // How far the correction moves the robot, not the map origin: a small turn of a large map
  // moves its far corners by a lot.
  const Pose2D moved = compose(jump, robot);
  return std::hypot(moved.x - robot.x, moved.y - robot.y) > params_.jump_distance ||
         std::abs(jump.yaw) > params_.jump_angle;
}

std::optional<Pose2D> TfWifiLog::odomPose(std::size_t i, const TransformSource& source,
                                          bool final_pose) const
{
  const Transforms& held = transforms_[i];
  if (held.odom_to_base || !final_pose || held.odom_state != Lookup::State::kNotYet)
    return held.odom_to_base;
  const auto newest = source.latestOdomToBase();
  if (newest && scans_[i].stamp - newest->first <= params_.max_extrapolation) return newest->second;
  return std::nullopt;
}

WifiSnapshot TfWifiLog::snapshot(const std::string& name, const TransformSource& source,
                                 bool final_pose, std::size_t* jumps) const
{
  // Walk from the newest scan back, carrying the map -> odom of the scan after (first the
  // newest held) and the product of the jumps found after the current scan.
  const auto latest = source.latestMapToOdom();
  std::optional<Pose2D> after;
  if (latest) after = latest->second;
  Pose2D jumps_after;  // identity
  std::size_t jump_count = 0;
  std::vector<ScanPlacement> placements(scans_.size());
  for (std::size_t i = scans_.size(); i-- > 0;)
  {
    const Transforms& held = transforms_[i];
    ScanPlacement& placement = placements[i];
    std::optional<Pose2D> correction = held.map_to_odom;
    const std::optional<Pose2D> odom = odomPose(i, source, final_pose);
    if (!correction)
    {
      // No map -> odom at this stamp: before the SLAM's first one, or after its newest.
      const bool too_new = !latest || scans_[i].stamp > latest->first;
      if (too_new && !final_pose) continue;  // pending
      correction = after;
    }
    else if (after)
    {
      const Pose2D jump = compose(*after, inverse(*correction));  // map side: new = jump * old
      const Pose2D robot = odom ? compose(*correction, *odom) : Pose2D{};
      if (isJump(jump, robot))
      {
        jumps_after = compose(jumps_after, jump);
        ++jump_count;
      }
    }
    after = correction;
    std::ostringstream why;
    why.precision(9);
    if (!correction)
    {
      placement.state =
          final_pose ? ScanPlacement::State::kUnplaced : ScanPlacement::State::kPending;
      why << "scan at " << scans_[i].stamp << " s: no map -> odom on tf at all";
      placement.why = why.str();
      continue;
    }
    if (!odom)
    {
      const bool waits = held.odom_state == Lookup::State::kNotYet && !final_pose;
      placement.state = waits ? ScanPlacement::State::kPending : ScanPlacement::State::kUnplaced;
      why << "scan at " << scans_[i].stamp << " s: no odom -> base at its stamp: " << held.odom_why;
      placement.why = why.str();
      continue;
    }
    placement.state = ScanPlacement::State::kPlaced;
    placement.pose = compose(jumps_after, compose(*correction, *odom));
  }
  if (jumps) *jumps = jump_count;
  return grid_mapper::placeScans(
      scans_, name, [&](std::size_t i) { return placements[i]; }, params_.clustering);
}

}  // namespace wifi_logger
}  // namespace wifi_map_merge
