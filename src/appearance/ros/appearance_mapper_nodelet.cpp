// Nodelet `wifi_map_merge/AppearanceMapperNodelet`: the same AppearanceMapper in a manager, for
// zero-copy images from a camera nodelet. Unloading it saves the graph (~save_on_shutdown).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>
#include <stdexcept>

#include "wifi_map_merge/appearance/ros/appearance_mapper.h"

namespace wifi_map_merge
{
namespace appearance
{
class AppearanceMapperNodelet : public nodelet::Nodelet
{
 public:
  /// The glue object, e.g. to connect AppearanceMapper::addVertexHook from a nodelet that
  /// shares the process; null when the parameters were refused.
  AppearanceMapper* mapper() { return mapper_.get(); }

 private:
  void onInit() override
  {
    try
    {
      mapper_ = std::make_unique<AppearanceMapper>(getNodeHandle(), getPrivateNodeHandle());
    }
    catch (const std::invalid_argument& error)
    {
      // Not rethrown: it would take the whole manager down with the other nodelets.
      NODELET_FATAL_STREAM("appearance_mapper nodelet not started: " << error.what());
    }
  }

  std::unique_ptr<AppearanceMapper> mapper_;
};

}  // namespace appearance
}  // namespace wifi_map_merge

PLUGINLIB_EXPORT_CLASS(wifi_map_merge::appearance::AppearanceMapperNodelet, nodelet::Nodelet)
