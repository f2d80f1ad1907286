<launch>
  <!-- One laser robot of demo.launch: grid_robot.launch (SLAM + WiFi map) in namespace `robot`,
       reading the robot's bag topics as `wmm simulate` writes them (docs/sim.md): scan, wifi
       and tf <robot>/odom -> <robot>/base_link; its map frame is <robot>/map. -->

  <!-- The robot's namespace and frame prefix: grid_robot, grid_robot_b, ... -->
  <arg name="robot"/>
  <!-- Its grid map's name (a, b, ...). -->
  <arg name="map_name"/>

  <group ns="$(arg robot)">
    <include file="$(find wifi_map_merge)/launch_xml/grid_robot.launch">
      <arg name="map_name" value="$(arg map_name)"/>
      <arg name="map_frame" value="$(arg robot)/map"/>
      <arg name="odom_frame" value="$(arg robot)/odom"/>
      <arg name="base_frame" value="$(arg robot)/base_link"/>
      <arg name="use_sim_time" value="true"/>
    </include>
  </group>
</launch>
