// Built into `wmm` with the grid_mapper component: the alignment's refinement on the dataset's
// grid_<name>/map.yaml grids through MRPT's ICP (grid_mapper/grid_refinement.h).
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>

#include "wifi_map_merge/grid_mapper/grid_refinement.h"
#include "wifi_map_merge/tools/grid_alignment_tool.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
GridRefinement refinementOnDatasetGrids(const std::string& dataset_directory)
{
  // Grids are read once, when a pair first needs them (pairs run in parallel, hence the lock;
  // a map's entries never move once made); a missing grid leaves the WiFi estimate.
  auto grids = std::make_shared<std::map<std::string, std::optional<OccupancyGrid>>>();
  auto lock = std::make_shared<std::mutex>();
  const auto gridOf = [grids, lock,
                       dataset_directory](const std::string& name) -> const OccupancyGrid*
  {
    const std::lock_guard<std::mutex> guard(*lock);
    auto it = grids->find(name);
    if (it == grids->end())
    {
      const auto yaml = std::filesystem::path(dataset_directory) / ("grid_" + name) / "map.yaml";
      std::optional<OccupancyGrid> grid;
      if (std::filesystem::exists(yaml))
      {
        try
        {
          grid = readMapServerFiles(yaml.string(), name);
        }
        catch (const std::exception& error)
        {
          std::cerr << "wmm: grid map '" << name << "' not refined: " << error.what() << "\n";
        }
      }
      it = grids->emplace(name, std::move(grid)).first;
    }
    return it->second ? &*it->second : nullptr;
  };
  return [gridOf](const std::string& parent, const std::string& map,
                  const Pose2D& initial) -> std::optional<GridMatch>
  {
    const OccupancyGrid* a = gridOf(parent);
    const OccupancyGrid* b = gridOf(map);
    if (!a || !b) return std::nullopt;
    return grid_mapper::refineOnGrids(*a, *b, initial);
  };
}

const bool registered = []
{
  gridRefinementFactory() = refinementOnDatasetGrids;
  return true;
}();
}  // namespace

}  // namespace tools
}  // namespace wifi_map_merge
