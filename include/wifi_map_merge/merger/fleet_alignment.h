// Which grid maps are aligned with the merged frame, and where: the merger's one answer for
// tf, the merged grid and the diagnostics (docs/merger.md, "tf"). ROS-free.
//
// A map is aligned when its pose in the merged frame is given (`grid_poses`, or m-explore's
// `<ns>/map_merge/init_pose_*`), when it is the root (the merged frame is the root's frame
// unless the root has a given pose), or when the WiFi alignment put it in the root's frame
// (alignGridMaps). Every other map is unaligned, with the reason; it has no pose at all, so
// nothing can draw it in the merged frame by mistake.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "wifi_map_merge/core/grid_alignment.h"
#include "wifi_map_merge/core/pose2.h"

namespace wifi_map_merge::merger
{
class FleetAlignment
{
 public:
  /// `root`: the map whose frame the estimates are in; empty: the first map given a pose,
  /// else the first map added. Once chosen the root never changes (the estimates are in its
  /// frame).
  explicit FleetAlignment(std::string root = "") : root_param_(std::move(root)) {}

  /// A map's pose in the merged frame, known in advance (given in name order at start-up);
  /// `source` says where from.
  void setGiven(const std::string& map, const Pose2D& pose, const std::string& source);
  /// A grid map now takes part (the first one becomes the root when none is chosen).
  void addMap(const std::string& map);
  bool hasMap(const std::string& map) const { return maps_.count(map) > 0; }

  /// The estimation's root, or empty while it cannot be chosen yet.
  std::string root() const;

  /// Takes the result of alignGridMaps(..., root) and its posesInRoot(..., root) when `root`
  /// is still the root: a map whose chain reaches the root is (re)placed when it had no
  /// estimate or the new one is more confident; a map left unaligned gets the reason. True
  /// when the pose of a map without a given one changed.
  /// `reasons`: why a map is not aligned (the alignment's own words), by map.
  bool offerEstimates(const std::vector<MapTransform>& transforms,
                      const std::map<std::string, Pose2D>& in_root, const std::string& root,
                      const std::map<std::string, std::string>& reasons = {});

  /// Every aligned map's pose in the merged frame.
  std::map<std::string, Pose2D> alignedPoses() const;
  std::optional<Pose2D> pose(const std::string& map) const;
  /// "aligned: grid_poses", "aligned: root of the merged frame", "aligned: estimated from
  /// WiFi (confidence 0.83)", "not aligned: <reason>".
  std::string describe(const std::string& map) const;
  std::vector<std::string> maps() const;
  /// The rows of transforms.csv (docs/formats.md): every map but the root, with its parent
  /// in the root's tree (estimated: as estimated; given: the root, at the given poses'
  /// difference, confidence 1; unaligned: no parent).
  std::vector<MapTransform> transforms() const;

 private:
  struct Given
  {
    Pose2D pose;
    std::string source;
  };
  struct Estimate
  {
    MapTransform transform;  ///< in the tree, towards the root
    Pose2D in_root;          ///< through the chain
  };
  Pose2D rootPose() const;

  std::string root_param_;
  std::string root_;  ///< chosen once
  std::map<std::string, bool> maps_;
  std::map<std::string, Given> given_;
  std::map<std::string, Estimate> estimates_;
  std::map<std::string, std::string> reasons_;
};

}  // namespace wifi_map_merge::merger
