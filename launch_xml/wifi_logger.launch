<launch>
  <!-- The WiFi log of a robot that runs its own SLAM (gmapping, cartographer, slam_toolbox,
       amcl, grid_mapper, ...): each WiFi scan placed at map_frame -> odom_frame -> base_frame
       from tf at its own stamp, kept consistent when that SLAM corrects its map.
       Subscribes: wifi (wifi_map_merge/WifiScan), tf. Publishes: wifi_map (wifi_map_merge/WifiMap,
       latched, whole) and wifi_map_updates (wifi_map_merge/WifiMapUpdate, the scans added between
       two whole maps). Service: save_map (wifi_map_merge/SaveMap: wifi.csv).
       Parameters: config/wifi_logger.yaml, docs/wifi_logger.md. -->

  <!-- Name of the grid map (dataset folder grid_<map_name>), [a-z0-9_]+. -->
  <arg name="map_name" default="a"/>
  <!-- Folder for save_map's default and the save on shutdown; empty = $ROS_HOME/wifi_map_merge/grid_<map_name>. -->
  <arg name="output_directory" default=""/>
  <!-- Save wifi.csv to output_directory on shutdown. -->
  <arg name="save_on_shutdown" default="true"/>
  <!-- The running SLAM's REP-105 frames. -->
  <arg name="map_frame" default="map"/>
  <arg name="odom_frame" default="odom"/>
  <arg name="base_frame" default="base_link"/>
  <!-- The WiFi scans' topic. -->
  <arg name="wifi_topic" default="wifi"/>
  <arg name="params" default="$(find wifi_map_merge)/config/wifi_logger.yaml"/>
  <!-- true: replaying a bag that publishes /clock (rosbag play with its clock option). -->
  <arg name="use_sim_time" default="false"/>
  <!-- true: load as wifi_map_merge/WifiLoggerNodelet into a manager instead of a node. -->
  <arg name="nodelet" default="false"/>
  <!-- Manager to load into when nodelet is true; empty starts a standalone one. -->
  <arg name="nodelet_manager" default=""/>
  <!-- true: also run the WiFi card reader (scripts/wifi_scanner) on this machine. -->
  <arg name="wifi_scanner" default="false"/>
  <!-- Wireless interface of the WiFi card reader. -->
  <arg name="wifi_interface" default="wlan0"/>

  <!-- The global clock parameter, even when this file is included in a namespace. -->
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node unless="$(arg nodelet)" pkg="wifi_map_merge" type="wifi_logger" name="wifi_logger" output="screen">
    <rosparam command="load" file="$(arg params)"/>
    <param name="map_name" value="$(arg map_name)"/>
    <param name="output_directory" value="$(arg output_directory)"/>
    <param name="save_on_shutdown" value="$(arg save_on_shutdown)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <remap from="wifi" to="$(arg wifi_topic)"/>
  </node>

  <!-- $(eval) must be a whole attribute: the manager's name is computed here. -->
  <arg name="manager_name" value="$(eval nodelet_manager if nodelet_manager else 'wifi_logger_manager')"/>

  <group if="$(arg nodelet)">
    <node if="$(eval nodelet_manager == '')" pkg="nodelet" type="nodelet" name="wifi_logger_manager"
          args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="wifi_logger" output="screen"
          args="load wifi_map_merge/WifiLoggerNodelet $(arg manager_name)">
      <rosparam command="load" file="$(arg params)"/>
      <param name="map_name" value="$(arg map_name)"/>
      <param name="output_directory" value="$(arg output_directory)"/>
      <param name="save_on_shutdown" value="$(arg save_on_shutdown)"/>
    <param name="save_on_shutdown" value="$(arg save_on_shutdown)"/>
      <param name="map_frame" value="$(arg map_frame)"/>
      <param name="odom_frame" value="$(arg odom_frame)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
      <remap from="wifi" to="$(arg wifi_topic)"/>
    </node>
  </group>

  <node if="$(arg wifi_scanner)" pkg="wifi_map_merge" type="wifi_scanner" name="wifi_scanner" output="screen">
    <param name="interface" value="$(arg wifi_interface)"/>
    <param name="frame_id" value="$(arg base_frame)"/>
    <remap from="wifi" to="$(arg wifi_topic)"/>
  </node>
</launch>
