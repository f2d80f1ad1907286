<launch>
  <!-- The whole team from the simulated bags (docs/sim.md: `wmm simulate ... -out SIM`):
       each laser robot's bag into a grid mapper of its own (SLAM + WiFi map), the camera
       robot's bag into the appearance mapper (vertices over LCM), the merger, and rviz unless headless.
       scripts/demo.sh runs the headless demo end to end (docs/merger.md). -->

  <!-- Folder written by `wmm simulate` (bags/grid_robot*.bag, bags/camera_robot.bag). -->
  <arg name="sim_dir"/>
  <!-- Laser robots in the bags, 1..4 (bags/grid_robot.bag, grid_robot_b.bag, ...): 1 for the
       office or the hall, 2 for two_wing, N for a team simulated with the grid-robots option N.
       Grid map a is the merged frame's root; the others are aligned to it through WiFi. -->
  <arg name="grid_robots" default="1"/>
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

  <!-- The bags to play and the merger's list of grid robots: the first grid_robots laser
       robots, named as `wmm simulate` names them (grid map a first). -->
  <arg name="bags" value="$(eval ' '.join(map((sim_dir + '/bags/{}.bag').format, ['grid_robot', 'grid_robot_b', 'grid_robot_c', 'grid_robot_d'][:grid_robots] + ['camera_robot'])))"/>
  <arg name="merger_grid_robots" value="$(eval str(['grid_robot=a', 'grid_robot_b=b', 'grid_robot_c=c', 'grid_robot_d=d'][:grid_robots]))"/>

  <node pkg="rosbag" type="play" name="bags" required="false" output="log"
        args="--clock --quiet -r $(arg rate) $(arg bags)"/>

  <!-- One grid mapper per laser robot, each in its namespace with its own map frame. -->
  <include file="$(find wifi_map_merge)/launch_xml/demo_grid_robot.launch">
    <arg name="robot" value="grid_robot"/>
    <arg name="map_name" value="a"/>
  </include>
  <include if="$(eval grid_robots >= 2)" file="$(find wifi_map_merge)/launch_xml/demo_grid_robot.launch">
    <arg name="robot" value="grid_robot_b"/>
    <arg name="map_name" value="b"/>
  </include>
  <include if="$(eval grid_robots >= 3)" file="$(find wifi_map_merge)/launch_xml/demo_grid_robot.launch">
    <arg name="robot" value="grid_robot_c"/>
    <arg name="map_name" value="c"/>
  </include>
  <include if="$(eval grid_robots >= 4)" file="$(find wifi_map_merge)/launch_xml/demo_grid_robot.launch">
    <arg name="robot" value="grid_robot_d"/>
    <arg name="map_name" value="d"/>
  </include>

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
    <arg name="grid_robots" value="$(arg merger_grid_robots)"/>
    <arg name="root_map" value="a"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="lcm_channel_prefix" value="$(arg lcm_channel_prefix)"/>
    <arg name="journal" value="$(arg journal)"/>
    <arg name="save_directory" value="$(arg save_directory)"/>
    <arg name="use_sim_time" value="true"/>
    <arg name="rviz" value="$(eval not headless)"/>
  </include>
</launch>
