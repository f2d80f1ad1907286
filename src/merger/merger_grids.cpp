// The grid maps in the merged frame: each grid robot's map received and republished, the tf
// of the aligned ones only (docs/merger.md, "tf"), the composed `~map`, and one status per
// grid map saying whether and how it is aligned.
#include <tf2/LinearMath/Quaternion.h>

#include "merger_helpers.h"
#include "wifi_map_merge/core/grid_composition.h"
#include "wifi_map_merge/merger/merger_ros.h"

namespace wifi_map_merge::merger
{
namespace
{
geometry_msgs::TransformStamped transform(const std::string& parent, const std::string& child,
                                          const Pose2& pose)
{
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time::now();
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = pose.x;
  t.transform.translation.y = pose.y;
  tf2::Quaternion q;
  q.setRPY(0.0, 0.0, pose.yaw);
  t.transform.rotation.x = q.x();
  t.transform.rotation.y = q.y();
  t.transform.rotation.z = q.z();
  t.transform.rotation.w = q.w();
  return t;
}

std::string robotName(const GridRobot& robot)
{
  return "'" + robot.ns + "' (map '" + robot.name + "')";
}
}  // namespace

void MergerRos::onGridMap(const GridRobot& robot, const nav_msgs::OccupancyGrid::ConstPtr& message)
{
  GridImage grid = toOccupancyGrid(*message, robot.name);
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
    // Two robots in one frame cannot both be placed on tf: the second is refused.
    const auto owner = frame_robots_.emplace(grid.frame, robot).first;
    if (owner->second.name != robot.name)
    {
      ++ros_input_errors_;
      ROS_ERROR(
          "merger: grid robots %s and %s both publish their map in frame '%s': %s's map refused "
          "(give every grid robot a map frame of its own)",
          robotName(owner->second).c_str(), robotName(robot).c_str(), grid.frame.c_str(),
          robotName(robot).c_str());
      return;
    }
    grids_[robot.name] = grid;
    alignment_.addMap(robot.name);
    map_dirty_ = true;
  }
  nav_msgs::OccupancyGrid copy = *message;
  copy.header.frame_id = grid.frame;
  ros::Publisher republisher;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    republisher = grid_pubs_[robot.name];
  }
  republisher.publish(copy);
  if (estimator_) estimator_->setGrid(grid);
  publishAlignedTf();
  std::lock_guard<std::mutex> lock(state_mutex_);
  markers_dirty_ = true;
}

std::map<std::string, Pose2> MergerRos::alignedPoses() const
{
  std::lock_guard<std::mutex> lock(state_mutex_);
  return alignment_.alignedPoses();
}

std::string MergerRos::gridFrameLocked(const std::string& name) const
{
  const auto grid = grids_.find(name);
  return grid != grids_.end() ? grid->second.frame : name + "/map";
}

void MergerRos::publishAlignedTf()
{
  std::vector<geometry_msgs::TransformStamped> transforms;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    for (const auto& [name, pose] : alignment_.alignedPoses())
    {
      const auto grid = grids_.find(name);
      if (grid == grids_.end()) continue;  // its frame is known once its map arrives
      const auto sent = tf_sent_.find(name);
      if (sent != tf_sent_.end() && sent->second.x == pose.x && sent->second.y == pose.y &&
          sent->second.yaw == pose.yaw)
        continue;
      tf_sent_[name] = pose;
      transforms.push_back(transform(params_.merged_frame, grid->second.frame, pose));
    }
  }
  // The static broadcaster keeps one transform per child frame: a better estimate replaces it.
  if (transforms.empty()) return;
  std::lock_guard<std::mutex> lock(tf_mutex_);  // called from ROS callbacks and the estimator
  tf_broadcaster_.sendTransform(transforms);
}

void MergerRos::onEstimate(const GridEstimate& estimate)
{
  if (!estimate.error.empty())
  {
    ROS_ERROR("merger: the WiFi alignment of the grid maps failed: %s", estimate.error.c_str());
    return;
  }
  std::vector<std::string> news;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    std::map<std::string, std::string> before;
    for (const std::string& map : alignment_.maps()) before[map] = alignment_.describe(map);
    if (!alignment_.offerEstimates(estimate.transforms, estimate.in_root, estimate.root,
                                   estimate.reasons))
      return;
    map_dirty_ = true;
    for (const auto& [map, text] : before)
      if (alignment_.describe(map) != text) news.push_back(map + " " + alignment_.describe(map));
  }
  for (const std::string& line : news) ROS_INFO("merger: grid map %s", line.c_str());
  publishAlignedTf();
  std::lock_guard<std::mutex> lock(state_mutex_);
  markers_dirty_ = true;
}

GridImage MergerRos::composedGrid() const
{
  std::vector<GridImage> grids;
  std::vector<PlacedGrid> placed;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    const std::map<std::string, Pose2> poses = alignment_.alignedPoses();
    for (const auto& [name, grid] : grids_)
      if (poses.count(name)) grids.push_back(grid);
    for (const GridImage& grid : grids) placed.push_back({nullptr, poses.at(grid.name)});
  }
  for (std::size_t i = 0; i < grids.size(); ++i) placed[i].grid = &grids[i];
  CompositionOptions options;
  options.resolution = params_.merged_map_resolution;
  options.frame = params_.merged_frame;
  options.name = "(merged)";  // not a map name: no grid map's pose applies to it
  return composeGrids(placed, options);
}

void MergerRos::onMapTimer(const ros::TimerEvent&)
{
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (!map_dirty_) return;
    map_dirty_ = false;
  }
  try
  {
    const GridImage merged = composedGrid();
    if (merged.width > 0)
    {
      diagnostics_->onMapInput();
      merged_map_pub_.publish(toOccupancyGridMsg(merged, merged.frame, ros::Time::now()));
      diagnostics_->onMapPublished();
    }
  }
  catch (const std::exception& error)  // poses far apart: more cells than the bound
  {
    diagnostics_->onMapInput();  // something to show, and nothing shown
    ROS_ERROR_THROTTLE(60.0, "merger: ~map not published: %s", error.what());
  }
}

std::vector<diagnostic_msgs::DiagnosticStatus> MergerRos::gridStatuses() const
{
  std::vector<diagnostic_msgs::DiagnosticStatus> statuses;
  std::lock_guard<std::mutex> lock(state_mutex_);
  for (const std::string& name : alignment_.maps())
  {
    diagnostic_msgs::DiagnosticStatus status;
    status.name = "merger: grid map " + name;
    status.hardware_id = name;
    const bool aligned = alignment_.pose(name).has_value();
    const auto grid = grids_.find(name);
    status.level =
        aligned ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::WARN;
    status.message = alignment_.describe(name) + (aligned ? "" : "; not on tf and not in ~map");
    const auto robot = robots_.find(name);
    const auto wifi = wifi_subs_.find(name);
    if (robot != robots_.end()) status.values.push_back(keyValue("robot", robot->second.ns));
    // A robot that went quiet stays in the merge with what it sent; the status says so.
    if (grid != grids_.end() && wifi != wifi_subs_.end() && wifi->second.getNumPublishers() == 0)
    {
      status.level = diagnostic_msgs::DiagnosticStatus::STALE;
      status.message = "stale: nobody publishes " + wifi->second.getTopic() +
                       " any more (kept with what it sent); " + status.message;
    }
    status.values.push_back(keyValue("aligned", aligned ? "true" : "false"));
    status.values.push_back(keyValue("frame", grid == grids_.end() ? "" : grid->second.frame));
    if (const auto pose = alignment_.pose(name))
    {
      status.values.push_back(keyValue("x", std::to_string(pose->x)));
      status.values.push_back(keyValue("y", std::to_string(pose->y)));
      status.values.push_back(keyValue("yaw", std::to_string(pose->yaw)));
    }
    statuses.push_back(status);
  }
  return statuses;
}

}  // namespace wifi_map_merge::merger
