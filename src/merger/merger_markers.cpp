// The merged graph as rviz markers (docs/merger.md, `~markers`): one sphere list per grid
// map, the vertices outside every map in rows below, one line list of the placed edges, the
// name of each aligned grid map as text at its centre.
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <unordered_map>

#include "merger_helpers.h"
#include "wifi_map_merge/merger/merger_ros.h"

namespace wifi_map_merge::merger
{
namespace
{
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

/// One colour index per grid map, in name order over the poses and the snapshot's maps.
std::map<std::string, int> colourIndices(const MergeSnapshot& snapshot,
                                         const std::map<std::string, Pose2>& poses)
{
  std::map<std::string, int> colour_index;
  for (const auto& [name, pose] : poses) colour_index.emplace(name, 0);
  for (const std::string& name : snapshot.grid_maps) colour_index.emplace(name, 0);
  int next = 0;
  for (auto& [name, index] : colour_index) index = next++;
  return colour_index;
}

Pose2 poseOf(const std::map<std::string, Pose2>& poses, const std::string& name)
{
  const auto pose = poses.find(name);
  return pose == poses.end() ? Pose2() : pose->second;
}

std::string frameOf(const std::vector<GridImage>& grids, const std::string& name)
{
  for (const GridImage& grid : grids)
    if (grid.name == name && !grid.frame.empty()) return grid.frame;
  return name + "/map";
}

/// The four corners of a grid in its map's frame (the origin is cell (0, 0)'s corner, the
/// grid turned by origin_yaw about it).
std::array<Eigen::Vector2d, 4> corners(const GridImage& grid)
{
  const Eigen::Rotation2Dd turn(grid.origin_yaw);
  const double w = grid.width * grid.resolution, h = grid.height * grid.resolution;
  return {grid.origin, grid.origin + turn * Eigen::Vector2d(w, 0.0),
          grid.origin + turn * Eigen::Vector2d(0.0, h), grid.origin + turn * Eigen::Vector2d(w, h)};
}

/// The lowest x and y of the aligned grid maps' corners in the merged frame: vertices outside
/// every map go in rows below it (they have no position), not over a (turned) map.
Eigen::Vector2d lowerLeft(const std::vector<GridImage>& grids,
                          const std::map<std::string, Pose2>& poses)
{
  Eigen::Vector2d corner = Eigen::Vector2d::Zero();
  bool first = true;
  for (const GridImage& grid : grids)
  {
    if (!poses.count(grid.name)) continue;  // not in the merged frame
    for (const Eigen::Vector2d& at : corners(grid))
    {
      const Eigen::Vector2d c = poseOf(poses, grid.name).apply(at);
      corner = first ? c : Eigen::Vector2d(corner.cwiseMin(c));
      first = false;
    }
  }
  return corner;
}

struct MarkerFactory
{
  std::string frame;
  ros::Time stamp;
  double scale;

  visualization_msgs::Marker operator()(const std::string& ns, int id, int type) const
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
  }
};

/// Appearance map -> vertex -> where it was drawn and in which colour: one lookup per map,
/// then by id (a string key per vertex and edge end cost more than the drawing).
using DrawnVertices =
    std::map<std::string,
             std::unordered_map<VertexId, std::pair<geometry_msgs::Point, std_msgs::ColorRGBA>>>;

/// The edges whose two ends were drawn, coloured by their ends.
void appendEdges(const MergeSnapshot& snapshot, const DrawnVertices& drawn_maps,
                 visualization_msgs::Marker& edges)
{
  for (const auto& [map, list] : snapshot.edges)
  {
    const auto found = drawn_maps.find(map);
    if (found == drawn_maps.end()) continue;
    const auto& drawn = found->second;
    for (const AppearanceEdge& e : list)
    {
      const auto a = drawn.find(e.source), b = drawn.find(e.target);
      if (a == drawn.end() || b == drawn.end()) continue;
      edges.points.push_back(a->second.first);
      edges.colors.push_back(a->second.second);
      edges.points.push_back(b->second.first);
      edges.colors.push_back(b->second.second);
    }
  }
}

/// The name of each aligned grid map as text at the centre of its grid in the merged frame
/// (ns "names", id its colour index, in its colour).
void appendNames(const std::vector<GridImage>& grids, const std::map<std::string, Pose2>& poses,
                 const std::map<std::string, int>& colour_index, const MarkerFactory& marker,
                 visualization_msgs::MarkerArray& array)
{
  for (const GridImage& grid : grids)
  {
    const auto index = colour_index.find(grid.name);
    if (!poses.count(grid.name) || index == colour_index.end()) continue;
    const std::array<Eigen::Vector2d, 4> c = corners(grid);
    visualization_msgs::Marker name =
        marker("names", index->second, visualization_msgs::Marker::TEXT_VIEW_FACING);
    name.pose.position = point(poseOf(poses, grid.name).apply(0.5 * (c[0] + c[3])));
    name.scale.x = name.scale.y = 0.0;  // unused by text
    name.scale.z = 8.0 * marker.scale;  // the height of a capital letter (2 m by default)
    name.color = colour(mapColour(index->second), 1.0);
    name.text = grid.name;
    array.markers.push_back(name);
  }
}

/// DELETE for every marker of `live` not in `array`; `live` becomes what `array` holds.
void deleteGone(visualization_msgs::MarkerArray& array, const MarkerFactory& marker,
                std::set<std::pair<std::string, int>>& live)
{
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
}
}  // namespace

visualization_msgs::MarkerArray toMarkers(const MergeSnapshot& snapshot,
                                          const std::vector<GridImage>& grids,
                                          const std::map<std::string, Pose2>& poses,
                                          const std::string& frame, double scale,
                                          const ros::Time& stamp,
                                          std::set<std::pair<std::string, int>>& live)
{
  std::map<std::string, int> colour_index = colourIndices(snapshot, poses);
  const Eigen::Vector2d corner = lowerLeft(grids, poses);
  const MarkerFactory marker{frame, stamp, scale};
  std::map<int, visualization_msgs::Marker> vertices;
  visualization_msgs::Marker outside =
      marker("outside", 0, visualization_msgs::Marker::SPHERE_LIST);
  visualization_msgs::Marker edges = marker("edges", 0, visualization_msgs::Marker::LINE_LIST);
  edges.scale.x = scale / 4.0;
  DrawnVertices drawn;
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
      // A grid map not aligned with the merged frame keeps its vertices in its own frame
      // (shown where tf knows it), and its edges are not drawn across frames.
      const bool aligned = poses.count(p.grid_map) > 0;
      if (!aligned) it->second.header.frame_id = frameOf(grids, p.grid_map);
      const geometry_msgs::Point at =
          point(aligned ? poses.at(p.grid_map).apply(p.position) : p.position);
      const std_msgs::ColorRGBA c = colour(mapColour(index), p.overlap_confidence);
      it->second.points.push_back(at);
      it->second.colors.push_back(c);
      if (aligned) drawn[p.appearance_map][p.id] = {at, c};
    }
    else if (decided)
    {
      const std::size_t k = outside.points.size();
      outside.points.push_back(
          point({corner.x() + 0.5 * (k % 40), corner.y() - 1.0 - 0.5 * (k / 40)}));
      outside.colors.push_back(colour(outsideColour(), p.overlap_confidence));
    }
  }
  appendEdges(snapshot, drawn, edges);

  visualization_msgs::MarkerArray array;
  for (auto& [index, m] : vertices) array.markers.push_back(m);
  if (!outside.points.empty()) array.markers.push_back(outside);
  if (!edges.points.empty()) array.markers.push_back(edges);
  appendNames(grids, poses, colour_index, marker, array);
  deleteGone(array, marker, live);
  return array;
}

}  // namespace wifi_map_merge::merger
