// What the camera robot's node publishes: ~status and ~graph_markers.
#include <diagnostic_msgs/KeyValue.h>
#include <visualization_msgs/MarkerArray.h>

#include "lcm_uplink.h"
#include "wifi_map_merge/appearance/ros/appearance_mapper.h"

namespace wifi_map_merge
{
namespace appearance
{
diagnostic_msgs::DiagnosticStatus AppearanceMapper::status() const
{
  const BuilderStatistics statistics = builder_.statistics();
  std::size_t queued = 0;
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    queued = queue_.size();
  }
  diagnostic_msgs::DiagnosticStatus status;
  status.name = "appearance_mapper";
  status.hardware_id = parameters_.map_name;
  const bool trouble = dropped_ > 0 || rejected_ > 0;
  status.level =
      trouble ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  status.message = trouble ? "input dropped or rejected: " + last_rejection_ : "ok";
  auto add = [&status](const std::string& key, const std::string& value)
  {
    diagnostic_msgs::KeyValue entry;
    entry.key = key;
    entry.value = value;
    status.values.push_back(entry);
  };
  add("images_received", std::to_string(images_received_.load()));
  add("keyframes", std::to_string(keyframes_.load()));
  add("vertices", std::to_string(statistics.images));
  add("settled_vertices", std::to_string(statistics.settled));
  add("edges", std::to_string(statistics.edges));
  add("waiting_for_wifi", std::to_string(statistics.images - statistics.settled));
  add("stale_wifi", std::to_string(statistics.stale_wifi));
  add("queued", std::to_string(queued));
  add("dropped", std::to_string(dropped_.load()));
  add("rejected", std::to_string(rejected_.load()));
  add("vocabulary_trained", statistics.vocabulary_trained ? "true" : "false");
  if (uplink_) add("lcm", uplink_->summary());
  return status;
}

void AppearanceMapper::publish()
{
  last_publish_ = ros::WallTime::now();
  visualization_msgs::MarkerArray markers;
  diagnostic_msgs::DiagnosticStatus current;
  {
    std::lock_guard<std::mutex> lock(builder_mutex_);
    current = status();
    const AppearanceMap map = builder_.map(parameters_.map_name);
    visualization_msgs::Marker vertices, edges;
    vertices.header.frame_id = edges.header.frame_id =
        parameters_.odom_frame.empty() ? "map" : parameters_.odom_frame;
    vertices.header.stamp = edges.header.stamp = ros::Time::now();
    vertices.ns = "appearance_vertices";
    edges.ns = "appearance_edges";
    vertices.type = visualization_msgs::Marker::SPHERE_LIST;
    edges.type = visualization_msgs::Marker::LINE_LIST;
    vertices.pose.orientation.w = edges.pose.orientation.w = 1.0;
    vertices.scale.x = vertices.scale.y = vertices.scale.z = 0.15;
    edges.scale.x = 0.02;
    vertices.color.b = vertices.color.a = 1.0;
    edges.color.g = edges.color.a = 1.0;
    // No metric information in the graph (Sec. III): vertices are drawn at the odometry pose
    // of their keyframe, or along the x axis when there was none.
    auto position = [this](VertexId id)
    {
      geometry_msgs::Point point;
      const auto pose = vertex_poses_.find(id);
      point.x = pose == vertex_poses_.end() ? 0.3 * id : pose->second.x;
      point.y = pose == vertex_poses_.end() ? 0.0 : pose->second.y;
      return point;
    };
    for (const AppearanceVertex& vertex : map.vertices)
      vertices.points.push_back(position(vertex.id));
    for (const AppearanceEdge& edge : map.edges)
    {
      edges.points.push_back(position(edge.source));
      edges.points.push_back(position(edge.target));
    }
    if (!vertices.points.empty()) markers.markers.push_back(vertices);
    if (!edges.points.empty()) markers.markers.push_back(edges);
  }
  status_publisher_.publish(current);
  marker_publisher_.publish(markers);
}
}  // namespace appearance
}  // namespace wifi_map_merge
