<launch>
  <!-- The merger (docs/merger.md): grid robots over ROS (<ns>/map, <ns>/wifi_map), camera
       robots over LCM (WMM_VERTEX, results on WMM_RESULT). Publishes in ~ (the node's
       namespace, /merger by default): map (the aligned grid maps composed in merged_frame),
       <map_name>/map, markers, vertex_poses, overlap, status, tf merged_frame -> each aligned
       grid map's frame only. Services ~merge_now, ~save_map.
       Parameters: config/merger.yaml. -->

  <!-- Grid robots, a YAML list of "namespace" or "namespace=map_name". -->
  <arg name="grid_robots" default="['grid_robot=a']"/>
  <!-- The root of the merged frame (a map name; empty: config/merger.yaml's root_map, else the
       first grid map received). -->
  <arg name="root_map" default=""/>
  <!-- Grid robots are also discovered by topic (<ns>/wifi_map with <ns> under this prefix;
       empty: any namespace), as m-explore's map_merge does; discovery_period 0 turns it off. -->
  <arg name="robot_namespace" default=""/>
  <arg name="discovery_period" default="5.0"/>
  <!-- LCM between camera robots and the merger: the same default on both sides (docs/lcm.md),
       multicast with ttl=1, which reaches the other hosts of this subnet. WMM_LCM_URL set in
       the environment replaces the default on every host at once; "" turns LCM off;
       udpm://239.255.76.67:7667?ttl=0 stays on this host. -->
  <arg name="lcm_url" default="$(optenv WMM_LCM_URL udpm://239.255.76.67:7667?ttl=1)"/>
  <!-- A channel prefix separates teams on one network. -->
  <arg name="lcm_channel_prefix" default=""/>
  <!-- Team key file (mode 600) for HMAC-SHA256 on every LCM message; empty = none. -->
  <arg name="lcm_key_file" default=""/>
  <!-- The vertex journal (replayed on start: delete it to begin a new mission); empty = $ROS_HOME/wmm_merger/merger.journal. -->
  <arg name="journal" default=""/>
  <!-- Default folder of ~save_map. -->
  <arg name="save_directory" default=""/>
  <!-- Fixed frame of the merged view. -->
  <arg name="merged_frame" default="merged_map"/>
  <!-- ROS parameter file (engine options, rates). -->
  <arg name="params" default="$(find wifi_map_merge)/config/merger.yaml"/>
  <!-- true: replaying bags that publish /clock. -->
  <arg name="use_sim_time" default="false"/>
  <!-- true: load wifi_map_merge/MergerNodelet into a manager instead of running merger_node. -->
  <arg name="nodelet" default="false"/>
  <!-- Manager to load into when nodelet is true; empty starts a standalone one. -->
  <arg name="nodelet_manager" default=""/>
  <!-- true: also start rviz with rviz/merger.rviz. -->
  <arg name="rviz" default="false"/>

  <!-- The global clock parameter, even when this file is included in a namespace (a relative
       name would become /<ns>/use_sim_time, which ROS ignores). A launch file that includes
       this one passes its own use_sim_time so that both agree. -->
  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <group unless="$(arg nodelet)">
    <node pkg="wifi_map_merge" type="merger_node" name="merger" output="screen">
      <rosparam command="load" file="$(arg params)"/>
      <rosparam param="grid_robots" subst_value="true">$(arg grid_robots)</rosparam>
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <param name="lcm_channel_prefix" value="$(arg lcm_channel_prefix)"/>
      <param name="lcm_key_file" value="$(arg lcm_key_file)"/>
      <param if="$(eval journal != '')" name="journal" value="$(arg journal)"/>
      <param if="$(eval root_map != '')" name="root_map" value="$(arg root_map)"/>
      <param name="save_directory" value="$(arg save_directory)"/>
      <param name="merged_frame" value="$(arg merged_frame)"/>
      <param name="robot_namespace" value="$(arg robot_namespace)"/>
      <param name="discovery_period" value="$(arg discovery_period)"/>
    </node>
  </group>

  <!-- $(eval) must be a whole attribute: the manager's name is computed here. -->
  <arg name="manager_name" value="$(eval nodelet_manager if nodelet_manager else 'merger_manager')"/>

  <group if="$(arg nodelet)">
    <node if="$(eval nodelet_manager == '')" pkg="nodelet" type="nodelet" name="merger_manager"
          args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="merger" output="screen"
          args="load wifi_map_merge/MergerNodelet $(arg manager_name)">
      <rosparam command="load" file="$(arg params)"/>
      <rosparam param="grid_robots" subst_value="true">$(arg grid_robots)</rosparam>
      <param name="lcm_url" value="$(arg lcm_url)"/>
      <param name="lcm_channel_prefix" value="$(arg lcm_channel_prefix)"/>
      <param name="lcm_key_file" value="$(arg lcm_key_file)"/>
      <param if="$(eval journal != '')" name="journal" value="$(arg journal)"/>
      <param if="$(eval root_map != '')" name="root_map" value="$(arg root_map)"/>
      <param name="save_directory" value="$(arg save_directory)"/>
      <param name="merged_frame" value="$(arg merged_frame)"/>
      <param name="robot_namespace" value="$(arg robot_namespace)"/>
      <param name="discovery_period" value="$(arg discovery_period)"/>
    </node>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="merger_rviz"
        args="-d $(find wifi_map_merge)/rviz/merger.rviz"/>
</launch>
