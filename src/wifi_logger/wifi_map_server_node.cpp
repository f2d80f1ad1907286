// The `wifi_map_server` node: a thin wrapper around WifiMapServerRos (wifi_map_server_ros.h).
#include <ros/ros.h>

#include "wifi_map_merge/wifi_logger/wifi_map_server_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "wifi_map_server");
  // Kept alive here: when the last NodeHandle goes, roscpp shuts the node down, and the error
  // message of a failed start would be lost with rosconsole.
  ros::NodeHandle nh, private_nh("~");
  std::unique_ptr<wifi_map_merge::wifi_logger::WifiMapServerRos> server;
  try
  {
    server = std::make_unique<wifi_map_merge::wifi_logger::WifiMapServerRos>(nh, private_nh);
  }
  catch (const std::exception& error)
  {
    ROS_FATAL_STREAM("wifi_map_server: " << error.what());
    return 1;
  }
  ros::spin();
  return 0;
}
