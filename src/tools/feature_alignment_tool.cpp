// Built into `wmm` only: `wmm align --method features`, the image-feature baseline
// (tools/feature_alignment.h), whose OpenCV modules the engine-only binary does not load.
#include <utility>

#include "wifi_map_merge/tools/feature_alignment.h"
#include "wifi_map_merge/tools/grid_alignment_tool.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
const bool registered = []
{
  gridFeatureAligner() = [](std::vector<OccupancyGrid> grids, const std::string& root)
  { return alignGridMapsByFeatures(std::move(grids), root); };
  return true;
}();
}  // namespace

}  // namespace tools
}  // namespace wifi_map_merge
