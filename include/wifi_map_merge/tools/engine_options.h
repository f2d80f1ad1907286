// Engine options from the command line, in one place for every command that merges.
#pragma once

#include <string>

#include "wifi_map_merge/core/grid_model.h"
#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace tools
{
/// --mode paper|improved, --occ calibrated|svm|pca|kmeans|nnratio|gaussian, --occ-params FILE,
/// --seed N, --trees N, --sigma M, --k N, --place gmm|knn, --no-refine, --no-card-offset,
/// --keep-new-aps, --no-deficit, --no-dispersion, --no-smoothing, --smoothing X,
/// --boundary-radius M, --d-max M, --s-min N, --repr dbm|powed.
/// Throws std::invalid_argument naming the option to fix.
EngineOptions engineOptionsFrom(const OptionParser& options);
std::string engineOptionsUsage();

}  // namespace tools
}  // namespace wifi_map_merge
