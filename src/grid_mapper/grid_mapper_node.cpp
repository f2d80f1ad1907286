// The `grid_mapper` node: a thin wrapper around GridMapperRos (see grid_mapper_ros.h).
#include <ros/ros.h>

#include "wifi_map_merge/grid_mapper/grid_mapper_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "grid_mapper");
  // Kept alive here: when the last NodeHandle goes, roscpp shuts the node down, and the error
  // message of a failed start would be lost with rosconsole.
  ros::NodeHandle nh, private_nh("~");
  std::unique_ptr<wifi_map_merge::grid_mapper::GridMapperRos> mapper;
  try
  {
    mapper = std::make_unique<wifi_map_merge::grid_mapper::GridMapperRos>(nh, private_nh);
  }
  catch (const std::exception& error)
  {
    ROS_FATAL_STREAM("grid_mapper: " << error.what());
    return 1;
  }
  ros::spin();
  mapper.reset();  // saves on shutdown (Ctrl-C ends ros::spin)
  return 0;
}
