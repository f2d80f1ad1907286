<class_libraries>
  <library path="lib/libwmm_grid_mapper_nodelet">
    <class name="wifi_map_merge/GridMapperNodelet"
           type="wifi_map_merge::grid_mapper::GridMapperNodelet" base_class_type="nodelet::Nodelet">
      <description>
        Occupancy-grid SLAM (MRPT ICP) of a laser robot with its WiFi log: subscribes scan, wifi
        and tf; publishes map, wifi_map and map -> odom; serves save_map.
      </description>
    </class>
  </library>
  <library path="lib/libwmm_wifi_logger_nodelet">
    <class name="wifi_map_merge/WifiLoggerNodelet"
           type="wifi_map_merge::wifi_logger::WifiLoggerNodelet" base_class_type="nodelet::Nodelet">
      <description>
        WiFi log of a robot running any SLAM: subscribes wifi and tf (map -> odom -> base_link of
        whatever SLAM runs); publishes wifi_map (latched); serves save_map (wifi.csv).
      </description>
    </class>
  </library>
  <library path="lib/libwmm_appearance_nodelet">
    <class name="wifi_map_merge/AppearanceMapperNodelet"
           type="wifi_map_merge::appearance::AppearanceMapperNodelet" base_class_type="nodelet::Nodelet">
      <description>
        Appearance-graph builder of a camera robot (SIFT, vocabulary candidates, geometric check)
        with its WiFi log: subscribes image and wifi_scan; publishes ~status and ~graph_markers;
        serves ~save; optionally publishes every vertex over LCM (~lcm_url).
      </description>
    </class>
  </library>
  <library path="lib/libwmm_merger_nodelet">
    <class name="wifi_map_merge/MergerNodelet"
           type="wifi_map_merge::merger::MergerNodelet" base_class_type="nodelet::Nodelet">
      <description>
        Live WiFi map merging: grid robots' map and wifi_map over ROS, camera robots' vertices
        over LCM (journaled); publishes grid maps, markers, vertex poses, tf, overlap
        diagnostics; serves merge_now and save_map; sends results on WMM_RESULT.
      </description>
    </class>
  </library>
</class_libraries>
