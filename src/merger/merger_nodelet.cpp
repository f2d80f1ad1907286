// The merger as a nodelet (wifi_map_merge/MergerNodelet): the same glue class as merger_node.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "wifi_map_merge/merger/merger_ros.h"

namespace wifi_map_merge::merger
{
class MergerNodelet : public nodelet::Nodelet
{
 public:
  ~MergerNodelet() override { merger_.reset(); }

 private:
  void onInit() override
  {
    try
    {
      // Multi-threaded queues: services wait for the engine while inputs keep flowing.
      merger_ = std::make_unique<MergerRos>(getMTNodeHandle(), getMTPrivateNodeHandle());
    }
    catch (const std::exception& error)
    {
      NODELET_FATAL("merger: %s", error.what());
      throw;
    }
  }

  std::unique_ptr<MergerRos> merger_;
};

}  // namespace wifi_map_merge::merger

PLUGINLIB_EXPORT_CLASS(wifi_map_merge::merger::MergerNodelet, nodelet::Nodelet)
