<launch>
  <!-- The laser robot's front end: occupancy-grid SLAM (MRPT ICP) and its WiFi log.
       Subscribes: scan (sensor_msgs/LaserScan), wifi (wifi_map_merge/WifiScan), tf odom->base_link.
       Publishes: map (nav_msgs/OccupancyGrid), wifi_map (wifi_map_merge/WifiMap, whole),
       wifi_map_updates (wifi_map_merge/WifiMapUpdate, the scans added between two whole maps),
       tf map->odom.
       Service: save_map (wifi_map_merge/SaveMap). Parameters: config/grid_mapper.yaml. -->

  <!-- Name of the grid map (dataset folder grid_<map_name>), [a-z0-9_]+. -->
  <arg name="map_name" default="a"/>
  <!-- Folder for save_map's default, the save on shutdown and the journal; empty = $ROS_HOME/wifi_map_merge/grid_<map_name>. -->
  <arg name="output_directory" default=""/>
  <!-- REP-105 frames. -->
  <arg name="map_frame" default="map"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="base_frame" default="base_link"/>
  <!-- Topics the front end reads. -->
  <arg name="scan_topic" default="scan"/>
  <arg name="wifi_topic" default="wifi"/>
  <!-- MRPT SLAM configuration and ROS parameter file. -->
  <arg name="slam_config" default="$(find wifi_map_merge)/config/grid_mapper.ini"/>
  <arg name="params" default="$(find wifi_map_merge)/config/grid_mapper.yaml"/>
  <!-- true: replaying a bag that publishes /clock (rosbag play with its clock option). -->
  <arg name="use_sim_time" default="false"/>
  <!-- true: load as wifi_map_merge/GridMapperNodelet into a manager instead of a node. -->
  <arg name="nodelet" default="false"/>
  <!-- Manager to load into when nodelet is true; empty starts a standalone one. -->
  <arg name="nodelet_manager" default=""/>
  <!-- true: also run the WiFi card reader (scripts/wifi_scanner) on this machine. -->
  <arg name="wifi_scanner" default="false"/>
  <!-- Wireless interface of the WiFi card reader. -->
  <arg name="wifi_interface" default="wlan0"/>

  <!-- The global clock parameter, even when this file is included in a namespace (a relative
       name would become /<ns>/use_sim_time, which ROS ignores). A launch file that includes
       this one passes its own use_sim_time so that both agree. -->
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <group unless="$(arg nodelet)">
    <node pkg="wifi_map_merge" type="grid_mapper" name="grid_mapper" output="screen">
      <rosparam command="load" file="$(arg params)"/>
      <param name="map_name" value="$(arg map_name)"/>
      <param name="output_directory" value="$(arg output_directory)"/>
      <param name="map_frame" value="$(arg map_frame)"/>
      <param name="odom_frame" value="$(arg odom_frame)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
      <param name="slam_config" value="$(arg slam_config)"/>
      <remap from="scan" to="$(arg scan_topic)"/>
      <remap from="wifi" to="$(arg wifi_topic)"/>
    </node>
  </group>

  <!-- $(eval) must be a whole attribute: the manager's name is computed here. -->
  <arg name="manager_name" value="$(eval nodelet_manager if nodelet_manager else 'grid_robot_manager')"/>

  <group if="$(arg nodelet)">
    <node if="$(eval nodelet_manager == '')" pkg="nodelet" type="nodelet" name="grid_robot_manager"
          args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="grid_mapper" output="screen"
          args="load wifi_map_merge/GridMapperNodelet $(arg manager_name)">
      <rosparam command="load" file="$(arg params)"/>
      <param name="map_name" value="$(arg map_name)"/>
      <param name="output_directory" value="$(arg output_directory)"/>
      <param name="map_frame" value="$(arg map_frame)"/>
      <param name="odom_frame" value="$(arg odom_frame)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
      <param name="slam_config" value="$(arg slam_config)"/>
      <remap from="scan" to="$(arg scan_topic)"/>
      <remap from="wifi" to="$(arg wifi_topic)"/>
    </node>
  </group>

  <node if="$(arg wifi_scanner)" pkg="wifi_map_merge" type="wifi_scanner" name="wifi_scanner" output="screen">
    <param name="interface" value="$(arg wifi_interface)"/>
    <param name="frame_id" value="$(arg base_frame)"/>
    <remap from="wifi" to="$(arg wifi_topic)"/>
  </node>
</launch>
