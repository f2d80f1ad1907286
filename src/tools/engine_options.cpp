#include "wifi_map_merge/tools/engine_options.h"

#include <filesystem>
#include <stdexcept>

namespace wifi_map_merge
{
namespace tools
{
namespace
{
/// The tuned parameter file shipped with the package (config/occ_params.yaml).
std::string defaultParametersFile()
{
#ifdef WMM_SOURCE_DIR
  const std::string path = std::string(WMM_SOURCE_DIR) + "/config/occ_params.yaml";
  if (std::filesystem::exists(path)) return path;
#endif
  return "";
}
}  // namespace

std::string engineOptionsUsage()
{
  return "[--mode paper|improved] [--occ calibrated|svm|pca|kmeans|nnratio|gaussian] "
         "[--occ-params FILE] [--seed N] [--trees N] [--sigma M] [--k N] [--distance-power P] "
         "[--place gmm|knn] [--no-refine] [--refine-method fusion|graph|mixture] "
         "[--neighbour-weight W] "
         "[--no-card-offset] [--keep-new-aps] [--no-deficit] [--no-dispersion] "
         "[--distance-weight] [--excess-averages] "
         "[--no-dbm-neighbours] "
         "[--no-smoothing] "
         "[--smoothing X] [--boundary-radius M] [--score distance|excess|combined] "
         "[--excess-tolerance DB] [--excess-cap DB] [--excess-quantile Q] [--d-max M] [--s-min N] "
         "[--repr dbm|powed]";
}

EngineOptions engineOptionsFrom(const OptionParser& o)
{
  const std::string mode = o.get("mode", "improved");
  if (mode != "paper" && mode != "improved") throw std::invalid_argument("option --mode must be paper or improved");
  EngineOptions e = mode == "paper" ? EngineOptions::paper() : EngineOptions();
  e.overlap.method = o.get("occ", e.overlap.method);
  e.overlap.parameters_file = o.get("occ-params", defaultParametersFile());
  const long seed = o.getInt("seed", 0);
  e.forest.seed = static_cast<int>(seed);
  e.clustering.seed = static_cast<unsigned>(seed);
  e.forest.trees = static_cast<int>(o.getInt("trees", e.forest.trees));
  e.gmm_sigma = o.getDouble("sigma", e.gmm_sigma);
  e.regression_neighbours = static_cast<int>(o.getInt("k", e.regression_neighbours));
  e.regression_distance_power = o.getDouble("distance-power", e.regression_distance_power);
  e.placement = o.get("place", e.placement);
  if (o.has("no-refine")) e.refine = false;
  e.neighbour_weight = o.getDouble("neighbour-weight", e.neighbour_weight);
  e.refine_method = o.get("refine-method", e.refine_method);
  if (o.has("no-card-offset")) e.overlap.estimate_card_offset = false;
  if (o.has("keep-new-aps")) e.overlap.ignore_new_access_points = false;
  if (o.has("no-deficit")) e.overlap.deficit = false;
  if (o.has("no-dispersion")) e.overlap.dispersion = false;
  if (o.has("excess-averages")) e.overlap.excess_only_lowers = false;
  if (o.has("distance-weight")) e.overlap.adapt_distance_weight = true;
  if (o.has("no-distance-weight")) e.overlap.adapt_distance_weight = false;
  if (o.has("no-dbm-neighbours")) e.dbm_neighbours_on_mismatch = false;
  if (o.has("no-smoothing")) e.overlap.graph_smoothing = false;
  e.overlap.smoothing_strength = o.getDouble("smoothing", e.overlap.smoothing_strength);
  e.overlap.boundary_radius = o.getDouble("boundary-radius", e.overlap.boundary_radius);
  e.overlap.boundary_quantile = o.getDouble("boundary-quantile", e.overlap.boundary_quantile);
  e.overlap.score = o.get("score", e.overlap.score);
  e.overlap.excess_quantile = o.getDouble("excess-quantile", e.overlap.excess_quantile);
  e.overlap.excess_tolerance_db = o.getDouble("excess-tolerance", e.overlap.excess_tolerance_db);
  e.overlap.excess_cap_db = o.getDouble("excess-cap", e.overlap.excess_cap_db);
  e.clustering.max_diameter = o.getDouble("d-max", e.clustering.max_diameter);
  e.clustering.min_size = static_cast<std::size_t>(o.getInt("s-min", static_cast<long>(e.clustering.min_size)));
  if (o.has("repr")) e.features.representation = parseRepresentation(o.get("repr", ""));
  e.validate();
  return e;
}

}  // namespace tools
}  // namespace wifi_map_merge
