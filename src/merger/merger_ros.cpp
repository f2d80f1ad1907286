// MergerRos: construction and the inputs (camera vertices over LCM into CameraStreams, grid
// robots' map and wifi_map over ROS); what it publishes is in merger_publish.cpp, its services
// in merger_services.cpp.
#include "wifi_map_merge/merger/merger_ros.h"

#include "wifi_map_merge/VertexPose.h"

#ifdef WMM_HAVE_GRID_REFINEMENT
#include "wifi_map_merge/grid_mapper/grid_refinement.h"
#endif
#include "wifi_map_merge/lcm/auth.h"
#include "wifi_map_merge/lcm/lcm_transport.h"
#include "wifi_map_merge/lcm/vertex_receiver.h"

namespace wifi_map_merge::merger
{
namespace ll = lcm_link;

namespace
{
constexpr std::size_t kMaxLatencies = 2000;

/// MRPT's ICP on the two occupancy grids when the grid mapper is built, else none.
GridRefiner gridRefiner()
{
#ifdef WMM_HAVE_GRID_REFINEMENT
  return [](const OccupancyGrid& parent, const OccupancyGrid& map, const Pose2D& initial)
  { return grid_mapper::refineOnGrids(parent, map, initial); };
#else
  return nullptr;
#endif
}
}  // namespace

MergerRos::MergerRos(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), params_(MergerOptions::load(pnh))
{
  own_transport_ = std::make_unique<ll::LcmTransport>(params_.lcm_url);
  start(*own_transport_);
  loop_ = std::make_unique<ll::LcmLoop>(*own_transport_, [this] { receiver_->poll(); });
}

MergerRos::MergerRos(ros::NodeHandle nh, ros::NodeHandle pnh, ll::Transport& transport)
    : nh_(nh), pnh_(pnh), params_(MergerOptions::load(pnh))
{
  start(transport);
}

MergerRos::~MergerRos()
{
  // Stop the inputs first: the LCM thread, the timers and dynamic_reconfigure call into the
  // engine.
  reconfigure_.reset();
  loop_.reset();
  estimator_.reset();  // its callback publishes
  result_timer_.stop();
  diagnostics_timer_.stop();
  discovery_timer_.stop();
  std::vector<ros::Subscriber> subscribers;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    subscribers.swap(subscribers_);
  }
  for (ros::Subscriber& s : subscribers) s.shutdown();
  camera_streams_.reset();  // commits what is queued into the engine
  live_.reset();
}

void MergerRos::start(ll::Transport& transport)
{
  diagnostics_ =
      std::make_unique<MergerDiagnostics>(nh_, pnh_, params_.robot_id, params_.diagnostics_period);
  live_ = std::make_unique<LiveMerger>(
      params_.live, [this](std::shared_ptr<const MergeSnapshot> s) { onSnapshot(std::move(s)); },
      [this](const std::string& e) { onError(e); });
  CameraStreamsOptions streams;
  streams.journal_path = params_.journal_path;
  streams.journal_sync = params_.journal_sync;
  streams.start_fresh = params_.start_fresh;
  camera_streams_ = std::make_unique<CameraStreams>(streams, *live_,
                                                    [this](const std::string& e) { onError(e); });

  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 4, true);
  poses_pub_ = pnh_.advertise<VertexPose>("vertex_poses", 2000);
  overlap_pub_ = pnh_.advertise<diagnostic_msgs::DiagnosticArray>("overlap", 4, true);
  status_pub_ = pnh_.advertise<diagnostic_msgs::DiagnosticArray>("status", 4, true);
  merged_map_pub_ = pnh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  // JournalError: refuse to start.
  ROS_INFO("merger: %s", describeReplay(camera_streams_->replay()).c_str());
  alignment_ = FleetAlignment(params_.root_map);
  if (params_.align_grid_maps)
    estimator_ = std::make_unique<GridPoseEstimator>(
        params_.alignment, gridRefiner(), [this](const GridEstimate& e) { onEstimate(e); });
  for (const auto& [name, pose] : params_.grid_poses)
    alignment_.setGiven(name, pose, "~grid_poses");
  subscribeGridRobots();
  map_timer_ =
      nh_.createTimer(ros::Duration(params_.map_publish_period), &MergerRos::onMapTimer, this);
  merge_now_srv_ = pnh_.advertiseService("merge_now", &MergerRos::onMergeNow, this);
  save_map_srv_ = pnh_.advertiseService("save_map", &MergerRos::onSaveMap, this);
  reset_srv_ = pnh_.advertiseService("reset", &MergerRos::onReset, this);
  result_timer_ = nh_.createWallTimer(ros::WallDuration(params_.result_period),
                                      &MergerRos::onResultTimer, this);
  diagnostics_timer_ = nh_.createWallTimer(ros::WallDuration(params_.diagnostics_period),
                                           &MergerRos::onDiagnosticsTimer, this);
  marker_timer_ = nh_.createWallTimer(ros::WallDuration(params_.marker_publish_period),
                                      &MergerRos::onMarkerTimer, this);
  startReceiver(transport);
  startReconfigure();
}

void MergerRos::subscribeGridRobots()
{
  for (const GridRobot& robot : params_.grid_robots)
  {
    const std::optional<Pose2> init = loadInitPose(nh_, robot.ns);  // invalid_argument: stop
    if (init && !params_.grid_poses.count(robot.name))
      alignment_.setGiven(robot.name, *init, robot.ns + "/map_merge/init_pose_*");
    addGridRobot(robot);
  }
  if (params_.grid_robots.empty() && params_.discovery_period == 0.0)
    ROS_WARN(
        "merger: no grid robot (parameter ~grid_robots is empty, ~discovery_period 0): camera "
        "vertices stay undecided");
  if (params_.discovery_period > 0.0)
  {
    ROS_INFO("merger: discovering grid robots every %g s: topics %s*/%s with their %s",
             params_.discovery_period, params_.robot_namespace.c_str(),
             params_.wifi_map_topic.c_str(), params_.map_topic.c_str());
    discovery_timer_ = nh_.createTimer(ros::Duration(params_.discovery_period),
                                       &MergerRos::onDiscoveryTimer, this);
    discover();
  }
}

void MergerRos::startReceiver(ll::Transport& transport)
{
  ll::ReceiverOptions options;
  options.robot_id = params_.robot_id;
  options.channels = ll::Channels::withPrefix(params_.lcm_channel_prefix);
  options.limits = params_.lcm_limits;
  if (!params_.lcm_key_file.empty()) options.key = ll::loadTeamKey(params_.lcm_key_file);
  options.logger = [](ll::LogLevel level, const std::string& text)
  {
    switch (level)
    {
      case ll::LogLevel::kDebug:
        ROS_DEBUG("merger lcm: %s", text.c_str());
        break;
      case ll::LogLevel::kInfo:
        ROS_INFO("merger lcm: %s", text.c_str());
        break;
      case ll::LogLevel::kWarn:
        ROS_WARN("merger lcm: %s", text.c_str());
        break;
      case ll::LogLevel::kError:
        ROS_ERROR("merger lcm: %s", text.c_str());
        break;
    }
  };
  receiver_ = std::make_unique<ll::VertexReceiver>(transport, options);
  // What the journal holds is never asked for again after a restart.
  camera_streams_->giveJournalTo(*receiver_);
  receiver_->onVertex([this](const ll::ReceivedVertex& v) { camera_streams_->onVertex(v); });
  receiver_->onSession(
      [](const ll::StreamKey& stream, const std::optional<ll::StreamKey>& old)
      {
        ROS_INFO("merger: camera robot stream %s%s", stream.str().c_str(),
                 old ? (", superseding " + old->str()).c_str() : "");
      });
  ROS_INFO("merger: camera robots over LCM %s on %sWMM_VERTEX; journal %s", params_.lcm_url.c_str(),
           params_.lcm_channel_prefix.c_str(), params_.journal_path.c_str());
}

namespace
{
void logProblems(const std::vector<std::string>& problems, const char* topic)
{
  for (std::size_t i = 0; i < problems.size() && i < 5; ++i)
    ROS_ERROR("merger: %s", problems[i].c_str());
  if (problems.size() > 5)
    ROS_ERROR("merger: ... and %zu more problems in that %s", problems.size() - 5, topic);
}
}  // namespace

std::string MergerRos::alignmentRoot(const std::string& name)
{
  std::lock_guard<std::mutex> lock(state_mutex_);
  alignment_.addMap(name);
  return alignment_.root();
}

void MergerRos::onWifiMap(const GridRobot& robot, const StreamedWifiMap::Ptr& message)
{
  if (message->scans_sent == 0)
  {
    ROS_DEBUG("merger: %s/wifi_map of grid map '%s' has no scan yet", robot.ns.c_str(),
              robot.name.c_str());
    return;
  }
  const std::string too_big = checkWifiMapSize(*message, robot);
  PackedWifiMap& map = message->map;  // read as it arrived, its bad entries dropped
  if (!message->problems.empty() || !too_big.empty()) ++ros_input_errors_;  // one per message
  if (!too_big.empty()) ROS_ERROR("merger: %s", too_big.c_str());
  logProblems(message->problems, "wifi_map");
  if (too_big.empty() && map.empty())
    ROS_ERROR("merger: %s/wifi_map of grid map '%s' has no usable scan; ignored", robot.ns.c_str(),
              robot.name.c_str());
  // Copied before the lock (the diagnostics and the updates wait on it): a sample only, at
  // most max_scans of the map's scans.
  GridPoseEstimator::WifiMapSample for_estimator;
  if (estimator_ && !map.empty()) for_estimator = estimator_->sample(map);
  std::lock_guard<std::mutex> lock(updates_mutex_);  // in order with its updates
  UpdateChain<WifiMapUpdate::ConstPtr>& chain = update_chains_[robot.name];
  if (map.empty())
  {
    chain.forget();  // its updates wait for a whole map that is taken
    return;
  }
  const std::string root = alignmentRoot(robot.name);
  // Trains on the engine's thread, if the scans changed; a whole map older than the updates
  // already appended (the two topics do not keep each other's order) is ignored.
  const bool taken = live_->setGridMap(std::move(map));
  if (taken && estimator_) estimator_->setWifiMap(std::move(for_estimator), root);  // own thread
  if (taken || !chain.expected()) applyUpdates(robot, chain.whole(message->scans_sent), root);
}

void MergerRos::onWifiMapUpdate(const GridRobot& robot, const WifiMapUpdate::ConstPtr& message)
{
  if (message->scans.empty()) return;
  std::lock_guard<std::mutex> lock(updates_mutex_);
  UpdateChain<WifiMapUpdate::ConstPtr>& chain = update_chains_[robot.name];
  const std::string too_big = checkWifiMapSize(*message, robot, params_.max_wifi_map_scans);
  if (!too_big.empty())
  {
    ++ros_input_errors_;
    ROS_ERROR("merger: %s", too_big.c_str());
    chain.forget();
    return;
  }
  const auto ready = chain.add(message);
  // Ready only after a whole map was taken, which made the map one of the alignment's.
  if (!ready.empty()) applyUpdates(robot, ready, alignmentRoot(robot.name));
}

void MergerRos::applyUpdates(const GridRobot& robot,
                             const std::vector<UpdateChain<WifiMapUpdate::ConstPtr>::Ready>& ready,
                             const std::string& root)
{
  for (const auto& [update, skip] : ready)
  {
    std::vector<std::string> problems;
    std::vector<GridScan> scans = toGridScans(*update, skip, robot.name, problems);
    if (!problems.empty()) ++ros_input_errors_;
    logProblems(problems, "wifi_map_updates");
    if (scans.empty()) continue;
    if (estimator_) estimator_->appendWifiScans(robot.name, scans, root);
    if (live_->appendGridScans(robot.name, std::move(scans))) ++wifi_map_updates_;
  }
}

void MergerRos::onError(const std::string& error)
{
  ROS_ERROR("merger: %s", error.c_str());
}

void MergerRos::onSnapshot(std::shared_ptr<const MergeSnapshot> snapshot)
{
  // ~markers follow on their own timer (onMarkerTimer), off the merge thread.
  publishPoses(*snapshot);
  publishOverlap(*snapshot);
  diagnostics_->onSnapshot(*snapshot);
  const SteadyTime now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(state_mutex_);
  for (const SteadyTime& receipt : snapshot->receipts)
    latencies_.push_back(std::chrono::duration<double>(now - receipt).count());
  if (latencies_.size() > kMaxLatencies)
    latencies_.erase(latencies_.begin(), latencies_.begin() + (latencies_.size() - kMaxLatencies));
}

}  // namespace wifi_map_merge::merger
