// The alignment of a dataset's grid maps, shared by `wmm align` and `wmm merge --transforms`.
// The grid refinement needs MRPT, which the engine-only binary does not load: the grid_mapper
// component registers a factory for it (src/tools/grid_refinement_tool.cpp) when built in. The
// image-feature baseline is registered the same way, in `wmm` only.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "wifi_map_merge/core/alignment_option_schema.h"
#include "wifi_map_merge/core/grid_alignment.h"
#include "wifi_map_merge/core/occupancy_grid.h"
#include "wifi_map_merge/tools/command.h"
#include "wifi_map_merge/tools/option_arguments.h"

namespace wifi_map_merge
{
namespace tools
{
/// Makes the refinement on a dataset directory's grid_<name>/map.yaml grids.
using GridRefinementFactory = std::function<GridRefinement(const std::string& dataset_directory)>;
GridRefinementFactory& gridRefinementFactory();
/// The grids aligned by image features alone (`wmm align --method features`, tools/
/// feature_alignment.h): registered by src/tools/feature_alignment_tool.cpp in `wmm`; empty in
/// the engine-only binary, which does not load OpenCV's features2d.
using GridFeatureAligner = std::function<std::vector<MapTransform>(std::vector<OccupancyGrid> grids,
                                                                   const std::string& root)>;
GridFeatureAligner& gridFeatureAligner();

/// The alignment's options on a command line: --root NAME, --no-grid-refine, --align-<name> for
/// each option of core/alignment_option_schema.h, and --seed unless the command line has one
/// already (the engine's, for `wmm merge --transforms`).
class AlignmentArguments
{
 public:
  explicit AlignmentArguments(CommandLine& cli);
  /// The seed of a --seed declared by someone else, when it was given.
  void useSeed(long seed) { seed_ = seed; }
  /// After parsing: the values given, by option name (the schema's options only).
  OptionValues given() const { return arguments_.given(); }
  /// After parsing; throws std::invalid_argument naming the option out of range.
  GridAlignmentOptions options() const;
  const std::string& root() const { return root_; }
  bool refineOnGrids() const { return !no_grid_refine_; }

 private:
  OptionArguments arguments_;
  long seed_;
  std::string root_;
  bool no_grid_refine_ = false;
};

/// `args` (alignment options only) as `wmm align` reads them; for tests.
GridAlignmentOptions alignmentOptionsFromArguments(const CommandArgs& args);

/// Every grid map of the dataset aligned (refined on its grids unless --no-grid-refine, when
/// the refinement is built in); --root NAME picks the root.
std::vector<MapTransform> alignDatasetGrids(const std::vector<GridWifiMap>& maps,
                                            const std::string& dataset_directory,
                                            const AlignmentArguments& arguments,
                                            std::vector<PairAlignment>* pairs = nullptr);

}  // namespace tools
}  // namespace wifi_map_merge
