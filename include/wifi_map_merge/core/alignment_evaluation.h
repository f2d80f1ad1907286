// Scores an alignment of grid maps (transforms.csv) against the true frames of a generated
// or converted dataset (truth/frames.csv: map,tx,ty,theta, the world -> map transform).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "wifi_map_merge/core/grid_alignment.h"
#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
/// truth/frames.csv of a dataset: each grid map's world -> map transform as a pose (a world
/// point p is pose.apply(p) in the map's frame). Empty when the file is absent.
std::map<std::string, Pose2D> readTrueFrames(const std::string& dataset_directory);

/// The true pose of `map`'s frame in `parent`'s, from the world -> map transforms.
Pose2D trueRelativePose(const std::map<std::string, Pose2D>& world_to_map,
                        const std::string& parent, const std::string& map);

struct TransformError
{
  std::string map;
  std::string parent;
  bool estimated = false;
  /// Metres: how far the estimate moves the centroid of the map's own scans from where the
  /// true transform puts it (so a frame origin far from the data does not inflate it).
  double translation_error = 0.0;
  double rotation_error_deg = 0.0;
};

/// One row per transform; `maps` gives each map's scans (for the centroid).
std::vector<TransformError> evaluateTransforms(const std::vector<MapTransform>& transforms,
                                               const std::map<std::string, Pose2D>& world_to_map,
                                               const std::vector<GridWifiMap>& maps);

/// map,parent,estimated,translation_error,rotation_error_deg (errors empty when not estimated).
void writeTransformErrorsCsv(const std::vector<TransformError>& rows, const std::string& path);

}  // namespace wifi_map_merge
