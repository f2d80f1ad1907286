// The WiFi log of a robot whose SLAM is someone else's (gmapping, cartographer, slam_toolbox,
// amcl, ...): each scan is placed at the robot's pose that SLAM publishes on tf, map -> odom ->
// base at the scan's own stamp. ROS-free: the tf buffer is behind TransformSource.
//
// Keeping the log consistent when the SLAM corrects its map:
// - While the source (a tf2 buffer with a long cache) holds a scan's stamp, its odom -> base
//   and map -> odom are read again at every update(), so a SLAM that republishes its history
//   moves the scan.
// - A SLAM that corrects its map publishes a new map -> odom from now on; the history at older
//   stamps stays as it was. A change of map -> odom between two consecutive scans (or after the
//   last one) that moves the robot by more than jump_distance or turns it by more than
//   jump_angle is taken as such a correction of the whole map so far: every earlier scan is
//   moved by it (the jump D = M_after * M_before^-1, applied on the map side). Smaller changes
//   are the SLAM tracking the odometry's drift and stay with the scans they belong to.
// - Beyond the buffer, a scan keeps the odom -> base and map -> odom last read at its stamp,
//   and is still moved by every jump after it.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "wifi_map_merge/core/clustering.h"
#include "wifi_map_merge/grid_mapper/pose2d.h"
#include "wifi_map_merge/grid_mapper/scan_checks.h"
#include "wifi_map_merge/grid_mapper/wifi_log.h"

namespace wifi_map_merge
{
namespace wifi_logger
{
using grid_mapper::Pose2D;
using grid_mapper::ScanPlacement;
using grid_mapper::WifiScanRecord;
using grid_mapper::WifiSnapshot;

/// What a transform source answered for one stamp.
struct Lookup
{
  enum class State
  {
    kFound,
    kNotYet,  ///< after the newest transform held: may still come
    kGone,    ///< before the oldest held, or the frames are not joined: will not come
  };
  State state = State::kNotYet;
  Pose2D pose;
  std::string why;  ///< for kNotYet and kGone
};

/// The running SLAM's tf: a tf2 buffer in the ROS glue, a table in the tests.
class TransformSource
{
 public:
  virtual ~TransformSource() = default;
  virtual Lookup odomToBase(double stamp) const = 0;
  virtual Lookup mapToOdom(double stamp) const = 0;
  /// The newest map -> odom held (stamp, pose); nullopt before the first one.
  virtual std::optional<std::pair<double, Pose2D>> latestMapToOdom() const = 0;
  /// The newest odom -> base held (stamp, pose); nullopt before the first one.
  virtual std::optional<std::pair<double, Pose2D>> latestOdomToBase() const = 0;
};

struct TfWifiLogOptions
{
  double jump_distance = 0.1;  ///< metres: a larger change of map -> odom is a map correction
  double jump_angle = 0.05;    ///< radians: likewise for the heading
  /// At save, a scan this close (seconds) after the newest odom -> base takes it, as grid_mapper
  /// takes its last SLAM pose; later ones are left out.
  double max_extrapolation = 0.25;
  ClusteringOptions clustering;
};

/// Throws std::invalid_argument naming the parameter (without the node's "~").
void validate(const TfWifiLogOptions& params);

class TfWifiLog
{
 public:
  explicit TfWifiLog(const TfWifiLogOptions& params = {});

  /// A scan that passed checkWifiScan; stamps must increase (throws std::invalid_argument).
  void addScan(const WifiScanRecord& scan);
  /// Reads each scan's transforms again from `source` while it holds them (see above).
  void update(const TransformSource& source);
  /// Places every scan from what update() read; with `final_pose` the scans still waiting for
  /// their transforms are decided (the newest map -> odom, the newest odom -> base within
  /// max_extrapolation, or left out with the reason).
  /// `jumps`, when given, receives the number of map -> odom jumps found.
  WifiSnapshot snapshot(const std::string& name, const TransformSource& source, bool final_pose,
                        std::size_t* jumps = nullptr) const;

  const std::vector<WifiScanRecord>& scans() const { return scans_; }

 private:
  struct Transforms
  {
    std::optional<Pose2D> odom_to_base;
    std::optional<Pose2D> map_to_odom;
    Lookup::State odom_state = Lookup::State::kNotYet;
    std::string odom_why;
  };
  /// Whether `jump` (map side) moves the robot at `robot` by more than the thresholds.
  bool isJump(const Pose2D& jump, const Pose2D& robot) const;
  /// The odom -> base of scan i: as read, or at save the newest within max_extrapolation.
  std::optional<Pose2D> odomPose(std::size_t i, const TransformSource& source,
                                 bool final_pose) const;

  TfWifiLogOptions params_;
  std::vector<WifiScanRecord> scans_;
  std::vector<Transforms> transforms_;
};

}  // namespace wifi_logger
}  // namespace wifi_map_merge
