// `wmm align DATASET_DIR --out transforms.csv`: the grid maps of a dataset in one frame.
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <utility>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/tools/grid_alignment_tool.h"

namespace wifi_map_merge
{
namespace tools
{
GridRefinementFactory& gridRefinementFactory()
{
  static GridRefinementFactory factory;
  return factory;
}

GridFeatureAligner& gridFeatureAligner()
{
  static GridFeatureAligner aligner;
  return aligner;
}

std::vector<MapTransform> alignDatasetGrids(const std::vector<GridWifiMap>& maps,
                                            const std::string& dataset_directory,
                                            const AlignmentArguments& arguments,
                                            std::vector<PairAlignment>* pairs)
{
  const GridAlignmentOptions alignment = arguments.options();
  GridRefinement refine;
  if (arguments.refineOnGrids() && gridRefinementFactory())
    refine = gridRefinementFactory()(dataset_directory);
  return alignGridMaps(maps, alignment, arguments.root(), refine, pairs);
}

namespace
{
void printTransforms(const std::vector<MapTransform>& transforms,
                     const std::vector<PairAlignment>& pairs)
{
  for (const PairAlignment& p : pairs)
    std::cerr << "pair '" << p.parent << "' <- '" << p.map << "': " << p.correspondences
              << " signal matches, " << p.inliers << " consistent within " << p.inlier_distance
              << " m, signals alike on " << std::lround(100.0 * p.signal_agreement) << " % of "
              << p.predicted_overlap << " scans put together"
              << (p.aligned ? ", confidence " + std::to_string(p.confidence) : "; " + p.reason)
              << "\n";
  for (const MapTransform& t : transforms)
  {
    std::cerr << "grid map '" << t.map << "': ";
    if (!t.aligned())
      std::cerr << "not aligned (no common ground with any other grid map)\n";
    else
      std::cerr << "in '" << t.parent << "' at (" << t.pose.x << ", " << t.pose.y << ", yaw "
                << t.pose.yaw << "), confidence " << t.confidence << "\n";
  }
}

/// --method features: the baseline on the maps' occupancy grids alone (m-explore's way).
std::vector<MapTransform> alignByFeatures(const std::vector<GridWifiMap>& maps,
                                          const std::string& dataset, const std::string& root)
{
  std::vector<OccupancyGrid> grids;
  for (const GridWifiMap& map : maps)
  {
    const std::string yaml = dataset + "/grid_" + map.name + "/map.yaml";
    try
    {
      grids.push_back(readMapServerFiles(yaml, map.name));
    }
    catch (const std::runtime_error& error)
    {
      throw std::runtime_error(std::string(error.what()) +
                               " (--method features needs every grid map's map.yaml)");
    }
  }
  if (!gridFeatureAligner())
    throw std::runtime_error(
        "--method features is in `wmm`, not in wmm_engine (scripts/wmm runs align with wmm)");
  return gridFeatureAligner()(std::move(grids), root);
}

int runAlign(const CommandArgs& args)
{
  CommandLine cli("align", "The grid maps of a dataset in one frame, through their WiFi.");
  std::string dataset, out, method = "wifi";
  cli.positional("DATASET_DIR", dataset, "the dataset (docs/formats.md)");
  cli.option("--out", out, "transforms.csv to write", true);
  cli.option("--method", method,
             "wifi (the engine's signal correspondences) or features (the grids' images alone)");
  const AlignmentArguments alignment(cli);
  if (!cli.parse(args)) return 0;
  if (method != "wifi" && method != "features")
    throw std::invalid_argument("option --method must be wifi or features, got '" + method + "'");
  std::vector<GridWifiMap> maps;
  try
  {
    maps = readGridMaps(dataset);
  }
  catch (const InputError& error)
  {
    std::cerr << "wmm align: " << error.what() << "\n";
    return 1;
  }
  if (maps.size() < 2)
  {
    std::cerr << "wmm align: " << dataset << " has " << maps.size()
              << " grid map(s); aligning needs at least two\n";
    return 1;
  }
  std::vector<PairAlignment> pairs;
  const std::vector<MapTransform> transforms =
      method == "features" ? alignByFeatures(maps, dataset, alignment.root())
                           : alignDatasetGrids(maps, dataset, alignment, &pairs);
  writeTransformsCsv(transforms, out);
  printTransforms(transforms, pairs);
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("align", "align a dataset's grid maps through WiFi -> transforms.csv",
                     runAlign);

}  // namespace tools
}  // namespace wifi_map_merge
