// The merged occupancy grid of the fleet: every aligned grid map drawn, through its pose in
// the root's frame, into one axis-aligned grid of the merged frame. ROS-free.
//
// Each output cell combines what the input grids know there, as log-odds: a robot's grid
// cell is its belief that the cell is occupied, and beliefs of independent sensors combine as
// a sum of log-odds (the Bayesian occupancy update of Moravec and Elfes). So two robots that
// agree strengthen each other, a certain one outweighs an unsure one, and one robot's "free"
// against another's "occupied" ends in between (here, at 50: neither threshold) instead of
// whichever map was drawn last. An unknown cell is no evidence at all (it adds nothing), so
// unknown never overwrites known; a cell no grid knows stays unknown (-1).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/core/pose2.h"

namespace wifi_map_merge
{
/// One input of the composition: a grid and the pose of its frame in the merged (root) frame.
struct PlacedGrid
{
  const OccupancyGrid* grid = nullptr;
  Pose2D pose;  ///< a point p of the grid's frame is pose.apply(p) in the merged frame
};

struct CompositionOptions
{
  /// Metres per output cell; 0 takes the finest resolution of the inputs.
  double resolution = 0.0;
  /// Cell values are clamped to [clamp, 100 - clamp] before their log-odds are taken, so that
  /// one grid's 0 or 100 is strong but finite evidence that another grid can still answer.
  double clamp = 2.0;
  /// A larger output (grids placed far apart) is refused rather than allocated.
  std::size_t max_cells = 100'000'000;
  std::string name = "merged";
  std::string frame = "merged_map";
};

/// The merged grid, origin at the lower-left corner of the inputs' bounding box, yaw 0. Each
/// output cell samples each input grid at the centres of a k x k pattern of sub-cells (k =
/// ceil(output resolution / input resolution)), averages the log-odds of the known samples of
/// that grid (the cells of one grid inside one output cell are one observation, not several),
/// then sums the grids' averages. Throws std::invalid_argument naming the grid that is wrong
/// (check() fails, null, pose not finite), the option, or the size beyond max_cells; no input
/// gives an empty grid (width 0).
OccupancyGrid composeGrids(const std::vector<PlacedGrid>& grids,
                           const CompositionOptions& options = {});

/// The log-odds of a cell value (0..100), clamped as CompositionOptions::clamp says.
double cellLogOdds(int value, double clamp);
/// The cell value (0..100, rounded) of a log-odds; within `clamp` of 0 or 100 it is 0 or 100,
/// so that a cell only one grid knows keeps that grid's 0 or 100.
std::int8_t cellValue(double log_odds, double clamp);

}  // namespace wifi_map_merge
