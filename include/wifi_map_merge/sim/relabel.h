// Ground truth for an appearance graph built from the camera files of `wmm simulate` (by the
// appearance mapper, with vertex ids and stamps of its own). ROS-free.
#pragma once

#include <string>
#include <vector>

#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
namespace sim
{
/// Labels every vertex of every appearance map in `directory` by where the camera robot was at
/// the vertex's stamp (truth/poses_camera_robot.csv, interpolated) and, as labelVertices does,
/// by the grid scans of truth/grid_<map>.csv and truth/frames.csv; rewrites
/// truth/appearance_<name>.csv. Throws InputError naming the file and line of a bad truth row,
/// or a vertex stamp outside the recorded poses.
std::vector<TruthVertex> relabelFromPoses(const std::string& directory, double inside_radius);

}  // namespace sim
}  // namespace wifi_map_merge
