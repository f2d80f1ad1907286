// The merger's services: merge_now waits for a full merge, save_map writes the merged map.
#include <filesystem>
#include <set>
#include <sstream>

#include "merger_helpers.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/merger/merger_ros.h"

namespace wifi_map_merge::merger
{
bool MergerRos::onMergeNow(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response)
{
  camera_streams_->flush();  // every vertex received so far, journaled and in the engine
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
  camera_streams_->flush();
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
  std::vector<MapTransform> transforms;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    for (const auto& [name, grid] : grids_) grids.push_back(grid);
    transforms = alignment_.transforms();
  }
  const std::map<std::string, Pose2> poses = alignedPoses();
  const GridImage merged = composedGrid();
  std::filesystem::create_directories(directory);
  for (const GridImage& grid : grids) writeMapServerFiles(grid, directory + "/grid_" + grid.name);
  if (merged.width > 0) writeMapServerFiles(merged, directory, "merged_map");
  writeMergedCsv(snapshot->placements, directory + "/merged.csv", snapshot->edges.size() > 1);
  writeGraphMl(snapshot->placements, snapshot->edges, directory + "/merged.graphml");
  writeTransformsCsv(transforms, directory + "/transforms.csv");
  // The picture is the merged frame: the composed grid and the vertices of aligned maps.
  std::vector<VertexPlacement> drawable;
  std::set<std::string> unaligned;
  for (const VertexPlacement& p : snapshot->placements)
  {
    if (p.placed() && !poses.count(p.grid_map))
      unaligned.insert(p.grid_map);
    else
      drawable.push_back(p);
  }
  renderMergedPng(merged.width > 0 ? std::vector<GridImage>{merged} : std::vector<GridImage>{},
                  poses, drawable, snapshot->edges, directory + "/merged.png");
  std::size_t placed = 0;
  for (const VertexPlacement& p : snapshot->placements) placed += p.placed() ? 1 : 0;
  std::string text = "wrote " + directory + ": merged.csv (" +
                     std::to_string(snapshot->placements.size()) + " vertices, " +
                     std::to_string(placed) +
                     " placed), merged.graphml, transforms.csv, merged.png, " +
                     std::to_string(grids.size()) + " grid maps (grid_<name>/map.yaml, map.pgm)" +
                     (merged.width > 0 ? ", merged_map.yaml, merged_map.pgm" : "");
  if (!unaligned.empty())
    text += "; not in merged.png (their grid maps are not aligned): vertices of " +
            joined(std::vector<std::string>(unaligned.begin(), unaligned.end()));
  return text;
}

bool MergerRos::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response)
{
  const std::size_t vertices = camera_streams_->vertices();
  try
  {
    camera_streams_->reset();
    response.success = true;
    response.message = "journal " + params_.journal_path + " emptied; " + std::to_string(vertices) +
                       " camera vertices forgotten";
    ROS_INFO("merger: reset: %s", response.message.c_str());
  }
  catch (const std::exception& error)
  {
    response.success = false;
    response.message = error.what();
    ROS_ERROR("merger: reset: %s", response.message.c_str());
  }
  return true;
}

}  // namespace wifi_map_merge::merger
