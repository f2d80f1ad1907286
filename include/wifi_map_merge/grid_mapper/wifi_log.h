// The WiFi log of a grid robot (ROS-free, MRPT-free): every accepted WiFi scan, placed at the
// SLAM pose at the scan's own stamp, interpolated between the two SLAM poses around it.
// SLAM poses are kept relative to the keyframe they were estimated against, so when the SLAM
// back end moves its keyframes (a correction) every WiFi position follows.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "wifi_map_merge/core/clustering.h"
#include "wifi_map_merge/core/wifi_types.h"
#include "wifi_map_merge/grid_mapper/pose2d.h"
#include "wifi_map_merge/grid_mapper/scan_checks.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
struct WifiLogOptions
{
  /// Two SLAM poses further apart than this (seconds) do not bracket a scan: the robot's
  /// motion between them is unknown, so the scan is not placed.
  double max_interpolation_gap = 1.0;
  /// At the ends of the trajectory, a scan this close (seconds) to the first or last SLAM pose
  /// takes that pose; a scan after the last pose waits for the next one until finalize.
  double max_extrapolation = 0.25;
  ClusteringOptions clustering;
};

/// Throws std::invalid_argument naming the parameter when one is out of range.
void validate(const WifiLogOptions& params);

/// One SLAM pose of the trajectory as the log keeps it.
struct TrajectoryNode
{
  double stamp = 0.0;
  std::size_t keyframe = 0;  ///< the keyframe it was estimated against
  Pose2D from_keyframe;      ///< the pose relative to that keyframe
};

/// Where a WiFi scan stands.
struct ScanPlacement
{
  enum class State
  {
    kPlaced,
    kPending,   ///< after the last SLAM pose: waits for the next one
    kUnplaced,  ///< can never be placed (see why)
  };
  State state = State::kPending;
  Pose2D pose;
  std::string why;
};

/// The WiFi map of a robot at one moment: the placed scans and their position clusters.
struct WifiSnapshot
{
  GridWifiMap map;                        ///< placed scans, in stamp order
  std::vector<std::size_t> scan_index;    ///< index into the log's scans of each placed scan
  std::vector<std::size_t> cluster_of;    ///< cluster of each placed scan
  std::vector<PositionCluster> clusters;  ///< binarySplitClustering of the positions
  std::size_t pending = 0;
  std::vector<std::string> unplaced;  ///< one line per scan that cannot be placed
};

/// Places every scan with `place` (its index in `scans`) and clusters the placed positions:
/// the one way every WiFi log of the package (grid_mapper's, wifi_logger's) builds its map.
WifiSnapshot placeScans(const std::vector<WifiScanRecord>& scans, const std::string& name,
                        const std::function<ScanPlacement(std::size_t)>& place,
                        const ClusteringOptions& clustering);

/// Clusters the positions of snapshot.map.scans (binarySplitClustering) into
/// snapshot.clusters and snapshot.cluster_of.
void clusterPositions(WifiSnapshot& snapshot, const ClusteringOptions& clustering);

class WifiLog
{
 public:
  explicit WifiLog(const WifiLogOptions& params = {});

  /// A keyframe of the SLAM map: a new one (index == keyframeCount()) or a corrected one.
  void setKeyframePose(std::size_t keyframe, const Pose2D& pose);
  std::size_t keyframeCount() const { return keyframes_.size(); }

  /// A SLAM pose (map frame) at `stamp`, estimated against `keyframe`. Stamps must increase;
  /// throws std::invalid_argument otherwise or for an unknown keyframe.
  void addTrajectoryPose(double stamp, std::size_t keyframe, const Pose2D& pose);

  /// A scan that passed checkWifiScan; stamps must increase (throws std::invalid_argument).
  void addScan(const WifiScanRecord& scan);

  /// The SLAM pose at `stamp`, from the current keyframe poses. With `final_pose` a stamp
  /// after the last pose is decided (placed within max_extrapolation, otherwise unplaced).
  ScanPlacement poseAt(double stamp, bool final_pose = false) const;

  std::vector<Pose2D> trajectory() const;  ///< current map-frame poses of every node
  const std::vector<TrajectoryNode>& nodes() const { return nodes_; }
  const std::vector<WifiScanRecord>& scans() const { return scans_; }
  const WifiLogOptions& params() const { return params_; }

  using Snapshot = WifiSnapshot;
  /// Places every scan with the current keyframe poses and clusters the placed positions.
  Snapshot snapshot(const std::string& name, bool final_pose = false) const;

  /// Writes the placed scans as grid_<name>/wifi.csv (writeGridWifiCsv).
  void writeCsv(const std::string& path, const std::string& name, bool final_pose = true) const;

 private:
  Pose2D nodePose(const TrajectoryNode& node) const;

  WifiLogOptions params_;
  std::vector<Pose2D> keyframes_;
  std::vector<TrajectoryNode> nodes_;
  std::vector<WifiScanRecord> scans_;
};

}  // namespace grid_mapper
}  // namespace wifi_map_merge
