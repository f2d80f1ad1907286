<launch>
  <!-- A grid robot's saved folder (grid_<name>/: map.yaml + its image, wifi.csv) served as the
       latched map (nav_msgs/OccupancyGrid) and wifi_map (wifi_map_merge/WifiMap) a live grid
       robot publishes, so that a map saved earlier joins a live merge. Include it in the
       namespace the merger's grid_robots list names. docs/wifi_logger.md. -->

  <!-- The saved folder (required), e.g. /data/last_week/grid_a. -->
  <arg name="directory"/>
  <!-- Map name; empty: the folder's name without "grid_". -->
  <arg name="map_name" default=""/>
  <!-- Frame of the served map and WiFi positions. -->
  <arg name="frame_id" default="map"/>
  <!-- Modified binary split of the scan positions: d_max (m) and s_min. -->
  <arg name="cluster_max_diameter" default="1.0"/>
  <arg name="cluster_min_size" default="3"/>
  <!-- true: the rest of the system replays bags with /clock. -->
  <arg name="use_sim_time" default="false"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="wifi_map_merge" type="wifi_map_server" name="wifi_map_server" output="screen" required="true">
    <param name="directory" value="$(arg directory)"/>
    <param name="map_name" value="$(arg map_name)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
    <param name="cluster_max_diameter" value="$(arg cluster_max_diameter)"/>
    <param name="cluster_min_size" value="$(arg cluster_min_size)"/>
  </node>
</launch>
