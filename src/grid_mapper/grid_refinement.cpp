#include "wifi_map_merge/grid_mapper/grid_refinement.h"

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/slam/CICP.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace wifi_map_merge
{
namespace grid_mapper
{
namespace
{
/// The occupied cells' centres, in the grid's frame.
mrpt::maps::CSimplePointsMap occupiedPoints(const OccupancyGrid& grid)
{
  mrpt::maps::CSimplePointsMap points;
  for (int row = 0; row < grid.height; ++row)
    for (int col = 0; col < grid.width; ++col)
      if (grid.at(col, row) >= 100.0 * kOccupiedThresh)
      {
        const Eigen::Vector2d p = grid.cellCentre(col, row);
        points.insertPoint(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f);
      }
  return points;
}

/// Where both grids know the ground, how much they agree: the share of the map's occupied
/// cells, put into the parent's frame by a pose, that land on a known cell of the parent and
/// within two cells of one of its walls. MRPT's ICP goodness counts every cell of the map, so
/// a map that covers ground the parent never saw scores low even when placed right, and a
/// self-similar building (a row of equal rooms) scores high when folded onto itself.
class WallAgreement
{
 public:
  explicit WallAgreement(const OccupancyGrid& parent)
      : parent_(parent),
        near_wall_(parent.cells.size(), 0),
        to_cells_(inverse(Pose2D{parent.origin.x(), parent.origin.y(), parent.origin_yaw}))
  {
    for (int row = 0; row < parent.height; ++row)
      for (int col = 0; col < parent.width; ++col)
        if (parent.at(col, row) >= 100.0 * kOccupiedThresh)
          for (int dr = -2; dr <= 2; ++dr)
            for (int dc = -2; dc <= 2; ++dc)
            {
              const int r = row + dr, c = col + dc;
              if (r >= 0 && c >= 0 && r < parent.height && c < parent.width)
                near_wall_[static_cast<std::size_t>(r) * parent.width + c] = 1;
            }
  }

  /// The share, and how many of the map's walls fell on known ground.
  std::pair<double, std::size_t> operator()(const mrpt::maps::CSimplePointsMap& map,
                                            const Pose2D& pose) const
  {
    const Pose2D to_cells = compose(to_cells_, pose);
    std::size_t known = 0, matched = 0;
    for (std::size_t i = 0; i < map.size(); ++i)
    {
      float x = 0.0f, y = 0.0f, z = 0.0f;
      map.getPoint(i, x, y, z);
      const Eigen::Vector2d p = to_cells.apply({x, y}) / parent_.resolution;
      const int col = static_cast<int>(std::floor(p.x())),
                row = static_cast<int>(std::floor(p.y()));
      if (col < 0 || row < 0 || col >= parent_.width || row >= parent_.height) continue;
      const std::size_t cell = static_cast<std::size_t>(row) * parent_.width + col;
      if (parent_.cells[cell] < 0 && !near_wall_[cell]) continue;
      ++known;
      matched += near_wall_[cell];
    }
    return {known ? static_cast<double>(matched) / static_cast<double>(known) : 0.0, known};
  }

 private:
  const OccupancyGrid& parent_;
  std::vector<std::uint8_t> near_wall_;
  Pose2D to_cells_;
};

/// Coarse to fine: the matching distance starts at the WiFi estimate's error scale and shrinks
/// by ALFA each time ICP settles, down to about a cell.
Pose2D runIcp(const mrpt::maps::CSimplePointsMap& parent, const mrpt::maps::CSimplePointsMap& map,
              const Pose2D& start, const GridRefinementOptions& options, double resolution)
{
  mrpt::slam::CICP icp;
  icp.options.ICP_algorithm = mrpt::slam::icpClassic;
  icp.options.maxIterations = 200;
  icp.options.thresholdDist = options.start_distance;
  icp.options.thresholdAng = 0.0;
  icp.options.ALFA = 0.5;
  icp.options.smallestThresholdDist = 2.0 * resolution;
  icp.options.doRANSAC = false;
  const mrpt::poses::CPose2D mean =
      icp.Align(&parent, &map, mrpt::poses::CPose2D(start.x, start.y, start.yaw))->getMeanVal();
  return {mean.x(), mean.y(), wrapAngle(mean.phi())};
}
}  // namespace

std::optional<GridMatch> refineOnGrids(const OccupancyGrid& parent, const OccupancyGrid& map,
                                       const Pose2D& initial, const GridRefinementOptions& options)
{
  if (!parent.check().empty() || !map.check().empty()) return std::nullopt;
  const mrpt::maps::CSimplePointsMap parent_points = occupiedPoints(parent);
  const mrpt::maps::CSimplePointsMap map_points = occupiedPoints(map);
  if (parent_points.size() < options.min_points || map_points.size() < options.min_points)
    return std::nullopt;
  const double resolution = std::max(parent.resolution, map.resolution);
  const WallAgreement agreement(parent);
  // A few starts around the estimate: ICP from one start falls into the nearest wall's
  // minimum. Each result within the allowed correction is scored by the walls' agreement.
  std::optional<GridMatch> best;
  for (const double yaw_step : {0.0, -1.0, 1.0})
    for (const auto& [dx, dy] :
         {std::pair{0.0, 0.0}, {1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}})
    {
      const Pose2D start{initial.x + dx * options.start_step, initial.y + dy * options.start_step,
                         wrapAngle(initial.yaw + yaw_step * options.start_yaw_step)};
      const Pose2D pose = runIcp(parent_points, map_points, start, options, resolution);
      if (std::hypot(pose.x - initial.x, pose.y - initial.y) > options.max_correction ||
          std::abs(wrapAngle(pose.yaw - initial.yaw)) > options.max_rotation)
        continue;
      const auto [share, known] = agreement(map_points, pose);
      if (known >= options.min_points && (!best || share > best->score))
        best = GridMatch{pose, share};
    }
  if (best) return best;
  // No start stayed within the allowed correction on common ground: the grids do not confirm
  // the estimate where it is (score 0), unless they share no ground at all there (nothing).
  if (agreement(map_points, initial).second < options.min_points) return std::nullopt;
  return GridMatch{initial, 0.0};
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
