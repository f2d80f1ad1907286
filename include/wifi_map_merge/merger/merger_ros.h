// The merger's ROS glue (docs/merger.md): grid robots' `map` and `wifi_map` over ROS, camera
// robots' vertices over LCM (journaled before they count), the live engine, and everything
// published in the merger's private namespace. The node and the nodelet only construct it.
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <visualization_msgs/MarkerArray.h>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "wifi_map_merge/SaveMap.h"
#include "wifi_map_merge/WifiMap.h"
#include "wifi_map_merge/WifiMapUpdate.h"
#include "wifi_map_merge/lcm/options.h"
#include "wifi_map_merge/merger/camera_streams.h"
#include "wifi_map_merge/merger/fleet_alignment.h"
#include "wifi_map_merge/merger/grid_pose_estimator.h"
#include "wifi_map_merge/merger/live_merger.h"
#include "wifi_map_merge/merger/map_output.h"
#include "wifi_map_merge/merger/merger_diagnostics.h"
#include "wifi_map_merge/merger/merger_reconfigure.h"
#include "wifi_map_merge/merger/streamed_wifi_map.h"
#include "wifi_map_merge/merger/update_chain.h"
#include "wifi_map_merge/ros_occupancy_grid.h"

namespace wifi_map_merge::lcm_link
{
class Transport;
class LcmTransport;
class LcmLoop;
class VertexReceiver;
struct ReceivedVertex;
struct StreamKey;
}  // namespace wifi_map_merge::lcm_link

namespace wifi_map_merge::merger
{
/// One grid robot: its namespace (topics `<ns>/map`, `<ns>/wifi_map`) and its map's name.
struct GridRobot
{
  std::string ns;
  std::string name;
};

/// Every parameter of the merger, read and checked in one place (docs/merger.md).
struct MergerOptions
{
  std::vector<GridRobot> grid_robots;
  std::string merged_frame = "merged_map";
  std::map<std::string, Pose2> grid_poses;  ///< known poses of grid maps in merged_frame
  /// The map the WiFi alignment estimates the others against; empty: the first of grid_poses,
  /// else the first grid map received.
  std::string root_map;
  bool align_grid_maps = true;  ///< estimate unknown poses from the WiFi maps
  /// The WiFi alignment's options: ~alignment/<name> (core/alignment_option_schema.h).
  GridAlignmentOptions alignment;
  double map_publish_period = 2.0;   ///< seconds, at least, between two ~map
  double merged_map_resolution = 0;  ///< metres per cell of ~map; 0: the finest grid's
  /// Discovery (m-explore's map_merge): every `discovery_period` s (0: off), each topic
  /// `<ns>/<wifi_map_topic>` of type WifiMap whose ns starts with `robot_namespace` is a grid
  /// robot, its map on `<ns>/<map_topic>`.
  double discovery_period = 5.0;
  std::string robot_namespace;
  std::string wifi_map_topic = "wifi_map";
  /// `<ns>/<wifi_map_updates_topic>`: the scans appended since the whole wifi_map.
  std::string wifi_map_updates_topic = "wifi_map_updates";
  std::string map_topic = "map";
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  std::string lcm_channel_prefix;
  std::string lcm_key_file;
  std::string robot_id = "merger";
  std::string journal_path;
  bool journal_sync = true;
  bool start_fresh = false;  ///< empty the journal at start instead of replaying it
  /// Seconds after start without any camera robot heard before a (throttled) warning; 0: off.
  double camera_silence_warning = 30.0;
  std::string save_directory;
  double result_period = 1.0;  ///< seconds between two results sent to one camera robot
  double diagnostics_period = 1.0;
  double service_timeout = 60.0;  ///< seconds merge_now and save_map wait for the engine
  double vertex_scale = 0.25;     ///< marker size, metres
  /// Seconds, at least, between two ~markers (wall time): drawing every vertex is the dearest
  /// publication, and rviz needs no more than a few a second.
  double marker_publish_period = 0.5;
  /// Bounds of the LCM receiver: lcm_max_held_per_stream, lcm_max_held_per_robot,
  /// lcm_max_held_total, lcm_max_streams_without_key (the rest keep Limits' defaults).
  lcm_link::Limits lcm_limits;
  std::size_t max_wifi_map_scans = 20000;  ///< a larger WifiMap is refused
  LiveMergerOptions live;

  /// Throws std::invalid_argument naming the parameter to fix.
  static MergerOptions load(const ros::NodeHandle& pnh);
};

/// Conversions (free functions, tested alone). Bad entries are dropped and described in
/// `problems` (naming the map, the scan and the reason); good ones are kept.
/// The scans of an update from its `skip`-th on (numbered as the publisher's map numbers them).
std::vector<GridScan> toGridScans(const WifiMapUpdate& message, std::size_t skip,
                                  const std::string& name, std::vector<std::string>& problems);
/// Empty when `message` was not refused (at most its max_scans scans); else why, naming the
/// grid robot (its namespace and map name) and the size. (Its scans are converted as it is
/// read: readStreamedWifiMap.)
std::string checkWifiMapSize(const StreamedWifiMap& message, const GridRobot& robot);
/// The same for an update: the map it grows would have first_scan + its scans.
std::string checkWifiMapSize(const WifiMapUpdate& message, const GridRobot& robot,
                             std::size_t max_scans);
/// The namespaces of the grid robots among `topics` (name, datatype): WifiMap topics named
/// `<ns>/<wifi_map_topic>` whose ns starts with `prefix` (both with a leading '/'), sorted.
std::vector<std::string> matchGridRobotTopics(
    const std::vector<std::pair<std::string, std::string>>& topics, const std::string& prefix,
    const std::string& wifi_map_topic);
/// The map name of a grid robot's namespace: its last component, lower-case, other characters
/// as '_' ("/robots/Scout-2/" -> "scout_2").
std::string mapNameOf(const std::string& ns);
/// m-explore's `<ns>/map_merge/init_pose_{x,y,yaw}` (all three, or none); throws
/// std::invalid_argument naming the parameter that is partly given, not a number or infinite.
std::optional<Pose2> loadInitPose(const ros::NodeHandle& nh, const std::string& ns);
/// The markers of a snapshot in `frame` (docs/merger.md), through the `poses` of the aligned
/// grid maps; a grid map without a pose has its vertices in its own frame and no edges drawn.
/// Each aligned grid map's name is a TEXT_VIEW_FACING marker (ns "names") at its grid's centre;
/// the vertices outside every map go in rows below the aligned grids' lowest corner.
/// Markers of `live` (ns, id) that are gone are sent with action DELETE, and `live` becomes
/// the markers sent now.
visualization_msgs::MarkerArray toMarkers(const MergeSnapshot& snapshot,
                                          const std::vector<GridImage>& grids,
                                          const std::map<std::string, Pose2>& poses,
                                          const std::string& frame, double scale,
                                          const ros::Time& stamp,
                                          std::set<std::pair<std::string, int>>& live);

class MergerRos
{
 public:
  /// LCM from the parameters (lcm_url), pumped on its own thread.
  MergerRos(ros::NodeHandle nh, ros::NodeHandle pnh);
  /// A transport the caller pumps (tests); the receiver subscribes to it.
  MergerRos(ros::NodeHandle nh, ros::NodeHandle pnh, lcm_link::Transport& transport);
  ~MergerRos();

  /// What the node does on the save_map service; throws std::runtime_error.
  std::string save(const std::string& directory);

 private:
  void start(lcm_link::Transport& transport);
  void subscribeGridRobots();
  /// Republisher and subscriptions of one grid robot (listed or discovered).
  void addGridRobot(const GridRobot& robot);
  /// Grid robots found by topic (docs/merger.md, "Discovery"), added once each.
  void discover();
  void onDiscoveryTimer(const ros::TimerEvent& event);
  void startReceiver(lcm_link::Transport& transport);
  void onGridMap(const GridRobot& robot, const nav_msgs::OccupancyGrid::ConstPtr& message);
  void onWifiMap(const GridRobot& robot, const StreamedWifiMap::Ptr& message);
  void onWifiMapUpdate(const GridRobot& robot, const WifiMapUpdate::ConstPtr& message);
  /// Hands the updates that follow the held map to the engine (updates_mutex_ held).
  void applyUpdates(const GridRobot& robot,
                    const std::vector<UpdateChain<WifiMapUpdate::ConstPtr>::Ready>& ready,
                    const std::string& root);
  /// The map the WiFi alignment estimates against, with `name` among the maps.
  std::string alignmentRoot(const std::string& name);
  void onSnapshot(std::shared_ptr<const MergeSnapshot> snapshot);
  void onError(const std::string& error);
  bool onMergeNow(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);
  bool onSaveMap(SaveMap::Request& request, SaveMap::Response& response);
  /// Empties the journal and forgets every camera robot's vertices.
  bool onReset(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);
  void onResultTimer(const ros::WallTimerEvent& event);
  void onDiagnosticsTimer(const ros::WallTimerEvent& event);
  /// `~markers` of the latest snapshot, when it, the grids, the poses or the scale changed.
  void onMarkerTimer(const ros::WallTimerEvent& event);

  void publishMarkers(const MergeSnapshot& snapshot);
  void publishPoses(const MergeSnapshot& snapshot);
  void publishOverlap(const MergeSnapshot& snapshot);
  /// Logs an appearance map's overlap decision when it changed.
  void logDecision(const std::string& map, std::size_t count,
                   const std::vector<std::string>& overlapping,
                   const std::vector<std::string>& grid_maps, const std::string& message);
  /// merged_frame -> each aligned grid map's frame (static tf), when a pose changed.
  void publishAlignedTf();
  /// `~map`, at most every map_publish_period, when a grid or an alignment changed.
  void onMapTimer(const ros::TimerEvent& event);
  /// A WiFi alignment finished (on the estimator's thread): better poses go on tf and ~map.
  void onEstimate(const GridEstimate& estimate);
  /// Every aligned grid composed in the merged frame (width 0 when none).
  GridImage composedGrid() const;
  std::map<std::string, Pose2> alignedPoses() const;
  /// One `~status` entry per grid map: aligned (how) or not (why), its frame, its robot.
  std::vector<diagnostic_msgs::DiagnosticStatus> gridStatuses() const;
  /// A grid map's frame (its name + "/map" before its map arrives); state_mutex_ held.
  std::string gridFrameLocked(const std::string& name) const;
  /// dynamic_reconfigure (merger_reconfigure.cpp): the server, and a requested change applied
  /// (empty) or refused (why, naming the parameter).
  void startReconfigure();
  std::string applyKnobs(const RuntimeKnobs& knobs);

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  MergerOptions params_;
  std::unique_ptr<MergerDiagnostics> diagnostics_;  ///< /diagnostics; outlives the engine

  std::unique_ptr<lcm_link::LcmTransport> own_transport_;
  std::unique_ptr<lcm_link::VertexReceiver> receiver_;
  std::unique_ptr<lcm_link::LcmLoop> loop_;
  std::unique_ptr<LiveMerger> live_;
  std::unique_ptr<CameraStreams> camera_streams_;   ///< the journal and the stream names
  std::unique_ptr<GridPoseEstimator> estimator_;    ///< null when ~align_grid_maps is false
  std::unique_ptr<MergerReconfigure> reconfigure_;  ///< its callback changes live_

  mutable std::mutex state_mutex_;  ///< grid images, publication bookkeeping
  std::map<std::string, GridImage> grids_;
  FleetAlignment alignment_;
  std::map<std::string, GridRobot> frame_robots_;  ///< grid map frame -> the robot that owns it
  std::map<std::string, Pose2> tf_sent_;           ///< grid map -> pose last on tf
  bool map_dirty_ = false;                         ///< ~map is behind the grids or poses
  std::map<std::string, ros::Publisher> grid_pubs_;
  std::mutex markers_mutex_;  ///< one drawing of ~markers at a time; guards live_markers_
  std::set<std::pair<std::string, int>> live_markers_;
  bool markers_dirty_ = true;           ///< a grid or an alignment changed since ~markers
  std::uint64_t markers_revision_ = 0;  ///< the snapshot ~markers last drew
  double markers_scale_ = 0.0;          ///< the vertex_scale it drew with
  std::map<std::string, std::string> overlap_decisions_;
  /// What ~vertex_poses last said of each vertex: appearance map -> vertex -> (grid map,
  /// x, y, sigma). Keyed by map, then id: one lookup per map, not a string per vertex.
  std::map<std::string, std::unordered_map<VertexId, std::pair<std::string, Eigen::Vector3d>>>
      published_poses_;
  /// Appearance map -> its camera robot's stream and the placements last sent to it: a
  /// result goes out again only when they changed (or the robot restarted its stream).
  std::map<std::string, std::pair<std::string, std::vector<VertexPlacement>>> results_sent_;
  std::vector<double> latencies_;  ///< seconds, receipt -> publication, newest last
  std::atomic<std::uint64_t> ros_input_errors_{0};  ///< grid and WiFi maps refused or cut

  std::vector<ros::Subscriber> subscribers_;          ///< under state_mutex_
  std::map<std::string, GridRobot> robots_;           ///< map name -> robot, under state_mutex_
  std::map<std::string, ros::Subscriber> wifi_subs_;  ///< map name -> its wifi_map, ditto
  /// One at a time, in order: a whole wifi_map's hand-over and the updates that follow it.
  std::mutex updates_mutex_;
  std::map<std::string, UpdateChain<WifiMapUpdate::ConstPtr>> update_chains_;
  std::atomic<std::uint64_t> wifi_map_updates_{0};  ///< updates whose scans were appended
  std::set<std::string> refused_namespaces_;        ///< discovered robots refused (said once)
  ros::Publisher markers_pub_;
  ros::Publisher poses_pub_;
  ros::Publisher overlap_pub_;
  ros::Publisher status_pub_;
  ros::Publisher merged_map_pub_;
  ros::ServiceServer merge_now_srv_;
  ros::ServiceServer save_map_srv_;
  ros::ServiceServer reset_srv_;
  ros::WallTimer result_timer_;
  ros::WallTimer diagnostics_timer_;
  ros::WallTimer marker_timer_;
  ros::Timer discovery_timer_;  ///< ROS time, like map_timer_
  ros::Timer map_timer_;        ///< ROS time: ~map follows simulated time in a replay
  std::mutex tf_mutex_;
  tf2_ros::StaticTransformBroadcaster tf_broadcaster_;
};

}  // namespace wifi_map_merge::merger
