#include "wifi_map_merge/merger/merger_ros.h"

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <tf2/LinearMath/Quaternion.h>
#include <tf2/utils.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/lcm/auth.h"
#include "wifi_map_merge/lcm/lcm_transport.h"
#include "wifi_map_merge/lcm/vertex_receiver.h"
#include "wifi_map_merge/merger/merger_status.h"

namespace wifi_map_merge::merger
{
namespace ll = lcm_link;

namespace
{
constexpr std::size_t kMaxLatencies = 2000;

std::string joined(const std::vector<std::string>& items)
{
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out.empty() ? "none" : out;
}

std::string vertexKey(const std::string& map, VertexId id)
{
  return map + "/" + std::to_string(id);
}

geometry_msgs::Point point(const Eigen::Vector2d& p)
{
  geometry_msgs::Point out;
  out.x = p.x();
  out.y = p.y();
  return out;
}

std_msgs::ColorRGBA colour(const Eigen::Vector3d& rgb, double confidence)
{
  // Low confidence fades towards white, so that doubtful vertices stand out.
  const double fade = 0.7 * (1.0 - std::clamp(confidence, 0.0, 1.0));
  std_msgs::ColorRGBA out;
  out.r = static_cast<float>(rgb.x() + (1.0 - rgb.x()) * fade);
  out.g = static_cast<float>(rgb.y() + (1.0 - rgb.y()) * fade);
  out.b = static_cast<float>(rgb.z() + (1.0 - rgb.z()) * fade);
  out.a = 1.0f;
  return out;
}

diagnostic_msgs::KeyValue keyValue(const std::string& key, const std::string& value)
{
  diagnostic_msgs::KeyValue out;
  out.key = key;
  out.value = value;
  return out;
}
}  // namespace

visualization_msgs::MarkerArray toMarkers(const MergeSnapshot& snapshot,
                                          const std::vector<GridImage>& grids,
                                          const std::map<std::string, Pose2>& poses,
                                          const std::string& frame, double scale,
                                          const ros::Time& stamp,
                                          std::set<std::pair<std::string, int>>& live)
{
  std::map<std::string, int> colour_index;
  for (const auto& [name, pose] : poses) colour_index.emplace(name, 0);
  for (const std::string& name : snapshot.grid_maps) colour_index.emplace(name, 0);
  int next = 0;
  for (auto& [name, index] : colour_index) index = next++;

  // Vertices outside every map go in rows below the grid maps (they have no position).
  double left = 0.0, bottom = 0.0;
  bool first = true;
  for (const GridImage& grid : grids)
  {
    const auto pose = poses.find(grid.name);
    const Eigen::Vector2d corner =
        (pose == poses.end() ? Pose2() : pose->second).apply(grid.origin);
    left = first ? corner.x() : std::min(left, corner.x());
    bottom = first ? corner.y() : std::min(bottom, corner.y());
    first = false;
  }

  const auto marker = [&](const std::string& ns, int id, int type)
  {
    visualization_msgs::Marker m;
    m.header.frame_id = frame;
    m.header.stamp = stamp;
    m.ns = ns;
    m.id = id;
    m.type = type;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = scale;
    return m;
  };
  std::map<int, visualization_msgs::Marker> vertices;
  visualization_msgs::Marker outside =
      marker("outside", 0, visualization_msgs::Marker::SPHERE_LIST);
  visualization_msgs::Marker edges = marker("edges", 0, visualization_msgs::Marker::LINE_LIST);
  edges.scale.x = scale / 4.0;
  std::map<std::string, std::pair<geometry_msgs::Point, std_msgs::ColorRGBA>> drawn;
  const bool decided = !snapshot.grid_maps.empty();
  for (const VertexPlacement& p : snapshot.placements)
  {
    if (p.placed())
    {
      const int index = colour_index[p.grid_map];
      auto it = vertices.find(index);
      if (it == vertices.end())
        it = vertices
                 .emplace(index, marker("vertices/" + p.grid_map, index,
                                        visualization_msgs::Marker::SPHERE_LIST))
                 .first;
      const auto pose = poses.find(p.grid_map);
      const geometry_msgs::Point at =
          point((pose == poses.end() ? Pose2() : pose->second).apply(p.position));
      const std_msgs::ColorRGBA c = colour(mapColour(index), p.overlap_confidence);
      it->second.points.push_back(at);
      it->second.colors.push_back(c);
      drawn[vertexKey(p.appearance_map, p.id)] = {at, c};
    }
    else if (decided)
    {
      const std::size_t k = outside.points.size();
      outside.points.push_back(point({left + 0.5 * (k % 40), bottom - 1.0 - 0.5 * (k / 40)}));
      outside.colors.push_back(colour(outsideColour(), p.overlap_confidence));
    }
  }
  for (const auto& [map, list] : snapshot.edges)
    for (const AppearanceEdge& e : list)
    {
      const auto a = drawn.find(vertexKey(map, e.source)), b = drawn.find(vertexKey(map, e.target));
      if (a == drawn.end() || b == drawn.end()) continue;
      edges.points.push_back(a->second.first);
      edges.colors.push_back(a->second.second);
      edges.points.push_back(b->second.first);
      edges.colors.push_back(b->second.second);
    }

  visualization_msgs::MarkerArray array;
  for (auto& [index, m] : vertices) array.markers.push_back(m);
  if (!outside.points.empty()) array.markers.push_back(outside);
  if (!edges.points.empty()) array.markers.push_back(edges);
  std::set<std::pair<std::string, int>> now;
  for (const auto& m : array.markers) now.emplace(m.ns, m.id);
  for (const auto& [ns, id] : live)
  {
    if (now.count({ns, id})) continue;
    visualization_msgs::Marker gone = marker(ns, id, visualization_msgs::Marker::SPHERE_LIST);
    gone.action = visualization_msgs::Marker::DELETE;
    array.markers.push_back(gone);
  }
  live = now;
  return array;
}

GridWifiMap toGridWifiMap(const WifiMap& message, const std::string& name,
                          std::vector<std::string>& problems)
{
  GridWifiMap map;
  map.name = name;
  for (std::size_t i = 0; i < message.scans.size(); ++i)
  {
    const LocatedWifiScan& scan = message.scans[i];
    const std::string where = "wifi_map of '" + name + "', scan " + std::to_string(i);
    if (!std::isfinite(scan.x) || !std::isfinite(scan.y))
    {
      problems.push_back(where + ": position is not finite; scan dropped");
      continue;
    }
    GridScan out;
    out.stamp = scan.stamp.toSec();
    out.position = {scan.x, scan.y};
    for (std::size_t j = 0; j < scan.access_points.size(); ++j)
    {
      const WifiAccessPoint& ap = scan.access_points[j];
      const bool blank =
          ap.bssid.empty() || ap.bssid.find_first_of(" \t\r\n,") != std::string::npos;
      if (blank || !std::isfinite(ap.rssi) || ap.rssi < kMinRssi || ap.rssi > kMaxRssi)
      {
        problems.push_back(where + ", access point " + std::to_string(j) + " ('" + ap.bssid +
                           "', " + std::to_string(ap.rssi) + " dBm): " +
                           (blank ? "empty or malformed bssid" : "rssi outside [-120, 0] dBm") +
                           "; reading dropped");
        continue;
      }
      out.readings.push_back({ap.bssid, ap.rssi});
    }
    map.scans.push_back(std::move(out));
  }
  return map;
}

std::string checkWifiMapSize(const WifiMap& message, const GridRobot& robot, std::size_t max_scans)
{
  if (message.scans.size() <= max_scans) return "";
  return robot.ns + "/wifi_map of grid map '" + robot.name +
         "' refused: " + std::to_string(message.scans.size()) +
         " scans, more than ~max_wifi_map_scans (" + std::to_string(max_scans) + ")";
}

GridImage toGridImage(const nav_msgs::OccupancyGrid& message, const std::string& name)
{
  GridImage grid;
  grid.name = name;
  grid.frame = message.header.frame_id;
  grid.width = static_cast<int>(message.info.width);
  grid.height = static_cast<int>(message.info.height);
  grid.resolution = message.info.resolution;
  grid.origin = {message.info.origin.position.x, message.info.origin.position.y};
  grid.origin_yaw = tf2::getYaw(message.info.origin.orientation);
  grid.cells = message.data;
  return grid;
}

MergerRos::MergerRos(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), pnh_(pnh), params_(MergerParams::load(pnh))
{
  own_transport_ = std::make_unique<ll::LcmTransport>(params_.lcm_url);
  start(*own_transport_);
  loop_ = std::make_unique<ll::LcmLoop>(*own_transport_, [this] { receiver_->poll(); });
}

MergerRos::MergerRos(ros::NodeHandle nh, ros::NodeHandle pnh, ll::Transport& transport)
    : nh_(nh), pnh_(pnh), params_(MergerParams::load(pnh))
{
  start(transport);
}

MergerRos::~MergerRos()
{
  // Stop the inputs first: the LCM thread and the timers call into the engine.
  loop_.reset();
  result_timer_.stop();
  diagnostics_timer_.stop();
  for (ros::Subscriber& s : subscribers_) s.shutdown();
  live_.reset();
}

void MergerRos::start(ll::Transport& transport)
{
  journal_ = std::make_unique<VertexJournal>(params_.journal_path, params_.journal_sync);
  live_ = std::make_unique<LiveMerger>(
      params_.live, [this](std::shared_ptr<const MergeSnapshot> s) { onSnapshot(std::move(s)); },
      [this](const std::string& e) { onError(e); });

  markers_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 4, true);
  poses_pub_ = pnh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("vertex_poses", 2000);
  overlap_pub_ = pnh_.advertise<diagnostic_msgs::DiagnosticArray>("overlap", 4, true);
  status_pub_ = pnh_.advertise<diagnostic_msgs::DiagnosticArray>("status", 4, true);
  replayJournal();

  for (const GridRobot& robot : params_.grid_robots)
  {
    grid_pubs_[robot.name] = pnh_.advertise<nav_msgs::OccupancyGrid>(robot.name + "/map", 1, true);
    const std::string ns = robot.ns.back() == '/' ? robot.ns : robot.ns + "/";
    subscribers_.push_back(nh_.subscribe<nav_msgs::OccupancyGrid>(
        ns + "map", 1,
        [this, robot](const nav_msgs::OccupancyGrid::ConstPtr& m) { onGridMap(robot, m); }));
    subscribers_.push_back(nh_.subscribe<WifiMap>(
        ns + "wifi_map", 1, [this, robot](const WifiMap::ConstPtr& m) { onWifiMap(robot, m); }));
    ROS_INFO("merger: grid robot '%s' (map '%s'): %smap, %swifi_map", robot.ns.c_str(),
             robot.name.c_str(), ns.c_str(), ns.c_str());
  }
  if (params_.grid_robots.empty())
    ROS_WARN(
        "merger: no grid robot (parameter ~grid_robots is empty): camera vertices stay undecided");
  merge_now_srv_ = pnh_.advertiseService("merge_now", &MergerRos::onMergeNow, this);
  save_map_srv_ = pnh_.advertiseService("save_map", &MergerRos::onSaveMap, this);
  result_timer_ = nh_.createWallTimer(ros::WallDuration(params_.result_period),
                                      &MergerRos::onResultTimer, this);
  diagnostics_timer_ = nh_.createWallTimer(ros::WallDuration(params_.diagnostics_period),
                                           &MergerRos::onDiagnosticsTimer, this);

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
  giveJournalToReceiver();
  receiver_->onVertex([this](const ll::ReceivedVertex& v) { onVertex(v); });
  receiver_->onSession(
      [](const ll::StreamKey& stream, const std::optional<ll::StreamKey>& old)
      {
        ROS_INFO("merger: camera robot stream %s%s", stream.str().c_str(),
                 old ? (", superseding " + old->str()).c_str() : "");
      });
  ROS_INFO("merger: camera robots over LCM %s on %sWMM_VERTEX; journal %s", params_.lcm_url.c_str(),
           params_.lcm_channel_prefix.c_str(), params_.journal_path.c_str());
}

void MergerRos::replayJournal()
{
  const std::vector<JournalRecord> records = journal_->load();  // JournalError: refuse to start
  std::map<std::string, std::pair<std::vector<AppearanceVertex>, std::vector<AppearanceEdge>>> maps;
  std::lock_guard<std::mutex> lock(vertex_mutex_);
  for (const JournalRecord& r : records)
  {
    if (!journaled_.emplace(r.robot_id, r.session_id, r.vertex.id).second) continue;
    auto& [vertices, edges] = maps[appearanceMapName(r.robot_id, r.session_id)];
    vertices.push_back(r.vertex);
    edges.insert(edges.end(), r.edges.begin(), r.edges.end());
  }
  for (const auto& [name, graph] : maps) live_->addVertices(name, graph.first, graph.second);
  if (!records.empty())
    ROS_INFO("merger: replayed %zu vertices of %zu appearance maps from %s", records.size(),
             maps.size(), journal_->path().c_str());
}

void MergerRos::giveJournalToReceiver()
{
  // What the journal holds is never asked for again after a restart.
  std::map<ll::StreamKey, std::vector<std::int64_t>> journaled;
  std::lock_guard<std::mutex> lock(vertex_mutex_);
  for (const auto& [robot, session, id] : journaled_)
    journaled[ll::StreamKey{robot, session}].push_back(static_cast<std::int64_t>(id));
  for (const auto& [stream, ids] : journaled) receiver_->addDelivered(stream, ids);
}

std::string MergerRos::appearanceMapName(const std::string& robot_id, std::int64_t session_id)
{
  const auto key = std::make_pair(robot_id, session_id);
  const auto found = stream_maps_.find(key);
  if (found != stream_maps_.end()) return found->second;
  // The first session of a robot is its map; a restarted robot's later sessions get
  // robot_2, robot_3, ... in the order they first appear (the journal's order).
  std::size_t sessions = 0;
  for (const auto& [stream, name] : stream_maps_) sessions += stream.first == robot_id ? 1 : 0;
  const std::string name = sessions == 0 ? robot_id : robot_id + "_" + std::to_string(sessions + 1);
  stream_maps_[key] = name;
  map_streams_[name] = key;
  return name;
}

void MergerRos::onVertex(const ll::ReceivedVertex& received)
{
  const SteadyTime receipt = std::chrono::steady_clock::now();
  std::string name;
  {
    std::lock_guard<std::mutex> lock(vertex_mutex_);
    const auto key =
        std::make_tuple(received.stream.robot_id, received.stream.session_id, received.vertex.id);
    if (journaled_.count(key)) return;  // sent again after our restart: already counted
    name = appearanceMapName(received.stream.robot_id, received.stream.session_id);
    try
    {
      journal_->append({JournalRecord{received.stream.robot_id, received.stream.session_id,
                                      received.vertex, received.edges}});
    }
    catch (const std::exception& error)
    {
      ROS_ERROR("merger: vertex %s/%llu kept in memory only, not journaled: %s", name.c_str(),
                static_cast<unsigned long long>(received.vertex.id), error.what());
    }
    journaled_.insert(key);
  }
  live_->addVertices(name, {received.vertex}, received.edges, receipt);
}

void MergerRos::onGridMap(const GridRobot& robot, const nav_msgs::OccupancyGrid::ConstPtr& message)
{
  GridImage grid = toGridImage(*message, robot.name);
  const std::string why = grid.check();
  if (!why.empty())
  {
    ++ros_input_errors_;
    ROS_ERROR("merger: %s/map of grid map '%s' refused: %s", robot.ns.c_str(), robot.name.c_str(),
              why.c_str());
    return;
  }
  if (grid.frame.empty()) grid.frame = robot.name + "/map";
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    grids_[robot.name] = grid;
  }
  nav_msgs::OccupancyGrid copy = *message;
  copy.header.frame_id = grid.frame;
  grid_pubs_[robot.name].publish(copy);
  publishLayout();
  if (const auto snapshot = live_->latest()) publishMarkers(*snapshot);
}

void MergerRos::onWifiMap(const GridRobot& robot, const WifiMap::ConstPtr& message)
{
  if (message->scans.empty())
  {
    ROS_DEBUG("merger: %s/wifi_map of grid map '%s' has no scan yet", robot.ns.c_str(),
              robot.name.c_str());
    return;
  }
  const std::string too_big = checkWifiMapSize(*message, robot, params_.max_wifi_map_scans);
  if (!too_big.empty())
  {
    ++ros_input_errors_;
    ROS_ERROR("merger: %s", too_big.c_str());
    return;
  }
  std::vector<std::string> problems;
  GridWifiMap map = toGridWifiMap(*message, robot.name, problems);
  if (!problems.empty()) ++ros_input_errors_;  // one per message, however many entries dropped
  for (std::size_t i = 0; i < problems.size() && i < 5; ++i)
    ROS_ERROR("merger: %s", problems[i].c_str());
  if (problems.size() > 5)
    ROS_ERROR("merger: ... and %zu more problems in that wifi_map", problems.size() - 5);
  if (map.scans.empty())
  {
    ROS_ERROR("merger: %s/wifi_map of grid map '%s' has no usable scan; ignored", robot.ns.c_str(),
              robot.name.c_str());
    return;
  }
  live_->setGridMap(map);  // trains on the engine's thread, only when the scans changed
}

void MergerRos::onError(const std::string& error)
{
  ROS_ERROR("merger: %s", error.c_str());
}

void MergerRos::onSnapshot(std::shared_ptr<const MergeSnapshot> snapshot)
{
  publishMarkers(*snapshot);
  publishPoses(*snapshot);
  publishOverlap(*snapshot);
  const SteadyTime now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(state_mutex_);
  for (const SteadyTime& receipt : snapshot->receipts)
    latencies_.push_back(std::chrono::duration<double>(now - receipt).count());
  if (latencies_.size() > kMaxLatencies)
    latencies_.erase(latencies_.begin(), latencies_.begin() + (latencies_.size() - kMaxLatencies));
}

std::map<std::string, Pose2> MergerRos::layout() const
{
  std::vector<GridImage> grids;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    for (const auto& [name, grid] : grids_) grids.push_back(grid);
  }
  std::map<std::string, Pose2> poses = layoutGrids(grids, params_.grid_poses);
  for (const auto& [name, pose] : params_.grid_poses) poses.emplace(name, pose);
  return poses;
}

std::string MergerRos::gridFrame(const std::string& name) const
{
  std::lock_guard<std::mutex> lock(state_mutex_);
  const auto grid = grids_.find(name);
  return grid != grids_.end() ? grid->second.frame : name + "/map";
}

void MergerRos::publishLayout()
{
  std::vector<geometry_msgs::TransformStamped> transforms;
  for (const auto& [name, pose] : layout())
  {
    geometry_msgs::TransformStamped t;
    t.header.stamp = ros::Time::now();
    t.header.frame_id = params_.merged_frame;
    t.child_frame_id = gridFrame(name);
    t.transform.translation.x = pose.x;
    t.transform.translation.y = pose.y;
    tf2::Quaternion q;
    q.setRPY(0.0, 0.0, pose.yaw);
    t.transform.rotation.x = q.x();
    t.transform.rotation.y = q.y();
    t.transform.rotation.z = q.z();
    t.transform.rotation.w = q.w();
    transforms.push_back(t);
  }
  if (!transforms.empty()) tf_broadcaster_.sendTransform(transforms);
}

void MergerRos::publishMarkers(const MergeSnapshot& snapshot)
{
  const std::map<std::string, Pose2> poses = layout();
  std::lock_guard<std::mutex> lock(state_mutex_);
  std::vector<GridImage> grids;
  for (const auto& [name, grid] : grids_) grids.push_back(grid);
  markers_pub_.publish(toMarkers(snapshot, grids, poses, params_.merged_frame, params_.vertex_scale,
                                 ros::Time::now(), live_markers_));
}

void MergerRos::publishPoses(const MergeSnapshot& snapshot)
{
  for (const VertexPlacement& p : snapshot.placements)
  {
    if (!p.placed()) continue;
    const std::string key = vertexKey(p.appearance_map, p.id);
    const Eigen::Vector3d state(p.position.x(), p.position.y(), p.position_sigma);
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      const auto old = published_poses_.find(key);
      if (old != published_poses_.end() && old->second.first == p.grid_map &&
          old->second.second == state)
        continue;
      published_poses_[key] = {p.grid_map, state};
    }
    geometry_msgs::PoseWithCovarianceStamped pose;
    pose.header.stamp = ros::Time::now();
    pose.header.frame_id = gridFrame(p.grid_map);
    pose.pose.pose.position = point(p.position);
    pose.pose.pose.orientation.w = 1.0;
    const double variance = p.position_sigma * p.position_sigma;
    pose.pose.covariance[0] = pose.pose.covariance[7] = variance;
    // z, roll, pitch and yaw are not estimated: a huge variance says so (REP 103 practice).
    pose.pose.covariance[14] = pose.pose.covariance[21] = pose.pose.covariance[28] =
        pose.pose.covariance[35] = 1e6;
    poses_pub_.publish(pose);
  }
}

void MergerRos::publishOverlap(const MergeSnapshot& snapshot)
{
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  std::map<std::string, std::size_t> counts;
  for (const VertexPlacement& p : snapshot.placements) ++counts[p.appearance_map];
  for (const auto& [map, count] : counts)
  {
    diagnostic_msgs::DiagnosticStatus status;
    status.name = "merger: appearance map " + map;
    status.hardware_id = map;
    status.values.push_back(keyValue("vertices", std::to_string(count)));
    if (snapshot.grid_maps.empty())
    {
      status.level = diagnostic_msgs::DiagnosticStatus::STALE;
      status.message = "undecided: no grid map trained yet";
      status.values.push_back(keyValue("decision", "undecided"));
      array.status.push_back(status);
      continue;
    }
    const auto summary =
        std::find_if(snapshot.summaries.begin(), snapshot.summaries.end(),
                     [&](const OverlapSummary& s) { return s.appearance_map == map; });
    if (summary == snapshot.summaries.end()) continue;
    std::vector<std::string> overlapping, apart;
    for (const auto& [grid, inside] : summary->vertices_in)
    {
      (inside > 0 ? overlapping : apart).push_back(grid);
      status.values.push_back(keyValue("in " + grid, std::to_string(inside)));
      const auto offset = summary->card_offset_db.find(grid);
      if (offset != summary->card_offset_db.end())
        status.values.push_back(keyValue("card offset dB " + grid, std::to_string(offset->second)));
      const auto added = summary->new_access_points.find(grid);
      if (added != summary->new_access_points.end())
        status.values.push_back(
            keyValue("new access points ignored " + grid, std::to_string(added->second)));
    }
    status.values.push_back(keyValue("outside", std::to_string(summary->vertices_outside)));
    status.values.push_back(keyValue("mean confidence", std::to_string(summary->mean_confidence)));
    status.values.push_back(keyValue("verdict", summary->verdict()));
    status.values.push_back(
        keyValue("decision", overlapping.empty() ? "none" : joined(overlapping)));
    std::ostringstream text;
    if (overlapping.empty())
    {
      status.level = diagnostic_msgs::DiagnosticStatus::WARN;
      text << "does not overlap any grid map (" << joined(snapshot.grid_maps) << "): " << count
           << " vertices outside every map";
    }
    else
    {
      // A shaky decision is a warning: the map it draws is plausible and may be wrong.
      status.level = summary->uncertain() ? diagnostic_msgs::DiagnosticStatus::WARN
                                          : diagnostic_msgs::DiagnosticStatus::OK;
      text << "overlaps " << joined(overlapping) << " (" << (count - summary->vertices_outside)
           << " of " << count << " vertices inside)";
      if (!apart.empty()) text << "; does not overlap " << joined(apart);
    }
    text << ", mean confidence " << summary->mean_confidence << "; " << summary->verdict();
    status.message = text.str();
    array.status.push_back(status);

    const std::string decision = joined(overlapping) + "|" + joined(snapshot.grid_maps);
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (overlap_decisions_[map] == decision) continue;
    overlap_decisions_[map] = decision;
    if (overlapping.empty())
      ROS_WARN(
          "merger: appearance map '%s' does NOT overlap any grid map (%s): its %zu vertices are "
          "left unplaced",
          map.c_str(), joined(snapshot.grid_maps).c_str(), count);
    else
      ROS_INFO("merger: appearance map '%s' %s", map.c_str(), status.message.c_str());
  }
  overlap_pub_.publish(array);
}

void MergerRos::onResultTimer(const ros::WallTimerEvent&)
{
  const auto snapshot = live_->latest();
  if (!snapshot || snapshot->grid_maps.empty()) return;
  // Only streams the receiver has heard in this run: a stream replayed from the journal gets
  // its result once its robot speaks again.
  std::set<std::pair<std::string, std::int64_t>> heard;
  for (const ll::StreamStatus& status : receiver_->streams())
    if (status.heard) heard.emplace(status.stream.robot_id, status.stream.session_id);
  std::map<std::string, std::vector<VertexPlacement>> by_map;
  for (const VertexPlacement& p : snapshot->placements) by_map[p.appearance_map].push_back(p);
  for (auto& [map, placements] : by_map)
  {
    std::pair<std::string, std::int64_t> stream;
    {
      std::lock_guard<std::mutex> lock(vertex_mutex_);
      const auto found = map_streams_.find(map);
      if (found == map_streams_.end()) continue;
      stream = found->second;
    }
    if (!heard.count(stream)) continue;
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      if (results_sent_[map] >= snapshot->revision) continue;
    }
    ll::StreamKey key;
    key.robot_id = stream.first;
    key.session_id = stream.second;
    try
    {
      receiver_->publishResult(key, placements);
      std::lock_guard<std::mutex> lock(state_mutex_);
      results_sent_[map] = snapshot->revision;
    }
    catch (const std::exception& error)
    {
      ROS_ERROR("merger: result for %s not sent: %s", key.str().c_str(), error.what());
    }
  }
}

void MergerRos::onDiagnosticsTimer(const ros::WallTimerEvent&)
{
  MergerStatusInputs in;
  in.robot_id = params_.robot_id;
  in.engine = live_->stats();
  in.lcm = receiver_->counters();
  in.streams = receiver_->streams();
  in.ros_input_errors = ros_input_errors_;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    in.latencies = latencies_;
  }
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  array.status.push_back(mergerStatus(in));
  status_pub_.publish(array);
}

bool MergerRos::onMergeNow(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response)
{
  response.success = live_->waitForFullMerge(params_.service_timeout);
  const auto snapshot = live_->latest();
  std::ostringstream text;
  if (!response.success)
    text << "the engine did not finish within " << params_.service_timeout
         << " s (~service_timeout)";
  else
    text << "merged " << (snapshot ? snapshot->vertices : 0) << " vertices of "
         << (snapshot ? snapshot->edges.size() : 0) << " appearance maps into "
         << (snapshot ? snapshot->grid_maps.size() : 0) << " grid maps";
  response.message = text.str();
  return true;
}

bool MergerRos::onSaveMap(SaveMap::Request& request, SaveMap::Response& response)
{
  const std::string directory =
      request.directory.empty() ? params_.save_directory : request.directory;
  if (directory.empty())
  {
    response.success = false;
    response.message = "no directory: pass one or set ~save_directory";
    return true;
  }
  if (!live_->waitForFullMerge(params_.service_timeout))
  {
    response.success = false;
    response.message = "the engine did not finish within ~service_timeout; nothing written";
    return true;
  }
  try
  {
    response.message = save(directory);
    response.success = true;
  }
  catch (const std::exception& error)
  {
    response.success = false;
    response.message = error.what();
  }
  if (response.success)
    ROS_INFO("merger: save_map: %s", response.message.c_str());
  else
    ROS_ERROR("merger: save_map: %s", response.message.c_str());
  return true;
}

std::string MergerRos::save(const std::string& directory)
{
  const auto snapshot = live_->latest();
  if (!snapshot) throw std::runtime_error("nothing merged yet");
  std::vector<GridImage> grids;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    for (const auto& [name, grid] : grids_) grids.push_back(grid);
  }
  std::filesystem::create_directories(directory);
  for (const GridImage& grid : grids) writeMapServerFiles(grid, directory + "/grid_" + grid.name);
  writeMergedCsv(snapshot->placements, directory + "/merged.csv", snapshot->edges.size() > 1);
  writeGraphMl(snapshot->placements, snapshot->edges, directory + "/merged.graphml");
  renderMergedPng(grids, layout(), snapshot->placements, snapshot->edges,
                  directory + "/merged.png");
  std::size_t placed = 0;
  for (const VertexPlacement& p : snapshot->placements) placed += p.placed() ? 1 : 0;
  return "wrote " + directory + ": merged.csv (" + std::to_string(snapshot->placements.size()) +
         " vertices, " + std::to_string(placed) + " placed), merged.graphml, merged.png, " +
         std::to_string(grids.size()) + " grid maps (grid_<name>/map.yaml, map.pgm)";
}

}  // namespace wifi_map_merge::merger
