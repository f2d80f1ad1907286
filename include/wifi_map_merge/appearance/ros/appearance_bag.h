// The appearance graph of a rosbag (`wmm appearance --bag`): the messages the appearance_mapper
// node would have received, fed in the bag's order through the node's steps: image check, time
// order, odometry from the bag's /tf interpolated at the image's stamp (the whole /tf is loaded
// first), keyframe selection, then the same AppearanceGraphBuilder; so replaying the bag to the
// node and reading it here give the same graph. Images: sensor_msgs/Image or
// sensor_msgs/CompressedImage (cv::imdecode), by each message's type, on
// AppearanceMapperOptions::imageTopic(); WiFi: wifi_map_merge/WifiScan.
#pragma once

#include <functional>
#include <string>

#include "wifi_map_merge/appearance/graph_builder.h"
#include "wifi_map_merge/appearance/ros/appearance_mapper.h"

namespace wifi_map_merge
{
namespace appearance
{
struct BagCounters
{
  std::size_t images = 0;     ///< messages on the image topic
  std::size_t keyframes = 0;  ///< images given to the builder
  std::size_t scans = 0;      ///< messages on the WiFi topic
  std::size_t rejected = 0;   ///< images and scans refused (bad, or time going backwards)
};

/// Reads `bag_path` into `builder` (then finishes it) with the topics, frames and keyframe
/// options of `parameters` (its `builder` options are the builder's own). A rejected message is
/// reported to `warn` ("<bag>: <topic> at <stamp>: <reason>"), counted and skipped, as the node
/// does. Throws std::runtime_error naming the bag when it cannot be read, and naming the topic,
/// with the bag's topics and types listed, when no image or no WiFi scan is on its topic.
BagCounters buildFromBag(const std::string& bag_path, const AppearanceMapperOptions& parameters,
                         AppearanceGraphBuilder& builder,
                         const std::function<void(const std::string&)>& warn);

}  // namespace appearance
}  // namespace wifi_map_merge
