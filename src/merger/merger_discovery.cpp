// Grid robots found live by topic, as m-explore's map_merge finds maps: every
// `<ns>/<wifi_map_topic>` of type wifi_map_merge/WifiMap under `robot_namespace`, with its
// `<ns>/<map_topic>`, polled from the master every `discovery_period` s. A robot is added once
// and kept; when its wifi_map loses its publisher it is marked stale (docs/merger.md).
#include <ros/master.h>

#include <algorithm>
#include <boost/make_shared.hpp>

#include "wifi_map_merge/merger/merger_ros.h"

namespace wifi_map_merge::merger
{
namespace
{
std::string absolute(const std::string& name)
{
  return name.empty() || name.front() != '/' ? "/" + name : name;
}
}  // namespace

std::vector<std::string> matchGridRobotTopics(
    const std::vector<std::pair<std::string, std::string>>& topics, const std::string& prefix,
    const std::string& wifi_map_topic)
{
  const std::string want_prefix = absolute(prefix);
  const std::string suffix = "/" + wifi_map_topic;
  std::vector<std::string> namespaces;
  for (const auto& [name, datatype] : topics)
  {
    if (datatype != "wifi_map_merge/WifiMap") continue;
    const std::string topic = absolute(name);
    if (topic.size() <= suffix.size() ||
        topic.compare(topic.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string ns = topic.substr(0, topic.size() - suffix.size());
    if (ns.compare(0, want_prefix.size(), want_prefix) != 0) continue;
    namespaces.push_back(ns);
  }
  std::sort(namespaces.begin(), namespaces.end());
  namespaces.erase(std::unique(namespaces.begin(), namespaces.end()), namespaces.end());
  return namespaces;
}

void MergerRos::addGridRobot(const GridRobot& robot)
{
  const std::string ns = robot.ns.back() == '/' ? robot.ns : robot.ns + "/";
  ros::Publisher republisher =
      pnh_.advertise<nav_msgs::OccupancyGrid>(robot.name + "/map", 1, true);
  ros::Subscriber map_sub = nh_.subscribe<nav_msgs::OccupancyGrid>(
      ns + params_.map_topic, 1,
      [this, robot](const nav_msgs::OccupancyGrid::ConstPtr& m) { onGridMap(robot, m); });
  // Read into the engine's map as it is deserialized (streamed_wifi_map.h); non-const, so
  // the map moves on to the engine instead of being copied.
  ros::SubscribeOptions wifi_options;
  const std::size_t max_scans = params_.max_wifi_map_scans;
  wifi_options.initByFullCallbackType<const StreamedWifiMap::Ptr&>(
      ns + params_.wifi_map_topic, 1,
      [this, robot](const StreamedWifiMap::Ptr& m) { onWifiMap(robot, m); },
      [robot, max_scans]
      {
        auto message = boost::make_shared<StreamedWifiMap>();
        message->name = robot.name;
        message->max_scans = max_scans;
        return message;
      });
  ros::Subscriber wifi_sub = nh_.subscribe(wifi_options);
  ros::Subscriber updates_sub = nh_.subscribe<WifiMapUpdate>(
      ns + params_.wifi_map_updates_topic, 16,
      [this, robot](const WifiMapUpdate::ConstPtr& m) { onWifiMapUpdate(robot, m); });
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    grid_pubs_[robot.name] = republisher;
    robots_[robot.name] = robot;
    wifi_subs_[robot.name] = wifi_sub;
    subscribers_.push_back(map_sub);
    subscribers_.push_back(wifi_sub);
    subscribers_.push_back(updates_sub);
  }
  ROS_INFO("merger: grid robot '%s' (map '%s'): %s%s, %s%s, %s%s", robot.ns.c_str(),
           robot.name.c_str(), ns.c_str(), params_.map_topic.c_str(), ns.c_str(),
           params_.wifi_map_topic.c_str(), ns.c_str(), params_.wifi_map_updates_topic.c_str());
}

void MergerRos::discover()
{
  ros::master::V_TopicInfo infos;
  if (!ros::master::getTopics(infos)) return;  // the master is away: try again next time
  std::vector<std::pair<std::string, std::string>> topics;
  for (const ros::master::TopicInfo& info : infos) topics.emplace_back(info.name, info.datatype);
  for (const std::string& ns :
       matchGridRobotTopics(topics, params_.robot_namespace, params_.wifi_map_topic))
  {
    GridRobot robot{ns, mapNameOf(ns)};
    {
      std::lock_guard<std::mutex> lock(state_mutex_);
      const auto same =
          std::find_if(robots_.begin(), robots_.end(),
                       [&](const auto& entry)
                       { return nh_.resolveName(entry.second.ns) == nh_.resolveName(ns); });
      if (same != robots_.end() || !refused_namespaces_.insert(ns).second) continue;
      const auto taken = robots_.find(robot.name);
      if (robot.name.empty() || taken != robots_.end())
      {
        ++ros_input_errors_;
        ROS_ERROR(
            "merger: discovered grid robot '%s' refused: its map name '%s' is %s (list it in "
            "~grid_robots as namespace=map_name)",
            ns.c_str(), robot.name.c_str(),
            robot.name.empty()
                ? "empty"
                : ("already the map of grid robot '" + taken->second.ns + "'").c_str());
        continue;
      }
      refused_namespaces_.erase(ns);
    }
    try
    {
      const std::optional<Pose2> init = loadInitPose(nh_, ns);
      std::lock_guard<std::mutex> lock(state_mutex_);
      if (init && !params_.grid_poses.count(robot.name))
        alignment_.setGiven(robot.name, *init, ns + "/map_merge/init_pose_*");
    }
    catch (const std::invalid_argument& error)
    {
      ROS_ERROR("merger: discovered grid robot '%s': %s; its pose is left to the estimate",
                ns.c_str(), error.what());
    }
    ROS_INFO("merger: discovered grid robot '%s'", ns.c_str());
    addGridRobot(robot);
  }
}

void MergerRos::onDiscoveryTimer(const ros::TimerEvent&)
{
  discover();
}

}  // namespace wifi_map_merge::merger
