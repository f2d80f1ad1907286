# ROS parameters of merger_node / MergerNodelet (private namespace), docs/merger.md.

# Grid robots: "namespace" (map name = its last component) or "namespace=map_name". The
# merger subscribes <namespace>/map (nav_msgs/OccupancyGrid) and <namespace>/wifi_map.
grid_robots: ["grid_robot=a"]
# Fixed frame of the merged view; merged_frame -> each aligned grid map's frame is on tf.
merged_frame: merged_map
# Known poses of grid maps in merged_frame, map_name: [x, y, yaw] (a robot's m-explore
# <ns>/map_merge/init_pose_{x,y,yaw} parameters also give one). Maps without one are aligned
# through WiFi against the root, or not at all: an unaligned map is not on tf (docs/merger.md).
grid_poses: {}
# The map the estimates are in the frame of; empty: the first map given a pose, else the first
# grid map received.
root_map: ""
# Estimate the poses not given from the grid robots' WiFi maps (on a thread of its own).
align_grid_maps: true
# ~map, the aligned grid maps composed in merged_frame: at most every this many seconds (ROS
# time), when something changed; metres per cell (0: the finest grid's).
map_publish_period: 2.0
merged_map_resolution: 0.0
# Discovery of grid robots, as m-explore's map_merge: every discovery_period s (0: off), each
# <ns>/<wifi_map_topic> of type wifi_map_merge/WifiMap with <ns> under robot_namespace (empty:
# any) is a grid robot, its map on <ns>/<map_topic>.
discovery_period: 5.0
robot_namespace: ""
wifi_map_topic: wifi_map
# The scans added between two whole wifi_map (wifi_map_merge/WifiMapUpdate), on <ns>/<this>.
wifi_map_updates_topic: wifi_map_updates
map_topic: map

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
# Default: $ROS_HOME/wmm_merger/<robot_id>.journal. A new mission: start_fresh, ~reset, or delete it.
# journal: /path/to/merger.journal
journal_sync: true
# true: empty the journal at start instead of replaying the last run.
start_fresh: false
# Seconds after start without any camera robot heard before a warning (repeated); 0: off.
camera_silence_warning: 30.0
# Default folder of save_map (the service's directory field overrides it).
save_directory: ""

# CPU: least seconds between two incremental merges (vertices arriving meanwhile are merged
# together), and seconds of quiet after which a full merge from scratch runs (0: never).
min_merge_interval: 0.0
# Least seconds between two trainings of one grid map (its wifi_map is republished as it grows).
min_train_interval: 2.0
# Grid maps trained at once, each on its own thread (a big one holds up neither the others nor
# the merges).
training_threads: 2
idle_full_merge_delay: 1.0
# Seconds merge_now and save_map wait for the engine.
service_timeout: 60.0
# Seconds between two ~status messages; marker size (m); least seconds between two ~markers
# (drawing every vertex is the dearest publication; wall time).
diagnostics_period: 1.0
vertex_scale: 0.25
marker_publish_period: 0.5

# The engine: the options of `wmm merge --<name>`, with the same defaults and checks, declared
# once (core/engine_option_schema.h; the table in docs/merger.md, `wmm options`). An option not
# listed keeps its default; a name that is no option stops the node.
engine:
  mode: improved         # paper | improved
  occ: calibrated        # calibrated | svm | pca | kmeans | nnratio | gaussian
  seed: 0
  refine: true
  card_offset: true
  ignore_new_aps: true   # ignore access points the grid robot never heard but this robot hears where they overlap
  distance_weight: false # weigh signal distance down where it contradicts the excess score (off, as in wmm merge)
  deficit: true          # also score strong access points of the nearest scans heard weaker
  dispersion: true       # veto a vertex whose nearest scans in signal space lie scattered over the map
  distance_power: 4.0    # regression: scans weighed by (signal distance)^-power, 0 = paper
  dbm_neighbours: true   # a robot that does not match the grid robot: also the dBm k nearest
  smoothing: true

# The WiFi alignment of grid maps: the options of `wmm align --align-<name>`, with the same
# defaults and checks, declared once (core/alignment_option_schema.h; the table in
# docs/merger.md, `wmm options --alignment`). An option not listed keeps its default; a name
# that is no option stops the node. For example:
# alignment:
#   min_confidence: 0.7  # below: no common ground, never published
#   min_inliers: 12      # fewer consistent scan matches: no common ground
