// The `wifi_logger` node: a thin wrapper around WifiLoggerRos (see wifi_logger_ros.h).
#include <ros/ros.h>

#include "wifi_map_merge/wifi_logger/wifi_logger_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "wifi_logger");
  // Kept alive here: when the last NodeHandle goes, roscpp shuts the node down, and the error
  // message of a failed start would be lost with rosconsole.
  ros::NodeHandle nh, private_nh("~");
  std::unique_ptr<wifi_map_merge::wifi_logger::WifiLoggerRos> logger;
  try
  {
    logger = std::make_unique<wifi_map_merge::wifi_logger::WifiLoggerRos>(nh, private_nh);
  }
  catch (const std::exception& error)
  {
    ROS_FATAL_STREAM("wifi_logger: " << error.what());
    return 1;
  }
  ros::spin();
  logger.reset();  // saves on shutdown (Ctrl-C ends ros::spin)
  return 0;
}
