# ROS parameters of merger_node / MergerNodelet (private namespace), docs/merger.md.

# Grid robots: "namespace" (map name = its last component) or "namespace=map_name". The
# merger subscribes <namespace>/map (nav_msgs/OccupancyGrid) and <namespace>/wifi_map.
grid_robots: ["grid_robot=a"]
# Fixed frame of the merged view; merged_frame -> each grid map's frame is published on tf.
merged_frame: merged_map
# Known poses of grid maps in merged_frame, map_name: [x, y, yaw]; maps without one are laid
# out side by side along x (a display layout, not a measurement).
grid_poses: {}

# Camera robots over LCM (docs/lcm.md). merger.launch replaces lcm_url with its argument (default
# udpm://239.255.76.67:7667?ttl=1, shared with camera_robot.launch); this one is for a bare merger_node.
lcm_url: "udpm://239.255.76.67:7667?ttl=0"
lcm_channel_prefix: ""
# Team key file (mode 0600) for HMAC authentication; empty: none.
lcm_key_file: ""
# Who signs resend requests and results; also names the default journal.
robot_id: merger
# Seconds between two results sent to one camera robot on WMM_RESULT.
result_period: 1.0
# Vertices held waiting for an edge's target (integers >= 1, per stream <= per robot <= total);
# past a bound the oldest held vertex is dropped and asked for again (docs/lcm.md). Each takes
# at most ~60 kB (a full thumbnail), ~8 kB for 20 readings and a 5 kB thumbnail.
lcm_max_held_per_stream: 2000
lcm_max_held_per_robot: 4000
lcm_max_held_total: 6000
# Without a team key, streams of at most this many camera robots are accepted.
lcm_max_streams_without_key: 64
# A grid robot's wifi_map with more scans is refused (an error naming it; ~status counts it).
max_wifi_map_scans: 20000

# Every vertex is written here (and synced) before it counts as received; a restart replays it.
# Default: $ROS_HOME/wmm_merger/<robot_id>.journal. Delete the file to start a new mission.
# journal: /path/to/merger.journal
journal_sync: true
# Default folder of save_map (the service's directory field overrides it).
save_directory: ""

# CPU: least seconds between two incremental merges (vertices arriving meanwhile are merged
# together), and seconds of quiet after which a full merge from scratch runs (0: never).
min_merge_interval: 0.0
# Least seconds between two trainings of one grid map (its wifi_map is republished as it grows).
min_train_interval: 2.0
idle_full_merge_delay: 1.0
# Seconds merge_now and save_map wait for the engine.
service_timeout: 60.0
# Seconds between two ~status messages; marker size (m).
diagnostics_period: 1.0
vertex_scale: 0.25

# The engine: the same options and defaults as `wmm merge` (src/tools/engine_options.cpp).
engine:
  mode: improved         # paper | improved
  occ: calibrated        # calibrated | svm | pca | kmeans | nnratio | gaussian
  seed: 0
  refine: true
  card_offset: true
  ignore_new_aps: true   # ignore access points the grid robot never heard but this robot hears where they overlap
  distance_weight: true  # weigh signal distance down where it contradicts the excess score
  deficit: true          # also score strong access points of the nearest scans heard weaker
  dispersion: true       # veto a vertex whose nearest scans in signal space lie scattered over the map
  distance_power: 4.0    # regression: scans weighed by (signal distance)^-power, 0 = paper
  dbm_neighbours: true   # a robot that does not match the grid robot: also the dBm k nearest
  smoothing: true
