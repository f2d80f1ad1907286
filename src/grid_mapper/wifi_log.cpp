#include "wifi_map_merge/grid_mapper/wifi_log.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
void validate(const WifiLogOptions& params)
{
  if (!(params.max_interpolation_gap > 0.0))
    throw std::invalid_argument("max_interpolation_gap must be > 0 seconds");
  if (!(params.max_extrapolation >= 0.0))
    throw std::invalid_argument("max_extrapolation must be >= 0 seconds");
  if (!(params.clustering.max_diameter > 0.0))
    throw std::invalid_argument("cluster_max_diameter must be > 0 metres");
  if (params.clustering.min_size == 0) throw std::invalid_argument("cluster_min_size must be >= 1");
}

WifiLog::WifiLog(const WifiLogOptions& params) : params_(params)
{
  validate(params_);
}

void WifiLog::setKeyframePose(std::size_t keyframe, const Pose2D& pose)
{
  if (keyframe > keyframes_.size())
    throw std::invalid_argument("keyframe " + std::to_string(keyframe) + " skips an index");
  if (keyframe == keyframes_.size())
    keyframes_.push_back(pose);
  else
    keyframes_[keyframe] = pose;
}

void WifiLog::addTrajectoryPose(double stamp, std::size_t keyframe, const Pose2D& pose)
{
  if (keyframe >= keyframes_.size())
    throw std::invalid_argument("trajectory pose against unknown keyframe " +
                                std::to_string(keyframe));
  if (!std::isfinite(stamp) || (!nodes_.empty() && stamp <= nodes_.back().stamp))
    throw std::invalid_argument("trajectory stamps must increase");
  nodes_.push_back({stamp, keyframe, relative(keyframes_[keyframe], pose)});
}

void WifiLog::addScan(const WifiScanRecord& scan)
{
  if (!scans_.empty() && scan.stamp <= scans_.back().stamp)
    throw std::invalid_argument("WiFi scan stamps must increase");
  scans_.push_back(scan);
}

Pose2D WifiLog::nodePose(const TrajectoryNode& node) const
{
  return compose(keyframes_[node.keyframe], node.from_keyframe);
}

std::vector<Pose2D> WifiLog::trajectory() const
{
  std::vector<Pose2D> poses;
  poses.reserve(nodes_.size());
  for (const auto& node : nodes_) poses.push_back(nodePose(node));
  return poses;
}

ScanPlacement WifiLog::poseAt(double stamp, bool final_pose) const
{
  ScanPlacement placement;
  std::ostringstream why;
  why.precision(9);
  if (nodes_.empty())
  {
    placement.state = final_pose ? ScanPlacement::State::kUnplaced : ScanPlacement::State::kPending;
    placement.why = "no SLAM pose at all";
    return placement;
  }
  const auto after =
      std::lower_bound(nodes_.begin(), nodes_.end(), stamp,
                       [](const TrajectoryNode& n, double t) { return n.stamp < t; });
  if (after == nodes_.end())
  {
    const double late = stamp - nodes_.back().stamp;
    if (!final_pose)
    {
      placement.state = ScanPlacement::State::kPending;
      return placement;
    }
    if (late <= params_.max_extrapolation)
    {
      placement.state = ScanPlacement::State::kPlaced;
      placement.pose = nodePose(nodes_.back());
      return placement;
    }
    why << "scan at " << stamp << " s is " << late << " s after the last SLAM pose";
    placement.state = ScanPlacement::State::kUnplaced;
    placement.why = why.str();
    return placement;
  }
  if (after == nodes_.begin())
  {
    const double early = after->stamp - stamp;
    if (early <= params_.max_extrapolation)
    {
      placement.state = ScanPlacement::State::kPlaced;
      placement.pose = nodePose(*after);
      return placement;
    }
    why << "scan at " << stamp << " s is " << early << " s before the first SLAM pose";
    placement.state = ScanPlacement::State::kUnplaced;
    placement.why = why.str();
    return placement;
  }
  const TrajectoryNode& next = *after;
  const TrajectoryNode& previous = *(after - 1);
  const double gap = next.stamp - previous.stamp;
  if (gap > params_.max_interpolation_gap)
  {
    why << "scan at " << stamp << " s falls in a " << gap
        << " s gap between SLAM poses (max_interpolation_gap " << params_.max_interpolation_gap
        << " s)";
    placement.state = ScanPlacement::State::kUnplaced;
    placement.why = why.str();
    return placement;
  }
  placement.state = ScanPlacement::State::kPlaced;
  placement.pose = interpolate(nodePose(previous), nodePose(next), (stamp - previous.stamp) / gap);
  return placement;
}

WifiSnapshot placeScans(const std::vector<WifiScanRecord>& scans, const std::string& name,
                        const std::function<ScanPlacement(std::size_t)>& place,
                        const ClusteringOptions& clustering)
{
  WifiSnapshot snap;
  snap.map.name = name;
  for (std::size_t i = 0; i < scans.size(); ++i)
  {
    const WifiScanRecord& scan = scans[i];
    const ScanPlacement placement = place(i);
    if (placement.state == ScanPlacement::State::kPending)
    {
      ++snap.pending;
      continue;
    }
    if (placement.state == ScanPlacement::State::kUnplaced)
    {
      snap.unplaced.push_back(placement.why);
      continue;
    }
    GridScan grid_scan;
    grid_scan.stamp = scan.stamp;
    grid_scan.position = Eigen::Vector2d(placement.pose.x, placement.pose.y);
    for (const auto& ap : scan.access_points) grid_scan.readings.push_back({ap.bssid, ap.rssi});
    snap.map.scans.push_back(std::move(grid_scan));
    snap.scan_index.push_back(i);
  }
  clusterPositions(snap, clustering);
  return snap;
}

void clusterPositions(WifiSnapshot& snap, const ClusteringOptions& clustering)
{
  std::vector<Eigen::Vector2d> positions;
  positions.reserve(snap.map.scans.size());
  for (const GridScan& scan : snap.map.scans) positions.push_back(scan.position);
  snap.clusters.clear();
  snap.cluster_of.assign(positions.size(), 0);
  if (positions.empty()) return;
  snap.clusters = binarySplitClustering(positions, clustering);
  for (std::size_t c = 0; c < snap.clusters.size(); ++c)
    for (const std::size_t member : snap.clusters[c].members) snap.cluster_of[member] = c;
}

WifiLog::Snapshot WifiLog::snapshot(const std::string& name, bool final_pose) const
{
  return placeScans(
      scans_, name, [&](std::size_t i) { return poseAt(scans_[i].stamp, final_pose); },
      params_.clustering);
}

void WifiLog::writeCsv(const std::string& path, const std::string& name, bool final_pose) const
{
  writeGridWifiCsv(snapshot(name, final_pose).map, path);
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
