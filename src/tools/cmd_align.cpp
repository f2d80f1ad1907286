// `wmm align DATASET_DIR --out transforms.csv`: the grid maps of a dataset in one frame.
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/tools/feature_alignment.h"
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

GridAlignmentOptions alignmentOptionsFrom(const OptionParser& options)
{
  GridAlignmentOptions o;
  o.neighbours = static_cast<int>(options.getInt("align-neighbours", o.neighbours));
  o.inlier_distance = options.getDouble("align-inlier", o.inlier_distance);
  o.inlier_scale = options.getDouble("align-inlier-scale", o.inlier_scale);
  o.fit_scale = options.getDouble("align-fit-scale", o.fit_scale);
  if (!(o.fit_scale > 0.0)) throw std::invalid_argument("option --align-fit-scale must be > 0");
  o.min_sample_span = options.getDouble("align-min-span", o.min_sample_span);
  o.min_inliers = static_cast<std::size_t>(
      options.getInt("align-min-inliers", static_cast<long>(o.min_inliers)));
  o.min_confidence = options.getDouble("align-min-confidence", o.min_confidence);
  o.engine_correspondences = !options.has("align-signal-matches");
  o.same_place_radius = options.getDouble("align-same-radius", o.same_place_radius);
  o.same_place_quantile = options.getDouble("align-same-quantile", o.same_place_quantile);
  o.ransac_iterations = static_cast<int>(options.getInt("align-iterations", o.ransac_iterations));
  o.seed = static_cast<std::uint64_t>(options.getInt("seed", static_cast<long>(o.seed)));
  if (o.neighbours < 1) throw std::invalid_argument("option --align-neighbours must be >= 1");
  if (!(o.inlier_distance >= 0.0))
    throw std::invalid_argument("option --align-inlier must be >= 0");
  if (!(o.inlier_scale > 0.0))
    throw std::invalid_argument("option --align-inlier-scale must be > 0");
  if (!(o.min_sample_span >= 0.0)) throw std::invalid_argument("option --align-min-span must be >= 0");
  if (o.min_inliers < 3) throw std::invalid_argument("option --align-min-inliers must be >= 3");
  if (o.min_confidence < 0.0 || o.min_confidence > 1.0)
    throw std::invalid_argument("option --align-min-confidence must be in [0, 1]");
  if (!(o.same_place_radius > 0.0))
    throw std::invalid_argument("option --align-same-radius must be > 0");
  if (!(o.same_place_quantile > 0.0) || o.same_place_quantile > 1.0)
    throw std::invalid_argument("option --align-same-quantile must be in (0, 1]");
  if (o.ransac_iterations < 1)
    throw std::invalid_argument("option --align-iterations must be >= 1");
  return o;
}

std::string alignmentOptionsUsage()
{
  return "[--root NAME] [--no-grid-refine] [--align-neighbours N] [--align-inlier M] "
         "[--align-inlier-scale F] "
         "[--align-min-span M] "
         "[--align-min-inliers N] [--align-min-confidence C] [--align-same-radius M] "
         "[--align-same-quantile Q] [--align-signal-matches] [--align-iterations N] [--seed N]";
}

std::vector<MapTransform> alignDatasetGrids(const std::vector<GridWifiMap>& maps,
                                            const std::string& dataset_directory,
                                            const OptionParser& options,
                                            std::vector<PairAlignment>* pairs)
{
  const GridAlignmentOptions alignment = alignmentOptionsFrom(options);
  GridRefinement refine;
  if (!options.has("no-grid-refine") && gridRefinementFactory())
    refine = gridRefinementFactory()(dataset_directory);
  return alignGridMaps(maps, alignment, options.get("root", ""), refine, pairs);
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
  return alignGridMapsByFeatures(grids, root);
}

int runAlign(const CommandArgs& args)
{
  const OptionParser options(args);
  if (options.positional().size() != 1 || !options.has("out"))
  {
    std::cerr << "usage: wmm align DATASET_DIR --out transforms.csv [--method wifi|features] "
              << alignmentOptionsUsage() << "\n";
    return 2;
  }
  std::vector<GridWifiMap> maps;
  try
  {
    maps = readGridMaps(options.positional()[0]);
  }
  catch (const InputError& error)
  {
    std::cerr << "wmm align: " << error.what() << "\n";
    return 1;
  }
  if (maps.size() < 2)
  {
    std::cerr << "wmm align: " << options.positional()[0] << " has " << maps.size()
              << " grid map(s); aligning needs at least two\n";
    return 1;
  }
  const std::string method = options.get("method", "wifi");
  if (method != "wifi" && method != "features")
    throw std::invalid_argument("option --method must be wifi or features, got '" + method + "'");
  std::vector<PairAlignment> pairs;
  const std::vector<MapTransform> transforms =
      method == "features" ? alignByFeatures(maps, options.positional()[0], options.get("root", ""))
                           : alignDatasetGrids(maps, options.positional()[0], options, &pairs);
  writeTransformsCsv(transforms, options.get("out", ""));
  printTransforms(transforms, pairs);
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("align", "align a dataset's grid maps through WiFi -> transforms.csv",
                     runAlign);

}  // namespace tools
}  // namespace wifi_map_merge
