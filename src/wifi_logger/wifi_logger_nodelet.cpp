// The nodelet `wifi_map_merge/WifiLoggerNodelet`: a thin wrapper around WifiLoggerRos.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "wifi_map_merge/wifi_logger/wifi_logger_ros.h"

namespace wifi_map_merge
{
namespace wifi_logger
{
class WifiLoggerNodelet : public nodelet::Nodelet
{
 private:
  void onInit() override
  {
    try
    {
      logger_ = std::make_unique<WifiLoggerRos>(getNodeHandle(), getPrivateNodeHandle());
    }
    catch (const std::exception& error)
    {
      NODELET_FATAL_STREAM("wifi_logger: " << error.what());
      throw;
    }
  }

  std::unique_ptr<WifiLoggerRos> logger_;  ///< saves on unload
};

}  // namespace wifi_logger
}  // namespace wifi_map_merge

PLUGINLIB_EXPORT_CLASS(wifi_map_merge::wifi_logger::WifiLoggerNodelet, nodelet::Nodelet)
