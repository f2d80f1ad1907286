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

AlignmentArguments::AlignmentArguments(CommandLine& cli)
    : neighbours_(options_.neighbours),
      iterations_(options_.ransac_iterations),
      min_inliers_(static_cast<long>(options_.min_inliers)),
      seed_(static_cast<long>(options_.seed))
{
  GridAlignmentOptions& o = options_;
  cli.option("--root", root_, "the map the others are put in (default: the best connected)");
  cli.flag("--no-grid-refine", no_grid_refine_, "keep the WiFi estimate (no ICP on the grids)");
  cli.option("--align-neighbours", neighbours_, "signal-space nearest scans per scan (>= 1)");
  cli.option("--align-inlier", o.inlier_distance, "metres: inlier distance; 0: from the data");
  cli.option("--align-inlier-scale", o.inlier_scale, "inlier distance from the data, scale (> 0)");
  cli.option("--align-fit-scale", o.fit_scale, "Cauchy loss scale, share of the inlier distance");
  cli.option("--align-min-span", o.min_sample_span, "metres between a sample's two scans (>= 0)");
  cli.option("--align-min-inliers", min_inliers_, "fewer: no common ground (>= 3)");
  cli.option("--align-min-confidence", o.min_confidence, "least confidence to align, in [0, 1]");
  cli.flag("--align-signal-matches", signal_matches_,
           "plain signal matches instead of the engine's correspondences");
  cli.option("--align-same-radius", o.same_place_radius, "metres: one place (> 0)");
  cli.option("--align-same-quantile", o.same_place_quantile, "quantile, in (0, 1]");
  cli.option("--align-iterations", iterations_, "RANSAC iterations (>= 1)");
  if (!cli.declared("--seed")) cli.option("--seed", seed_, "seed of the RANSAC");
}

GridAlignmentOptions AlignmentArguments::options() const
{
  GridAlignmentOptions o = options_;
  if (neighbours_ < 1) throw std::invalid_argument("option --align-neighbours must be >= 1");
  if (!(o.inlier_distance >= 0.0))
    throw std::invalid_argument("option --align-inlier must be >= 0");
  if (!(o.inlier_scale > 0.0))
    throw std::invalid_argument("option --align-inlier-scale must be > 0");
  if (!(o.fit_scale > 0.0)) throw std::invalid_argument("option --align-fit-scale must be > 0");
  if (!(o.min_sample_span >= 0.0))
    throw std::invalid_argument("option --align-min-span must be >= 0");
  if (min_inliers_ < 3) throw std::invalid_argument("option --align-min-inliers must be >= 3");
  if (!(o.min_confidence >= 0.0 && o.min_confidence <= 1.0))
    throw std::invalid_argument("option --align-min-confidence must be in [0, 1]");
  if (!(o.same_place_radius > 0.0))
    throw std::invalid_argument("option --align-same-radius must be > 0");
  if (!(o.same_place_quantile > 0.0) || o.same_place_quantile > 1.0)
    throw std::invalid_argument("option --align-same-quantile must be in (0, 1]");
  if (iterations_ < 1) throw std::invalid_argument("option --align-iterations must be >= 1");
  if (seed_ < 0) throw std::invalid_argument("option --seed must not be negative");
  o.neighbours = static_cast<int>(neighbours_);
  o.ransac_iterations = static_cast<int>(iterations_);
  o.min_inliers = static_cast<std::size_t>(min_inliers_);
  o.engine_correspondences = !signal_matches_;
  o.seed = static_cast<std::uint64_t>(seed_);
  return o;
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
  return alignGridMapsByFeatures(grids, root);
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
