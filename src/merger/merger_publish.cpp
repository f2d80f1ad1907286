// What the merger publishes from a snapshot: markers, vertex poses, the overlap
// diagnostics, the camera robots' results and the status.
#include "wifi_map_merge/VertexPose.h"

#include <algorithm>
#include <sstream>

#include "merger_helpers.h"
#include "wifi_map_merge/lcm/vertex_receiver.h"
#include "wifi_map_merge/merger/merger_diagnostics.h"
#include "wifi_map_merge/merger/merger_ros.h"
#include "wifi_map_merge/merger/merger_status.h"

namespace wifi_map_merge::merger
{
namespace ll = lcm_link;

namespace
{
VertexPose toVertexPose(const VertexPlacement& p, const std::string& frame, const ros::Time& stamp)
{
  VertexPose pose;
  pose.header.stamp = stamp;
  pose.header.frame_id = frame;
  pose.appearance_map = p.appearance_map;
  pose.vertex_id = p.id;
  pose.grid_map = p.grid_map;
  pose.confidence = p.overlap_confidence;
  pose.pose.pose.position = point(p.position);
  pose.pose.pose.orientation.w = 1.0;
  const double variance = p.position_sigma * p.position_sigma;
  pose.pose.covariance[0] = pose.pose.covariance[7] = variance;
  // z, roll, pitch and yaw are not estimated: a huge variance says so (REP 103 practice).
  pose.pose.covariance[14] = pose.pose.covariance[21] = pose.pose.covariance[28] =
      pose.pose.covariance[35] = 1e6;
  return pose;
}

/// Everything a camera robot's result says of its vertices is equal.
bool samePlacements(const std::vector<VertexPlacement>& a, const std::vector<VertexPlacement>& b)
{
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const VertexPlacement& x, const VertexPlacement& y)
                    {
                      return x.id == y.id && x.grid_map == y.grid_map && x.position == y.position &&
                             x.overlap_confidence == y.overlap_confidence &&
                             x.position_sigma == y.position_sigma;
                    });
}
}  // namespace

void MergerRos::publishMarkers(const MergeSnapshot& snapshot)
{
  // Drawn outside state_mutex_, which the merge thread's publications need meanwhile.
  std::lock_guard<std::mutex> drawing(markers_mutex_);
  const std::map<std::string, Pose2> poses = alignedPoses();
  std::vector<GridImage> grids;
  double scale = 0.0;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    for (const auto& [name, grid] : grids_) grids.push_back(grid);
    scale = params_.vertex_scale;
  }
  markers_pub_.publish(toMarkers(snapshot, grids, poses, params_.merged_frame, scale,
                                 ros::Time::now(), live_markers_));
}

void MergerRos::onMarkerTimer(const ros::WallTimerEvent&)
{
  const std::shared_ptr<const MergeSnapshot> snapshot = live_->latest();
  if (!snapshot) return;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (!markers_dirty_ && markers_revision_ == snapshot->revision &&
        markers_scale_ == params_.vertex_scale)
      return;
    markers_dirty_ = false;
    markers_revision_ = snapshot->revision;
    markers_scale_ = params_.vertex_scale;
  }
  publishMarkers(*snapshot);
}

void MergerRos::publishPoses(const MergeSnapshot& snapshot)
{
  std::vector<VertexPose> changed;
  const ros::Time stamp = ros::Time::now();
  {
    // One lock and one map lookup per appearance map: placements come grouped by map.
    std::lock_guard<std::mutex> lock(state_mutex_);
    const std::string* map = nullptr;
    std::unordered_map<VertexId, std::pair<std::string, Eigen::Vector3d>>* published = nullptr;
    for (const VertexPlacement& p : snapshot.placements)
    {
      if (!p.placed()) continue;
      if (!map || *map != p.appearance_map)
      {
        map = &p.appearance_map;
        published = &published_poses_[p.appearance_map];
      }
      const Eigen::Vector3d state(p.position.x(), p.position.y(), p.position_sigma);
      auto [old, added] = published->try_emplace(p.id, p.grid_map, state);
      if (!added && old->second.first == p.grid_map && old->second.second == state) continue;
      old->second = {p.grid_map, state};
      changed.push_back(toVertexPose(p, gridFrameLocked(p.grid_map), stamp));
    }
  }
  for (const VertexPose& pose : changed) poses_pub_.publish(pose);
}

void MergerRos::publishOverlap(const MergeSnapshot& snapshot)
{
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  std::map<std::string, std::size_t> counts;
  auto run = counts.end();  // placements come grouped by map: one lookup per map
  for (const VertexPlacement& p : snapshot.placements)
  {
    if (run == counts.end() || run->first != p.appearance_map)
      run = counts.try_emplace(p.appearance_map, 0).first;
    ++run->second;
  }
  for (const auto& [map, count] : counts)
  {
    if (snapshot.grid_maps.empty())
    {
      array.status.push_back(undecidedStatus(map, count));
      continue;
    }
    const auto summary =
        std::find_if(snapshot.summaries.begin(), snapshot.summaries.end(),
                     [&](const OverlapSummary& s) { return s.appearance_map == map; });
    if (summary == snapshot.summaries.end()) continue;
    std::vector<std::string> overlapping;
    array.status.push_back(overlapStatus(map, count, *summary, snapshot.grid_maps, overlapping));
    logDecision(map, count, overlapping, snapshot.grid_maps, array.status.back().message);
  }
  overlap_pub_.publish(array);
  diagnostics_->setOverlap(array.status);
}

void MergerRos::logDecision(const std::string& map, std::size_t count,
                            const std::vector<std::string>& overlapping,
                            const std::vector<std::string>& grid_maps, const std::string& message)
{
  const std::string decision = joined(overlapping) + "|" + joined(grid_maps);
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (overlap_decisions_[map] == decision) return;
    overlap_decisions_[map] = decision;
  }
  if (overlapping.empty())
    ROS_WARN(
        "merger: appearance map '%s' does NOT overlap any grid map (%s): its %zu vertices are "
        "left unplaced",
        map.c_str(), joined(grid_maps).c_str(), count);
  else
    ROS_INFO("merger: appearance map '%s' %s", map.c_str(), message.c_str());
}

void MergerRos::onResultTimer(const ros::WallTimerEvent&)
{
  // Only streams the receiver has heard in this run: a stream replayed from the journal gets
  // its result once its robot speaks again.
  std::set<std::pair<std::string, std::int64_t>> heard;
  for (const ll::StreamStatus& status : receiver_->streams())
    if (status.heard) heard.emplace(status.stream.robot_id, status.stream.session_id);
  const std::string silence = cameraSilenceWarning(
      camera_streams_->secondsSinceStart(), params_.camera_silence_warning, !heard.empty(),
      receiver_->counters(), params_.lcm_url, params_.lcm_channel_prefix);
  if (!silence.empty())
    ROS_WARN_THROTTLE(params_.camera_silence_warning, "merger: %s", silence.c_str());
  const auto snapshot = live_->latest();
  if (!snapshot || snapshot->grid_maps.empty()) return;
  std::map<std::string, std::vector<VertexPlacement>> by_map;
  for (const VertexPlacement& p : snapshot->placements) by_map[p.appearance_map].push_back(p);
  for (auto& [map, placements] : by_map)
  {
    const std::optional<ll::StreamKey> key = camera_streams_->streamOf(map);
    if (!key || !heard.count({key->robot_id, key->session_id})) continue;
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      const auto sent = results_sent_.find(map);
      if (sent != results_sent_.end() && sent->second.first == key->str() &&
          samePlacements(sent->second.second, placements))
        continue;
    }
    try
    {
      receiver_->publishResult(*key, placements);
      std::lock_guard<std::mutex> lock(state_mutex_);
      results_sent_[map] = {key->str(), std::move(placements)};
    }
    catch (const std::exception& error)
    {
      ROS_ERROR("merger: result for %s not sent: %s", key->str().c_str(), error.what());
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
  in.wifi_map_updates = wifi_map_updates_;
  {
    std::lock_guard<std::mutex> lock(updates_mutex_);
    for (const auto& [name, chain] : update_chains_)
    {
      in.wifi_map_updates_held += chain.held();
      in.wifi_map_updates_dropped += chain.dropped();
    }
  }
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    in.latencies = latencies_;
  }
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = ros::Time::now();
  array.status.push_back(mergerStatus(in));
  const std::vector<diagnostic_msgs::DiagnosticStatus> grids = gridStatuses();
  array.status.insert(array.status.end(), grids.begin(), grids.end());
  status_pub_.publish(array);
  diagnostics_->report(in, array.status.front(), grids);
}

}  // namespace wifi_map_merge::merger
