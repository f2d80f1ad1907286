#include "wifi_map_merge/core/grid_composition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace wifi_map_merge
{
namespace
{
/// The pose of a grid's cell (0, 0) corner frame in the merged frame.
Pose2D cornerPose(const PlacedGrid& placed)
{
  const OccupancyGrid& g = *placed.grid;
  return compose(placed.pose, Pose2D{g.origin.x(), g.origin.y(), g.origin_yaw});
}

struct Box
{
  Eigen::Vector2d low = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d high = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  void add(const Eigen::Vector2d& p)
  {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
};

/// The merged-frame bounding box of a grid's four outer corners.
Box bounds(const PlacedGrid& placed)
{
  const OccupancyGrid& g = *placed.grid;
  const Pose2D corner = cornerPose(placed);
  const double w = g.width * g.resolution, h = g.height * g.resolution;
  Box box;
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(w, 0), Eigen::Vector2d(0, h), Eigen::Vector2d(w, h)})
    box.add(corner.apply(p));
  return box;
}

void checkInputs(const std::vector<PlacedGrid>& grids, const CompositionOptions& options)
{
  if (!(options.resolution >= 0.0) || !std::isfinite(options.resolution))
    throw std::invalid_argument("composition resolution " + std::to_string(options.resolution) +
                                " is not >= 0");
  if (!(options.clamp > 0.0 && options.clamp < 50.0))
    throw std::invalid_argument("composition clamp " + std::to_string(options.clamp) +
                                " is not in (0, 50)");
  for (std::size_t i = 0; i < grids.size(); ++i)
  {
    if (!grids[i].grid) throw std::invalid_argument("grid " + std::to_string(i) + " is null");
    const std::string why = grids[i].grid->check();
    if (!why.empty()) throw std::invalid_argument("grid map '" + grids[i].grid->name + "': " + why);
    const Pose2D& p = grids[i].pose;
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw))
      throw std::invalid_argument("grid map '" + grids[i].grid->name + "': pose is not finite");
  }
}

/// Sums one grid's evidence into the output's log-odds (and marks the cells it knows).
void addGrid(const PlacedGrid& placed, double clamp, const OccupancyGrid& out,
             std::vector<double>& log_odds, std::vector<char>& known)
{
  const OccupancyGrid& g = *placed.grid;
  const Pose2D to_grid = inverse(cornerPose(placed));  // merged frame -> grid's corner frame
  const int k = std::max(1, static_cast<int>(std::ceil(out.resolution / g.resolution - 1e-9)));
  const Box box = bounds(placed);
  const int col0 =
      std::max(0, static_cast<int>(std::floor((box.low.x() - out.origin.x()) / out.resolution)));
  const int row0 =
      std::max(0, static_cast<int>(std::floor((box.low.y() - out.origin.y()) / out.resolution)));
  const int col1 =
      std::min(out.width - 1,
               static_cast<int>(std::floor((box.high.x() - out.origin.x()) / out.resolution)));
  const int row1 =
      std::min(out.height - 1,
               static_cast<int>(std::floor((box.high.y() - out.origin.y()) / out.resolution)));
  const double step = out.resolution / k;
  for (int row = row0; row <= row1; ++row)
    for (int col = col0; col <= col1; ++col)
    {
      double sum = 0.0;
      int samples = 0;
      for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i)
        {
          const Eigen::Vector2d at =
              out.origin + Eigen::Vector2d(col * out.resolution + (i + 0.5) * step,
                                           row * out.resolution + (j + 0.5) * step);
          const Eigen::Vector2d local = to_grid.apply(at);
          const int c = static_cast<int>(std::floor(local.x() / g.resolution));
          const int r = static_cast<int>(std::floor(local.y() / g.resolution));
          if (c < 0 || r < 0 || c >= g.width || r >= g.height) continue;
          const int value = g.at(c, r);
          if (value < 0) continue;  // unknown: no evidence
          sum += cellLogOdds(value, clamp);
          ++samples;
        }
      if (samples == 0) continue;
      const std::size_t index = static_cast<std::size_t>(row) * out.width + col;
      log_odds[index] += sum / samples;
      known[index] = 1;
    }
}
}  // namespace

double cellLogOdds(int value, double clamp)
{
  const double p = std::clamp(static_cast<double>(value), clamp, 100.0 - clamp) / 100.0;
  return std::log(p / (1.0 - p));
}

std::int8_t cellValue(double log_odds, double clamp)
{
  const double percent = 100.0 / (1.0 + std::exp(-log_odds));
  // As certain as the clamp or more is certain: a grid's own 0 and 100 come back unchanged.
  if (percent <= clamp + 1e-6) return 0;
  if (percent >= 100.0 - clamp - 1e-6) return 100;
  return static_cast<std::int8_t>(std::lround(percent));
}

OccupancyGrid composeGrids(const std::vector<PlacedGrid>& grids, const CompositionOptions& options)
{
  checkInputs(grids, options);
  OccupancyGrid out;
  out.name = options.name;
  out.frame = options.frame;
  if (grids.empty()) return out;
  out.resolution = options.resolution;
  Box box;
  for (const PlacedGrid& placed : grids)
  {
    if (options.resolution == 0.0)
      out.resolution = out.resolution == 0.0 ? placed.grid->resolution
                                             : std::min(out.resolution, placed.grid->resolution);
    const Box b = bounds(placed);
    box.add(b.low);
    box.add(b.high);
  }
  out.origin = box.low;
  // A hair below a whole number of cells is that number (corners computed through sin/cos).
  const double width = std::ceil((box.high.x() - box.low.x()) / out.resolution - 1e-6);
  const double height = std::ceil((box.high.y() - box.low.y()) / out.resolution - 1e-6);
  if (width * height > static_cast<double>(options.max_cells))
    throw std::invalid_argument("the merged grid would be " +
                                std::to_string(static_cast<long long>(width)) + " x " +
                                std::to_string(static_cast<long long>(height)) +
                                " cells, more than " + std::to_string(options.max_cells));
  out.width = std::max(1, static_cast<int>(width));
  out.height = std::max(1, static_cast<int>(height));
  std::vector<double> log_odds(static_cast<std::size_t>(out.width) * out.height, 0.0);
  std::vector<char> known(log_odds.size(), 0);
  for (const PlacedGrid& placed : grids) addGrid(placed, options.clamp, out, log_odds, known);
  out.cells.assign(log_odds.size(), -1);
  for (std::size_t i = 0; i < log_odds.size(); ++i)
    if (known[i]) out.cells[i] = cellValue(log_odds[i], options.clamp);
  return out;
}

}  // namespace wifi_map_merge
