# ROS parameters of the wifi_logger node / WifiLoggerNodelet (private namespace): the WiFi log
# of a robot running any SLAM (gmapping, cartographer, slam_toolbox, amcl, grid_mapper, ...).
# See docs/wifi_logger.md.

# Name of the grid map: the dataset folder is grid_<map_name>; [a-z0-9_]+.
map_name: a
# The SLAM's frames (REP-105): each WiFi scan is placed at map_frame -> odom_frame ->
# base_frame at its own stamp, as the running SLAM publishes them on tf.
map_frame: map
odom_frame: odom
base_frame: base_link
# Seconds of tf history kept: while a scan's stamp is held, its pose is read again at every
# publish and save. Older scans keep what was last read (and still follow jumps).
tf_cache_time: 3600.0
# A change of map -> odom between two consecutive scans that moves the robot by more than
# jump_distance (m) or turns it by more than jump_angle (rad) is a correction of the whole map:
# every earlier scan is moved by it. Smaller changes are the SLAM following the odometry's drift.
jump_distance: 0.1
jump_angle: 0.05
# At save, a scan at most this many seconds after the newest odom -> base takes it (as
# grid_mapper takes its last SLAM pose); later ones are left out of wifi.csv.
max_extrapolation: 0.25
# Modified binary split of the scan positions (Erinc et al., Sec. III): d_max (m) and s_min.
cluster_max_diameter: 1.0
cluster_min_size: 3
# Rate (Hz) of the wifi_map check: published (latched) when a scan was added or moved.
wifi_map_publish_rate: 1.0
# s at most between two whole wifi_map; the scans added between go on wifi_map_updates
# (WifiMapUpdate). 0: every change whole.
wifi_map_full_period: 30.0
# Seconds between two log lines about the same kind of bad input.
log_throttle_period: 5.0
# Where save_map saves by default and where the node saves on shutdown. Empty:
# $ROS_HOME/wifi_map_merge/grid_<map_name>.
output_directory: ""
# Save wifi.csv to output_directory on shutdown (Ctrl-C, nodelet unload).
save_on_shutdown: true
