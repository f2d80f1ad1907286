// The nodelet `wifi_map_merge/GridMapperNodelet`: a thin wrapper around GridMapperRos.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "wifi_map_merge/grid_mapper/grid_mapper_ros.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
class GridMapperNodelet : public nodelet::Nodelet
{
 private:
  void onInit() override
  {
    try
    {
      mapper_ = std::make_unique<GridMapperRos>(getNodeHandle(), getPrivateNodeHandle());
    }
    catch (const std::exception& error)
    {
      NODELET_FATAL_STREAM("grid_mapper: " << error.what());
      throw;
    }
  }

  std::unique_ptr<GridMapperRos> mapper_;  ///< saves on unload
};

}  // namespace grid_mapper
}  // namespace wifi_map_merge

PLUGINLIB_EXPORT_CLASS(wifi_map_merge::grid_mapper::GridMapperNodelet, nodelet::Nodelet)
