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
/// cells, put into the parent's frame by `pose`, that land on a known cell of the parent and
/// within two cells of one of its walls. MRPT's ICP goodness counts every cell of the map, so
/// a map that covers ground the parent never saw scores low even when placed right, and a
/// self-similar building (a row of equal rooms) scores high when folded onto itself.
struct Agreement
{
  std::size_t known = 0;
  double share = 0.0;
};

Agreement agreementOnKnownGround(const OccupancyGrid& parent,
                                 const mrpt::maps::CSimplePointsMap& map, const Pose2D& pose)
{
  // The parent's walls dilated by two cells, and its known cells, by cell index.
  std::vector<std::uint8_t> near_wall(parent.cells.size(), 0);
  for (int row = 0; row < parent.height; ++row)
    for (int col = 0; col < parent.width; ++col)
      if (parent.at(col, row) >= 100.0 * kOccupiedThresh)
        for (int dr = -2; dr <= 2; ++dr)
          for (int dc = -2; dc <= 2; ++dc)
          {
            const int r = row + dr, c = col + dc;
            if (r >= 0 && c >= 0 && r < parent.height && c < parent.width)
              near_wall[static_cast<std::size_t>(r) * parent.width + c] = 1;
          }
  const Pose2D to_cells =
      compose(inverse(Pose2D{parent.origin.x(), parent.origin.y(), parent.origin_yaw}), pose);
  Agreement agreement;
  std::size_t matched = 0;
  for (std::size_t i = 0; i < map.size(); ++i)
  {
    float x = 0.0f, y = 0.0f, z = 0.0f;
    map.getPoint(i, x, y, z);
    const Eigen::Vector2d p = to_cells.apply({x, y}) / parent.resolution;
    const int col = static_cast<int>(std::floor(p.x())), row = static_cast<int>(std::floor(p.y()));
    if (col < 0 || row < 0 || col >= parent.width || row >= parent.height) continue;
    const std::size_t cell = static_cast<std::size_t>(row) * parent.width + col;
    if (parent.cells[cell] < 0 && !near_wall[cell]) continue;
    ++agreement.known;
    matched += near_wall[cell];
  }
  agreement.share = agreement.known ? static_cast<double>(matched) / agreement.known : 0.0;
  return agreement;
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

std::optional<GridMatch> refineOnGrids(const OccupancyGrid& parent, const OccupancyGrid& map,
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
  if (moved > options.max_correction ||
      std::abs(wrapAngle(best.pose.yaw - initial.yaw)) > options.max_rotation)
    return std::nullopt;
  const Agreement agreement = agreementOnKnownGround(parent, map_points, best.pose);
  if (agreement.known < options.min_points || agreement.share < options.min_goodness)
    return std::nullopt;
  return GridMatch{best.pose, agreement.share};
}

}  // namespace grid_mapper
}  // namespace wifi_map_merge
