#include "wifi_map_merge/grid_mapper/grid_refinement.h"

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/slam/CICP.h>

#include <cmath>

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

struct IcpResult
{
  Pose2D pose;
  double goodness = 0.0;
};

/// Coarse to fine: the matching distance starts at the WiFi estimate's error scale and shrinks
/// by ALFA each time ICP settles, down to about a cell.
IcpResult runIcp(const mrpt::maps::CSimplePointsMap& parent,
                 const mrpt::maps::CSimplePointsMap& map, const Pose2D& start,
                 const GridRefinementOptions& options, double resolution)
{
  mrpt::slam::CICP icp;
  icp.options.ICP_algorithm = mrpt::slam::icpClassic;
  icp.options.maxIterations = 200;
  icp.options.thresholdDist = options.start_distance;
  icp.options.thresholdAng = 0.0;
  icp.options.ALFA = 0.5;
  icp.options.smallestThresholdDist = 2.0 * resolution;
  icp.options.doRANSAC = false;
  mrpt::slam::CICP::TReturnInfo info;
  const auto pdf =
      icp.Align(&parent, &map, mrpt::poses::CPose2D(start.x, start.y, start.yaw), info);
  const mrpt::poses::CPose2D mean = pdf->getMeanVal();
  return {{mean.x(), mean.y(), wrapAngle(mean.phi())}, info.goodness};
}
}  // namespace

std::optional<Pose2D> refineOnGrids(const OccupancyGrid& parent, const OccupancyGrid& map,
                                    const Pose2D& initial, const GridRefinementOptions& options)
{
  if (!parent.check().empty() || !map.check().empty()) return std::nullopt;
  const mrpt::maps::CSimplePointsMap parent_points = occupiedPoints(parent);
  const mrpt::maps::CSimplePointsMap map_points = occupiedPoints(map);
  if (parent_points.size() < options.min_points || map_points.size() < options.min_points)
    return std::nullopt;
  const double resolution = std::max(parent.resolution, map.resolution);
  // A few starts around the WiFi estimate: ICP from one start falls into the nearest wall's
  // minimum; the best-matched of them is kept.
  IcpResult best;
  best.goodness = -1.0;
  for (const double yaw_step : {0.0, -1.0, 1.0})
    for (const auto& [dx, dy] :
         {std::pair{0.0, 0.0}, {1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}})
    {
      const Pose2D start{initial.x + dx * options.start_step, initial.y + dy * options.start_step,
                         wrapAngle(initial.yaw + yaw_step * options.start_yaw_step)};
      const IcpResult r = runIcp(parent_points, map_points, start, options, resolution);
      if (r.goodness > best.goodness) best = r;
    }
  const double moved = std::hypot(best.pose.x - initial.x, best.pose.y - initial.y);
  if (best.goodness < options.min_goodness || moved > options.max_correction ||
      std::abs(wrapAngle(best.pose.yaw - initial.yaw)) > options.max_rotation)
    return std::nullopt;
  return best.pose;
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
