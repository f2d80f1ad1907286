# ROS parameters of the grid_mapper node / GridMapperNodelet (private namespace). The SLAM
# itself is configured by the MRPT file config/grid_mapper.ini (~slam_config).

# Name of the grid map: the dataset folder is grid_<map_name>; [a-z0-9_]+.
map_name: a
# REP-105 frames: the SLAM map, the odometry frame and the robot base. grid_mapper publishes
# map_frame -> odom_frame and reads odom_frame -> base_frame (and base_frame -> laser) from tf.
map_frame: map
odom_frame: odom
base_frame: base_link
# Where save_map saves by default, where the node saves on shutdown, and where the journal
# (every WiFi scan and SLAM pose as it comes) is written. Empty: $ROS_HOME/wifi_map_merge/grid_<map_name>.
output_directory: ""
# Journal every WiFi scan and SLAM pose (crash-proof; `wmm slam --journal DIR` rebuilds wifi.csv).
journal: true
# Save map.yaml, map.pgm and wifi.csv to output_directory on shutdown (Ctrl-C, nodelet unload).
save_on_shutdown: true
# Seconds of message time a laser scan may wait for its odom tf before it is dropped.
tf_timeout: 1.0
# Seconds between two log lines about the same kind of bad input (the rest are counted).
log_throttle_period: 5.0
# A WiFi scan is placed by interpolating the two SLAM poses around its stamp, if they are at
# most this many seconds apart; at the ends of the trajectory it takes the first/last pose
# when within max_extrapolation seconds.
max_interpolation_gap: 1.0
max_extrapolation: 0.25
# Modified binary split of the scan positions (Erinc et al., Sec. III): d_max (m) and s_min.
cluster_max_diameter: 1.0
cluster_min_size: 3
# Rates (Hz): the occupancy grid `map` (latched), the WiFi map `wifi_map` (latched, only
# when it changed) and map -> odom on tf.
map_publish_rate: 0.5
wifi_map_publish_rate: 1.0
# s at most between two whole wifi_map; the scans added between go on wifi_map_updates
# (WifiMapUpdate). 0: every change whole.
wifi_map_full_period: 30.0
tf_publish_rate: 20.0
# Seconds map -> odom is future-dated so that lookups at "now" succeed (as gmapping does).
transform_tolerance: 0.1
