<launch>
  <!-- The whole team from the simulated bags (docs/sim.md: `wmm simulate ... -out SIM`):
       the grid robot's bag into the grid mapper (SLAM + WiFi map), the camera robot's bag into
       the appearance mapper (vertices over LCM), the merger, and rviz unless headless.
       scripts/demo.sh runs the headless demo end to end (docs/merger.md). -->

  <!-- Folder written by `wmm simulate` (bags/grid_robot.bag, bags/camera_robot.bag). -->
  <arg name="sim_dir"/>
  <!-- Playback speed of the bags. -->
  <arg name="rate" default="1.0"/>
  <!-- true: no rviz. -->
  <arg name="headless" default="false"/>
  <!-- LCM between the camera robot and the merger: the demo runs on one host, so ttl=0 (the
       robots' launch files default to ttl=1, docs/lcm.md); a prefix of its own keeps other teams out. -->
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="lcm_channel_prefix" default="DEMO_"/>
  <!-- The merger's journal (a fresh file for a fresh demo) and default save folder. -->
  <arg name="journal" default=""/>
  <arg name="save_directory" default=""/>
  <!-- The camera robot's save folder (its appearance_cam/, for `wmm simulate relabel`). -->
  <arg name="camera_output" default=""/>

  <!-- Global even when this file is included in a namespace. -->
  <param name="/use_sim_time" value="true"/>

  <node pkg="rosbag" type="play" name="bags" required="false" output="log"
        args="--clock --quiet -r $(arg rate) $(arg sim_dir)/bags/grid_robot.bag $(arg sim_dir)/bags/camera_robot.bag"/>

  <group ns="grid_robot">
    <include file="$(find wifi_map_merge)/launch_xml/grid_robot.launch">
      <arg name="map_name" value="a"/>
      <arg name="map_frame" value="grid_robot/map"/>
      <arg name="odom_frame" value="grid_robot/odom"/>
      <arg name="base_frame" value="grid_robot/base_link"/>
      <arg name="use_sim_time" value="true"/>
    </include>
  </group>

  <group ns="camera_robot">
    <include file="$(find wifi_map_merge)/launch_xml/camera_robot.launch">
      <arg name="map_name" value="cam"/>
      <arg name="output_directory" value="$(arg camera_output)"/>
      <arg name="odom_frame" value="camera_robot/odom"/>
      <arg name="base_frame" value="camera_robot/base_link"/>
      <arg name="lcm_url" value="$(arg lcm_url)"/>
      <arg name="lcm_channel_prefix" value="$(arg lcm_channel_prefix)"/>
      <arg name="use_sim_time" value="true"/>
    </include>
  </group>

  <include file="$(find wifi_map_merge)/launch_xml/merger.launch">
    <arg name="grid_robots" value="['grid_robot=a']"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="lcm_channel_prefix" value="$(arg lcm_channel_prefix)"/>
    <arg name="journal" value="$(arg journal)"/>
    <arg name="save_directory" value="$(arg save_directory)"/>
    <arg name="use_sim_time" value="true"/>
    <arg name="rviz" value="$(eval not headless)"/>
  </include>
</launch>
