// The alignment of a dataset's grid maps, shared by `wmm align` and `wmm merge --transforms`.
// The grid refinement needs MRPT, which the engine-only binary does not load: the grid_mapper
// component registers a factory for it (src/tools/grid_refinement_tool.cpp) when built in.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "wifi_map_merge/core/grid_alignment.h"
#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace tools
{
/// Makes the refinement on a dataset directory's grid_<name>/map.yaml grids.
using GridRefinementFactory = std::function<GridRefinement(const std::string& dataset_directory)>;
GridRefinementFactory& gridRefinementFactory();

/// --align-neighbours N, --align-inlier M, --align-min-span M, --align-min-inliers N, --align-min-confidence C,
/// --align-same-radius M, --align-same-quantile Q, --align-iterations N, --seed N. Throws
/// std::invalid_argument naming the option.
GridAlignmentOptions alignmentOptionsFrom(const OptionParser& options);
std::string alignmentOptionsUsage();

/// Every grid map of the dataset aligned (refined on its grids unless --no-grid-refine, when
/// the refinement is built in); --root NAME picks the root.
std::vector<MapTransform> alignDatasetGrids(const std::vector<GridWifiMap>& maps,
                                            const std::string& dataset_directory,
                                            const OptionParser& options,
                                            std::vector<PairAlignment>* pairs = nullptr);

}  // namespace tools
}  // namespace wifi_map_merge
