// Node `appearance_mapper`: the camera robot's appearance-graph builder (see AppearanceMapper).
#include <ros/ros.h>

#include <stdexcept>

#include "wifi_map_merge/appearance/ros/appearance_mapper.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "appearance_mapper");
  ros::NodeHandle nh, private_nh("~");
  try
  {
    wifi_map_merge::appearance::AppearanceMapper mapper(nh, private_nh);
    ros::spin();
    mapper.shutdown();  // saves while the process can still log
  }
  catch (const std::invalid_argument& error)
  {
    ROS_FATAL_STREAM("appearance_mapper: " << error.what());
    return 1;
  }
  return 0;
}
