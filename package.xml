<?xml version="1.0"?>
<package format="2">
  <name>wifi_map_merge</name>
  <version>0.1.0</version>
  <description>
    Merges maps built by different kinds of robots (occupancy grids from laser robots,
    appearance graphs from camera robots) using the WiFi signal strength both logged,
    after Erinc, Balaguer and Carpin, "Heterogeneous Map Merging Using WiFi Signals" (IROS 2013).
  </description>
  <maintainer email="wifi_map_merge@example.com">wifi_map_merge developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>rospy</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>tf2</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>cv_bridge</depend>
  <depend>eigen</depend>
  <build_depend>cli11</build_depend>
  <depend>mrpt2</depend>
  <depend>lcm</depend>
  <depend>libssl-dev</depend>
  <depend>zlib</depend>

  <exec_depend>rviz</exec_depend>

  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
