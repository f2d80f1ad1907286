// AppearanceMapperOptions::read: every ~parameter of the camera robot's node read with the
// strict readParameter and checked in one place; a bad one is an std::invalid_argument naming it.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "wifi_map_merge/appearance/ros/appearance_mapper.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/ros_parameter.h"

namespace wifi_map_merge
{
namespace appearance
{
namespace
{
template <typename T>
void readInto(const ros::NodeHandle& nh, const std::string& name, T& value)
{
  value = readParameter(nh, name, value);
}

void requireNonEmpty(const std::string& value, const std::string& name)
{
  if (value.empty()) throw std::invalid_argument("parameter ~" + name + " must not be empty");
}

/// ~grid_map_frames: a list of "map_name=frame".
std::map<std::string, std::string> readGridMapFrames(const ros::NodeHandle& nh)
{
  std::vector<std::string> entries;
  if (nh.hasParam("grid_map_frames") && !nh.getParam("grid_map_frames", entries))
    throw std::invalid_argument(
        "parameter ~grid_map_frames must be a list of strings 'map_name=frame'");
  std::map<std::string, std::string> frames;
  for (const std::string& entry : entries)
  {
    const std::size_t equals = entry.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == entry.size())
      throw std::invalid_argument("parameter ~grid_map_frames: entry '" + entry +
                                  "' is not 'map_name=frame'");
    if (!frames.emplace(entry.substr(0, equals), entry.substr(equals + 1)).second)
      throw std::invalid_argument("parameter ~grid_map_frames: map '" + entry.substr(0, equals) +
                                  "' is listed twice");
  }
  return frames;
}

/// The LCM link's parameters, once ~map_name is checked (~lcm_robot_id defaults to it).
void readLinkParameters(const ros::NodeHandle& nh, AppearanceMapperOptions& p)
{
  readInto(nh, "lcm_url", p.lcm_url);
  readInto(nh, "lcm_robot_id", p.lcm_robot_id);
  readInto(nh, "lcm_channel_prefix", p.lcm_channel_prefix);
  readInto(nh, "lcm_key_file", p.lcm_key_file);
  readInto(nh, "lcm_thumbnail_width", p.lcm_thumbnail_width);
  readInto(nh, "merger_silence_warning", p.merger_silence_warning);
  readInto(nh, "placement_marker_scale", p.placement_marker_scale);
  p.grid_map_frames = readGridMapFrames(nh);
  if (p.lcm_robot_id.empty()) p.lcm_robot_id = p.map_name;
  if (!isValidMapName(p.lcm_robot_id))
    throw std::invalid_argument("parameter ~lcm_robot_id must match [a-z0-9_]+, got '" +
                                p.lcm_robot_id + "'");
  if (p.lcm_thumbnail_width < 0 || p.lcm_thumbnail_width > 640)
    throw std::invalid_argument("parameter ~lcm_thumbnail_width must be in [0, 640] pixels, got " +
                                std::to_string(p.lcm_thumbnail_width));
  if (!(p.merger_silence_warning >= 0.0))
    throw std::invalid_argument("parameter ~merger_silence_warning must be >= 0 seconds");
  if (!(p.placement_marker_scale > 0.0))
    throw std::invalid_argument("parameter ~placement_marker_scale must be > 0 metres");
#ifndef WMM_APPEARANCE_WITH_LCM
  if (!p.lcm_url.empty())
    throw std::invalid_argument(
        "parameter ~lcm_url is set but this build has no LCM support "
        "(build with the lcm component: WMM_COMPONENTS)");
#endif
}
}  // namespace

AppearanceMapperOptions AppearanceMapperOptions::read(const ros::NodeHandle& nh)
{
  AppearanceMapperOptions p;
  readInto(nh, "image_topic", p.image_topic);
  readInto(nh, "image_transport", p.image_transport);
  readInto(nh, "wifi_topic", p.wifi_topic);
  readInto(nh, "map_name", p.map_name);
  readInto(nh, "output_directory", p.output_directory);
  readInto(nh, "save_on_shutdown", p.save_on_shutdown);
  readInto(nh, "odom_frame", p.odom_frame);
  readInto(nh, "base_frame", p.base_frame);
  readInto(nh, "keyframe_distance", p.keyframes.distance);
  readInto(nh, "keyframe_angle", p.keyframes.angle);
  readInto(nh, "keyframe_interval", p.keyframes.interval);
  readInto(nh, "queue_size", p.queue_size);
  readInto(nh, "status_period", p.status_period);

  AppearanceOptions& b = p.builder;
  readInto(nh, "similarity_threshold", b.similarity_threshold);
  readInto(nh, "candidates", b.candidates);
  readInto(nh, "max_candidates", b.max_candidates);
  readInto(nh, "recent_candidates", b.recent_candidates);
  readInto(nh, "max_wifi_gap", b.max_wifi_gap);
  readInto(nh, "image_format", b.image_format);
  readInto(nh, "max_features", b.features.max_features);
  readInto(nh, "contrast_threshold", b.features.contrast_threshold);
  readInto(nh, "ratio", b.features.ratio);
  readInto(nh, "ransac_threshold", b.features.ransac_threshold);
  readInto(nh, "ransac_confidence", b.features.ransac_confidence);
  b.features.model = parseGeometricModel(
      readParameter<std::string>(nh, "geometric_model", "fundamental"), "~geometric_model");
  b.selection = parseCandidateSelection(
      readParameter<std::string>(nh, "candidate_selection", "vocabulary"), "~candidate_selection");
  readInto(nh, "vocabulary_branching", b.vocabulary.branching);
  readInto(nh, "vocabulary_depth", b.vocabulary.depth);
  readInto(nh, "vocabulary_kmeans_iterations", b.vocabulary.kmeans_iterations);
  readInto(nh, "vocabulary_training_images", b.vocabulary.training_images);
  readInto(nh, "vocabulary_max_training_images", b.vocabulary.max_training_images);

  requireNonEmpty(p.image_topic, "image_topic");
  requireNonEmpty(p.wifi_topic, "wifi_topic");
  if (p.image_transport != "raw" && p.image_transport != "compressed")
    throw std::invalid_argument("parameter ~image_transport must be raw or compressed, got '" +
                                p.image_transport + "'");
  if (!isValidMapName(p.map_name))
    throw std::invalid_argument("parameter ~map_name must match [a-z0-9_]+, got '" + p.map_name +
                                "'");
  if (!p.odom_frame.empty()) requireNonEmpty(p.base_frame, "base_frame");
  if (p.queue_size < 1)
    throw std::invalid_argument("parameter ~queue_size must be >= 1, got " +
                                std::to_string(p.queue_size));
  if (!(p.status_period > 0.0))
    throw std::invalid_argument("parameter ~status_period must be > 0 seconds");
  readLinkParameters(nh, p);
  validate(p.keyframes, "~keyframe_");
  validate(p.builder, "~");
  return p;
}

std::string AppearanceMapperOptions::outputDirectory() const
{
  return output_directory.empty() ? "appearance_" + map_name : output_directory;
}

std::string AppearanceMapperOptions::imageTopic() const
{
  return image_transport == "compressed" ? image_topic + "/compressed" : image_topic;
}
}  // namespace appearance
}  // namespace wifi_map_merge
