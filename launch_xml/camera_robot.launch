<launch>
  <!-- The camera robot's front end: appearance-graph builder (SIFT + vocabulary candidates +
       geometric check) with its WiFi log, optionally publishing every vertex over LCM.
       Subscribes: image (sensor_msgs/Image, or CompressedImage on image/compressed), wifi (wifi_map_merge/WifiScan), tf odom->base_link.
       Publishes: ~status (diagnostic_msgs/DiagnosticStatus), ~graph_markers (MarkerArray).
       Service: ~save (wifi_map_merge/SaveMap). See docs/appearance.md and docs/lcm.md. -->

  <!-- Name of the appearance map (dataset folder appearance_<map_name>), [a-z0-9_]+. -->
  <arg name="map_name" default="cam"/>
  <!-- Folder for ~save's default and the save on shutdown; empty = appearance_<map_name> in the working directory. -->
  <arg name="output_directory" default=""/>
  <!-- Topics the front end reads. -->
  <arg name="image_topic" default="camera/image_raw"/>
  <!-- raw: sensor_msgs/Image on image_topic; compressed: sensor_msgs/CompressedImage (JPEG,
       PNG) on image_topic/compressed, as image_transport's compressed subscriber reads it. -->
  <arg name="image_transport" default="raw"/>
  <arg name="wifi_topic" default="wifi"/>
  <!-- Odometry frames for keyframe selection; empty odom_frame = keyframes by interval only. -->
  <arg name="odom_frame" default="odom"/>
  <arg name="base_frame" default="base_link"/>
  <!-- Keyframe when the robot moved this far (m) or turned this much (rad), or after interval (s). -->
  <arg name="keyframe_distance" default="0.5"/>
  <arg name="keyframe_angle" default="0.35"/>
  <arg name="keyframe_interval" default="5.0"/>
  <!-- Shared SIFT features for an edge. -->
  <arg name="similarity_threshold" default="20"/>
  <!-- LCM between camera robots and the merger: the same default on both sides (docs/lcm.md),
       multicast with ttl=1, which reaches the other hosts of this subnet. WMM_LCM_URL set in
       the environment replaces the default on every host at once; "" turns LCM off;
       udpm://239.255.76.67:7667?ttl=0 stays on this host. -->
  <arg name="lcm_url" default="$(optenv WMM_LCM_URL udpm://239.255.76.67:7667?ttl=1)"/>
  <arg name="lcm_robot_id" default="$(arg map_name)"/>
  <arg name="lcm_channel_prefix" default=""/>
  <!-- Team key file (mode 600) for HMAC-SHA256 on every LCM message; empty = none. -->
  <arg name="lcm_key_file" default=""/>
  <!-- true: replaying a bag that publishes /clock. -->
  <arg name="use_sim_time" default="false"/>
  <!-- true: load as wifi_map_merge/AppearanceMapperNodelet into a manager instead of a node. -->
  <arg name="nodelet" default="false"/>
  <!-- Manager to load into when nodelet is true; empty starts a standalone one. -->
  <arg name="nodelet_manager" default=""/>

  <!-- The global clock parameter, even when this file is included in a namespace (a relative
       name would become /<ns>/use_sim_time, which ROS ignores). A launch file that includes
       this one passes its own use_sim_time so that both agree. -->
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <group unless="$(arg nodelet)">
    <node pkg="wifi_map_merge" type="appearance_mapper" name="appearance_mapper" output="screen">
      <param name="map_name" value="$(arg map_name)"/>
      <param name="output_directory" value="$(arg output_directory)"/>
      <param name="image_topic" value="$(arg image_topic)"/>
      <param name="image_transport" value="$(arg image_transport)"/>
      <param name="wifi_topic" value="$(arg wifi_topic)"/>
      <param name="odom_frame" value="$(arg odom_frame)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
      <param name="keyframe_distance" value="$(arg keyframe_distance)"/>
      <param name="keyframe_angle" value="$(arg keyframe_angle)"/>
      <param name="keyframe_interval" value="$(arg keyframe_interval)"/>
      <param name="similarity_threshold" value="$(arg similarity_threshold)"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <param name="lcm_robot_id" value="$(arg lcm_robot_id)"/>
      <param name="lcm_channel_prefix" value="$(arg lcm_channel_prefix)"/>
      <param name="lcm_key_file" value="$(arg lcm_key_file)"/>
    </node>
  </group>

  <group if="$(arg nodelet)">
    <!-- $(eval) must be a whole attribute, so the manager's name is an arg of its own. -->
    <arg name="manager" value="$(eval nodelet_manager if nodelet_manager else 'camera_robot_manager')"/>
    <node if="$(eval nodelet_manager == '')" pkg="nodelet" type="nodelet" name="camera_robot_manager"
          args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="appearance_mapper" output="screen"
          args="load wifi_map_merge/AppearanceMapperNodelet $(arg manager)">
      <param name="map_name" value="$(arg map_name)"/>
      <param name="output_directory" value="$(arg output_directory)"/>
      <param name="image_topic" value="$(arg image_topic)"/>
      <param name="image_transport" value="$(arg image_transport)"/>
      <param name="wifi_topic" value="$(arg wifi_topic)"/>
      <param name="odom_frame" value="$(arg odom_frame)"/>
      <param name="base_frame" value="$(arg base_frame)"/>
      <param name="keyframe_distance" value="$(arg keyframe_distance)"/>
      <param name="keyframe_angle" value="$(arg keyframe_angle)"/>
      <param name="keyframe_interval" value="$(arg keyframe_interval)"/>
      <param name="similarity_threshold" value="$(arg similarity_threshold)"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <param name="lcm_robot_id" value="$(arg lcm_robot_id)"/>
      <param name="lcm_channel_prefix" value="$(arg lcm_channel_prefix)"/>
      <param name="lcm_key_file" value="$(arg lcm_key_file)"/>
    </node>
  </group>
</launch>
