// The merger as a node: constructs the glue class and spins (docs/merger.md).
#include <ros/ros.h>

#include "wifi_map_merge/merger/merger_ros.h"

int main(int argc, char** argv)
{
  ros::init(argc, argv, "merger");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::unique_ptr<wifi_map_merge::merger::MergerRos> merger;
  try
  {
    merger = std::make_unique<wifi_map_merge::merger::MergerRos>(nh, pnh);
  }
  catch (const std::exception& error)
  {
    ROS_FATAL("merger: %s", error.what());
    return 1;
  }
  // Two threads: merge_now and save_map wait for the engine without stalling the inputs.
  ros::MultiThreadedSpinner spinner(2);
  spinner.spin();
  merger.reset();
  return 0;
}
