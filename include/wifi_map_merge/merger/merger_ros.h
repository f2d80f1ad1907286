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
#include <set>
#include <string>
#include <vector>

#include "wifi_map_merge/SaveMap.h"
#include "wifi_map_merge/WifiMap.h"
#include "wifi_map_merge/lcm/options.h"
#include "wifi_map_merge/merger/journal.h"
#include "wifi_map_merge/merger/live_merger.h"
#include "wifi_map_merge/merger/map_output.h"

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
struct MergerParams
{
  std::vector<GridRobot> grid_robots;
  std::string merged_frame = "merged_map";
  std::map<std::string, Pose2> grid_poses;  ///< known poses of grid maps in merged_frame
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  std::string lcm_channel_prefix;
  std::string lcm_key_file;
  std::string robot_id = "merger";
  std::string journal_path;
  bool journal_sync = true;
  std::string save_directory;
  double result_period = 1.0;  ///< seconds between two results sent to one camera robot
  double diagnostics_period = 1.0;
  double service_timeout = 60.0;  ///< seconds merge_now and save_map wait for the engine
  double vertex_scale = 0.25;     ///< marker size, metres
  /// Bounds of the LCM receiver: lcm_max_held_per_stream, lcm_max_held_per_robot,
  /// lcm_max_held_total, lcm_max_streams_without_key (the rest keep Limits' defaults).
  lcm_link::Limits lcm_limits;
  std::size_t max_wifi_map_scans = 20000;  ///< a larger WifiMap is refused
  LiveMergerOptions live;

  /// Throws std::invalid_argument naming the parameter to fix.
  static MergerParams load(const ros::NodeHandle& pnh);
};

/// Conversions (free functions, tested alone). Bad entries are dropped and described in
/// `problems` (naming the map, the scan and the reason); good ones are kept.
GridWifiMap toGridWifiMap(const WifiMap& message, const std::string& name,
                          std::vector<std::string>& problems);
GridImage toGridImage(const nav_msgs::OccupancyGrid& message, const std::string& name);
/// Empty when `message` has at most `max_scans` scans; else why it is refused, naming the
/// grid robot (its namespace and map name) and the size.
std::string checkWifiMapSize(const WifiMap& message, const GridRobot& robot, std::size_t max_scans);
/// The markers of a snapshot in `frame` (docs/merger.md); markers of `live` (ns, id) that are
/// gone are sent with action DELETE, and `live` becomes the markers sent now.
visualization_msgs::MarkerArray toMarkers(const MergeSnapshot& snapshot,
                                          const std::vector<GridImage>& grids,
                                          const std::map<std::string, Pose2>& layout,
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
  void startReceiver(lcm_link::Transport& transport);
  void replayJournal();
  void giveJournalToReceiver();
  std::string appearanceMapName(const std::string& robot_id, std::int64_t session_id);
  void onVertex(const lcm_link::ReceivedVertex& received);
  void onGridMap(const GridRobot& robot, const nav_msgs::OccupancyGrid::ConstPtr& message);
  void onWifiMap(const GridRobot& robot, const WifiMap::ConstPtr& message);
  void onSnapshot(std::shared_ptr<const MergeSnapshot> snapshot);
  void onError(const std::string& error);
  bool onMergeNow(std_srvs::Trigger::Request& request, std_srvs::Trigger::Response& response);
  bool onSaveMap(SaveMap::Request& request, SaveMap::Response& response);
  void onResultTimer(const ros::WallTimerEvent& event);
  void onDiagnosticsTimer(const ros::WallTimerEvent& event);

  void publishMarkers(const MergeSnapshot& snapshot);
  void publishPoses(const MergeSnapshot& snapshot);
  void publishOverlap(const MergeSnapshot& snapshot);
  /// Logs an appearance map's overlap decision when it changed.
  void logDecision(const std::string& map, std::size_t count,
                   const std::vector<std::string>& overlapping,
                   const std::vector<std::string>& grid_maps, const std::string& message);
  void publishLayout();
  std::map<std::string, Pose2> layout() const;
  std::string gridFrame(const std::string& name) const;

  ros::NodeHandle nh_;
  ros::NodeHandle pnh_;
  MergerParams params_;

  std::unique_ptr<lcm_link::LcmTransport> own_transport_;
  std::unique_ptr<lcm_link::VertexReceiver> receiver_;
  std::unique_ptr<lcm_link::LcmLoop> loop_;
  std::unique_ptr<VertexJournal> journal_;
  std::unique_ptr<LiveMerger> live_;

  std::mutex vertex_mutex_;  ///< journal, stream names, received ids
  std::map<std::pair<std::string, std::int64_t>, std::string> stream_maps_;
  std::map<std::string, std::pair<std::string, std::int64_t>> map_streams_;
  std::set<std::tuple<std::string, std::int64_t, VertexId>> journaled_;

  mutable std::mutex state_mutex_;  ///< grid images, publication bookkeeping
  std::map<std::string, GridImage> grids_;
  std::map<std::string, ros::Publisher> grid_pubs_;
  std::set<std::pair<std::string, int>> live_markers_;
  std::map<std::string, std::string> overlap_decisions_;
  std::map<std::string, std::pair<std::string, Eigen::Vector3d>> published_poses_;
  std::map<std::string, std::uint64_t> results_sent_;  ///< appearance map -> snapshot revision
  std::vector<double> latencies_;  ///< seconds, receipt -> publication, newest last
  std::atomic<std::uint64_t> ros_input_errors_{0};  ///< grid and WiFi maps refused or cut

  std::vector<ros::Subscriber> subscribers_;
  ros::Publisher markers_pub_;
  ros::Publisher poses_pub_;
  ros::Publisher overlap_pub_;
  ros::Publisher status_pub_;
  ros::ServiceServer merge_now_srv_;
  ros::ServiceServer save_map_srv_;
  ros::WallTimer result_timer_;
  ros::WallTimer diagnostics_timer_;
  tf2_ros::StaticTransformBroadcaster tf_broadcaster_;
};

}  // namespace wifi_map_merge::merger
