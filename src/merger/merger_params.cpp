// MergerOptions::load: every ~parameter of the merger read and checked in one place
// (docs/merger.md); a bad one is an std::invalid_argument naming it.
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <set>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/merger/engine_parameters.h"
#include "wifi_map_merge/merger/merger_ros.h"
#include "wifi_map_merge/ros_parameter.h"

namespace wifi_map_merge::merger
{
namespace
{
std::invalid_argument badParam(const std::string& name, const std::string& why)
{
  return std::invalid_argument("parameter ~" + name + ": " + why);
}

/// A strictly read number > 0 (>= 0 when `zero_ok`), ros_parameter.h.
double positiveParam(const ros::NodeHandle& pnh, const std::string& name, double fallback,
                     bool zero_ok = false)
{
  return readParameterAtLeast(pnh, name, fallback, 0.0, !zero_ok);
}

/// A strictly read integer >= 1, as a count.
std::size_t countParam(const ros::NodeHandle& pnh, const std::string& name, std::size_t fallback)
{
  return static_cast<std::size_t>(readParameterAtLeast(pnh, name, static_cast<int>(fallback), 1));
}

/// The receiver's bounds on what strangers can make it hold (docs/lcm.md).
lcm_link::Limits loadLcmLimits(const ros::NodeHandle& pnh)
{
  lcm_link::Limits l;
  l.max_held_vertices = countParam(pnh, "lcm_max_held_per_stream", l.max_held_vertices);
  l.max_held_per_robot = countParam(pnh, "lcm_max_held_per_robot", l.max_held_per_robot);
  l.max_held_total = countParam(pnh, "lcm_max_held_total", l.max_held_total);
  l.max_streams_without_key =
      countParam(pnh, "lcm_max_streams_without_key", l.max_streams_without_key);
  if (l.max_held_vertices > l.max_held_per_robot)
    throw badParam("lcm_max_held_per_stream", "must not exceed ~lcm_max_held_per_robot (" +
                                                  std::to_string(l.max_held_per_robot) + "), got " +
                                                  std::to_string(l.max_held_vertices));
  if (l.max_held_per_robot > l.max_held_total)
    throw badParam("lcm_max_held_per_robot", "must not exceed ~lcm_max_held_total (" +
                                                 std::to_string(l.max_held_total) + "), got " +
                                                 std::to_string(l.max_held_per_robot));
  return l;
}

}  // namespace

std::string mapNameOf(const std::string& ns)
{
  std::string last = ns;
  while (!last.empty() && last.back() == '/') last.pop_back();
  last = last.substr(last.find_last_of('/') + 1);
  for (char& c : last)
    c = std::isalnum(static_cast<unsigned char>(c)) ? std::tolower(static_cast<unsigned char>(c))
                                                    : '_';
  return last;
}

namespace
{
GridRobot parseGridRobot(const std::string& entry)
{
  GridRobot robot;
  const std::size_t equals = entry.find('=');
  robot.ns = entry.substr(0, equals);
  robot.name = equals == std::string::npos ? mapNameOf(robot.ns) : entry.substr(equals + 1);
  if (robot.ns.empty())
    throw badParam("grid_robots", "entry '" + entry + "' has an empty namespace");
  if (!isValidMapName(robot.name))
    throw badParam("grid_robots", "entry '" + entry + "': map name '" + robot.name +
                                      "' is not [a-z0-9_]+ (write it as namespace=name)");
  return robot;
}

double number(XmlRpc::XmlRpcValue& value)
{
  if (value.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(value);
  if (value.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(value);
  throw std::invalid_argument("not a number");
}

/// ~grid_poses: {map_name: [x, y, yaw]}, each a pose in merged_frame.
std::map<std::string, Pose2> loadGridPoses(const ros::NodeHandle& pnh)
{
  std::map<std::string, Pose2> known;
  XmlRpc::XmlRpcValue poses;
  if (pnh.getParam("grid_poses", poses))
  {
    if (poses.getType() != XmlRpc::XmlRpcValue::TypeStruct)
      throw badParam("grid_poses", "must be a dictionary map_name: [x, y, yaw]");
    for (auto& [name, value] : poses)
    {
      if (value.getType() != XmlRpc::XmlRpcValue::TypeArray || value.size() != 3)
        throw badParam("grid_poses/" + name, "must be [x, y, yaw]");
      try
      {
        known[name] = Pose2{number(value[0]), number(value[1]), number(value[2])};
        if (!std::isfinite(known[name].x) || !std::isfinite(known[name].y) ||
            !std::isfinite(known[name].yaw))
          throw std::invalid_argument("not finite");
      }
      catch (const std::invalid_argument&)
      {
        throw badParam("grid_poses/" + name, "must be three finite numbers [x, y, yaw]");
      }
    }
  }
  return known;
}

/// The alignment, ~map and discovery parameters (docs/merger.md).
void loadFleetParams(const ros::NodeHandle& pnh, MergerOptions& p)
{
  p.root_map = readParameter<std::string>(pnh, "root_map", "");
  if (!p.root_map.empty() && !isValidMapName(p.root_map))
    throw badParam("root_map", "must be a map name [a-z0-9_]+, got '" + p.root_map + "'");
  if (!p.root_map.empty() && !p.grid_poses.empty() && !p.grid_poses.count(p.root_map))
    throw badParam("root_map", "'" + p.root_map +
                                   "' must have a pose in ~grid_poses when ~grid_poses is given "
                                   "(the estimates hang off it)");
  p.align_grid_maps = readParameter(pnh, "align_grid_maps", p.align_grid_maps);
  p.alignment = readAlignmentParameters(pnh);
  p.map_publish_period = positiveParam(pnh, "map_publish_period", p.map_publish_period);
  p.merged_map_resolution =
      positiveParam(pnh, "merged_map_resolution", p.merged_map_resolution, true);
  p.discovery_period = positiveParam(pnh, "discovery_period", p.discovery_period, true);
  p.robot_namespace = readParameter(pnh, "robot_namespace", p.robot_namespace);
  p.wifi_map_topic = readParameter(pnh, "wifi_map_topic", p.wifi_map_topic);
  p.wifi_map_updates_topic = readParameter(pnh, "wifi_map_updates_topic", p.wifi_map_updates_topic);
  p.map_topic = readParameter(pnh, "map_topic", p.map_topic);
  for (const auto& [name, topic] :
       {std::make_pair("wifi_map_topic", p.wifi_map_topic),
        std::make_pair("wifi_map_updates_topic", p.wifi_map_updates_topic),
        std::make_pair("map_topic", p.map_topic)})
    if (topic.empty() || topic.front() == '/' || topic.back() == '/')
      throw badParam(name, "must be a relative topic name like 'wifi_map', got '" + topic + "'");
}

}  // namespace

std::optional<Pose2> loadInitPose(const ros::NodeHandle& nh, const std::string& ns)
{
  const std::string base =
      (ns.empty() || ns.back() != '/' ? ns + "/" : ns) + "map_merge/init_pose_";
  const std::vector<std::string> keys = {base + "x", base + "y", base + "yaw"};
  std::size_t present = 0;
  for (const std::string& key : keys) present += nh.hasParam(key) ? 1 : 0;
  if (present == 0) return std::nullopt;
  double values[3] = {0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < keys.size(); ++i)
  {
    if (!nh.hasParam(keys[i]))
      throw std::invalid_argument("parameter " + keys[i] +
                                  ": missing (give x, y and yaw, or none)");
    XmlRpc::XmlRpcValue value;
    nh.getParam(keys[i], value);
    try
    {
      values[i] = number(value);
    }
    catch (const std::invalid_argument&)
    {
      throw std::invalid_argument("parameter " + keys[i] + ": must be a number");
    }
    if (!std::isfinite(values[i]))
      throw std::invalid_argument("parameter " + keys[i] + ": must be finite");
  }
  return Pose2{values[0], values[1], wrapAngle(values[2])};
}

MergerOptions MergerOptions::load(const ros::NodeHandle& pnh)
{
  MergerOptions p;
  std::vector<std::string> robots;
  if (pnh.hasParam("grid_robots") && !pnh.getParam("grid_robots", robots))
    throw badParam("grid_robots", "must be a list of strings 'namespace' or 'namespace=map_name'");
  std::set<std::string> names;
  for (const std::string& entry : robots)
  {
    p.grid_robots.push_back(parseGridRobot(entry));
    if (!names.insert(p.grid_robots.back().name).second)
      throw badParam("grid_robots",
                     "two grid robots have the map name '" + p.grid_robots.back().name + "'");
  }
  p.merged_frame = readNonEmptyParameter(pnh, "merged_frame", p.merged_frame);
  p.grid_poses = loadGridPoses(pnh);
  loadFleetParams(pnh, p);
  p.lcm_url = readParameter(pnh, "lcm_url", p.lcm_url);
  p.lcm_channel_prefix = readParameter(pnh, "lcm_channel_prefix", p.lcm_channel_prefix);
  p.lcm_key_file = readParameter(pnh, "lcm_key_file", p.lcm_key_file);
  p.robot_id = readParameter(pnh, "robot_id", p.robot_id);
  if (!isValidMapName(p.robot_id))
    throw badParam("robot_id", "must be [a-z0-9_]+, got '" + p.robot_id + "'");
  const char* home = std::getenv("ROS_HOME");
  const std::string ros_home =
      home ? home : std::string(std::getenv("HOME") ? std::getenv("HOME") : "/tmp") + "/.ros";
  p.journal_path = readParameter<std::string>(pnh, "journal",
                                              ros_home + "/wmm_merger/" + p.robot_id + ".journal");
  if (p.journal_path.empty()) throw badParam("journal", "must name a file");
  p.journal_sync = readParameter(pnh, "journal_sync", p.journal_sync);
  p.start_fresh = readParameter<bool>(pnh, "start_fresh", p.start_fresh);
  p.camera_silence_warning =
      positiveParam(pnh, "camera_silence_warning", p.camera_silence_warning, true);
  p.save_directory = readParameter(pnh, "save_directory", p.save_directory);
  p.result_period = positiveParam(pnh, "result_period", p.result_period);
  p.diagnostics_period = positiveParam(pnh, "diagnostics_period", p.diagnostics_period);
  p.service_timeout = positiveParam(pnh, "service_timeout", p.service_timeout);
  p.vertex_scale = positiveParam(pnh, "vertex_scale", p.vertex_scale);
  p.marker_publish_period = positiveParam(pnh, "marker_publish_period", p.marker_publish_period);
  p.live.min_merge_interval =
      positiveParam(pnh, "min_merge_interval", p.live.min_merge_interval, true);
  p.live.min_train_interval = positiveParam(pnh, "min_train_interval", 2.0, true);
  p.live.training_threads = countParam(pnh, "training_threads", p.live.training_threads);
  p.live.idle_full_merge_delay =
      positiveParam(pnh, "idle_full_merge_delay", p.live.idle_full_merge_delay, true);
  p.lcm_limits = loadLcmLimits(pnh);
  p.max_wifi_map_scans = countParam(pnh, "max_wifi_map_scans", p.max_wifi_map_scans);
  p.live.engine = readEngineParameters(pnh);
  return p;
}

}  // namespace wifi_map_merge::merger
