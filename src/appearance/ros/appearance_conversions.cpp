// The node's message conversions: pure functions, tested without a node.
#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/utils.h>

#include <algorithm>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "wifi_map_merge/appearance/ros/appearance_mapper.h"

namespace wifi_map_merge
{
namespace appearance
{
namespace
{
bool isColour(const std::string& encoding)
{
  namespace enc = sensor_msgs::image_encodings;
  return encoding == enc::BGR8 || encoding == enc::RGB8 || encoding == enc::BGRA8 ||
         encoding == enc::RGBA8;
}
}  // namespace

void checkImageMessage(const sensor_msgs::Image& image)
{
  namespace enc = sensor_msgs::image_encodings;
  if (image.width == 0 || image.height == 0 || image.data.empty())
    throw AppearanceInputError("empty image");
  if (image.encoding != enc::MONO8 && !isColour(image.encoding))
    throw AppearanceInputError("unsupported encoding '" + image.encoding +
                               "' (need mono8, bgr8, rgb8, bgra8 or rgba8)");
  if (image.step < image.width * enc::numChannels(image.encoding) ||
      image.data.size() < static_cast<std::size_t>(image.step) * image.height)
    throw AppearanceInputError("image data shorter than height x step");
}

cv::Mat toCvImage(const sensor_msgs::Image& image)
{
  namespace enc = sensor_msgs::image_encodings;
  checkImageMessage(image);
  try
  {
    return cv_bridge::toCvCopy(image, isColour(image.encoding) ? enc::BGR8 : enc::MONO8)->image;
  }
  catch (const cv_bridge::Exception& error)
  {
    throw AppearanceInputError(std::string("cv_bridge: ") + error.what());
  }
}

cv::Mat toCvImage(const sensor_msgs::CompressedImage& image)
{
  if (image.data.empty()) throw AppearanceInputError("empty compressed image");
  // 8-bit grey stays grey, anything else becomes BGR, as for a raw image.
  cv::Mat decoded = cv::imdecode(image.data, cv::IMREAD_ANYCOLOR);
  if (decoded.empty())
    throw AppearanceInputError("compressed image (format '" + image.format + "', " +
                               std::to_string(image.data.size()) + " bytes) does not decode");
  return decoded;
}

WifiScanSample toWifiScanSample(const wifi_map_merge::WifiScan& scan)
{
  WifiScanSample sample;
  sample.stamp = scan.header.stamp.toSec();
  for (const auto& access_point : scan.access_points)
    sample.readings.push_back(WifiReading{access_point.bssid, access_point.rssi});
  return sample;
}

Pose2D toPose2D(const geometry_msgs::Transform& transform)
{
  return Pose2D{transform.translation.x, transform.translation.y, tf2::getYaw(transform.rotation)};
}

std::vector<unsigned char> thumbnailOf(const cv::Mat& image, int width)
{
  std::vector<unsigned char> jpeg;
  if (width <= 0 || image.empty()) return jpeg;
  cv::Mat small;
  const double scale = std::min(1.0, static_cast<double>(width) / image.cols);
  cv::resize(image, small, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::imencode(".jpg", small, jpeg, {cv::IMWRITE_JPEG_QUALITY, 70});
  return jpeg;
}
VertexPlacements toPlacementsMessage(const std::vector<VertexPlacement>& placements,
                                     const std::string& appearance_map, const std::string& merger,
                                     std::int64_t result_id,
                                     const std::map<std::string, std::string>& grid_map_frames,
                                     const ros::Time& stamp)
{
  VertexPlacements message;
  message.header.stamp = stamp;
  message.appearance_map = appearance_map;
  message.merger = merger;
  message.result_id = result_id;
  for (const VertexPlacement& p : placements)
  {
    message.vertex_ids.push_back(p.id);
    message.grid_maps.push_back(p.grid_map);
    const auto frame = grid_map_frames.find(p.grid_map);
    message.frames.push_back(!p.placed()                      ? ""
                             : frame == grid_map_frames.end() ? p.grid_map
                                                              : frame->second);
    geometry_msgs::Point point;
    point.x = p.placed() ? p.position.x() : 0.0;
    point.y = p.placed() ? p.position.y() : 0.0;
    message.positions.push_back(point);
    message.confidences.push_back(p.overlap_confidence);
    message.sigmas.push_back(p.position_sigma);
  }
  return message;
}

geometry_msgs::PoseArray toPoseArray(const VertexPlacements& placements)
{
  std::map<std::string, std::size_t> per_map;
  for (const std::string& map : placements.grid_maps)
    if (!map.empty()) ++per_map[map];
  geometry_msgs::PoseArray poses;
  poses.header.stamp = placements.header.stamp;
  if (per_map.empty()) return poses;
  const auto most =
      std::max_element(per_map.begin(), per_map.end(),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
  for (std::size_t i = 0; i < placements.grid_maps.size(); ++i)
  {
    if (placements.grid_maps[i] != most->first) continue;
    poses.header.frame_id = placements.frames[i];
    geometry_msgs::Pose pose;
    pose.position = placements.positions[i];
    pose.orientation.w = 1.0;
    poses.poses.push_back(pose);
  }
  return poses;
}

visualization_msgs::MarkerArray toPlacementMarkers(const VertexPlacements& placements, double scale)
{
  visualization_msgs::MarkerArray markers;
  visualization_msgs::Marker clear;
  clear.action = visualization_msgs::Marker::DELETEALL;
  markers.markers.push_back(clear);
  std::map<std::string, std::size_t> index;  // grid map -> its marker
  for (std::size_t i = 0; i < placements.grid_maps.size(); ++i)
  {
    const std::string& map = placements.grid_maps[i];
    if (map.empty()) continue;
    auto found = index.find(map);
    if (found == index.end())
    {
      visualization_msgs::Marker spheres;
      spheres.header.frame_id = placements.frames[i];
      spheres.header.stamp = placements.header.stamp;
      spheres.ns = "placements " + map;
      spheres.type = visualization_msgs::Marker::SPHERE_LIST;
      spheres.action = visualization_msgs::Marker::ADD;
      spheres.pose.orientation.w = 1.0;
      spheres.scale.x = spheres.scale.y = spheres.scale.z = scale;
      found = index.emplace(map, markers.markers.size()).first;
      markers.markers.push_back(spheres);
    }
    visualization_msgs::Marker& spheres = markers.markers[found->second];
    spheres.points.push_back(placements.positions[i]);
    std_msgs::ColorRGBA colour;
    const double confidence = std::clamp(placements.confidences[i], 0.0, 1.0);
    colour.r = 1.0f;
    colour.g = static_cast<float>(0.3 + 0.5 * confidence);
    colour.b = 0.0f;
    colour.a = static_cast<float>(0.4 + 0.6 * confidence);
    spheres.colors.push_back(colour);
  }
  return markers;
}

std::string mergerSilenceWarning(double silent_seconds, double threshold,
                                 std::uint64_t vertices_sent, std::uint64_t merger_messages,
                                 const std::string& lcm_url, const std::string& channel_prefix)
{
  if (threshold <= 0.0 || vertices_sent == 0 || merger_messages > 0 || silent_seconds < threshold)
    return "";
  return "no merger answered in " + std::to_string(static_cast<long long>(silent_seconds)) +
         " s: " + std::to_string(vertices_sent) + " vertices sent on LCM " + lcm_url +
         " (channels " + channel_prefix +
         "WMM_*), no result and no resend request back. Check that the merger runs with the same "
         "lcm_url (ttl=1 or more across hosts), channel prefix and team key, and the multicast "
         "route (docs/lcm.md); a merger without any grid map sends no result yet";
}

}  // namespace appearance
}  // namespace wifi_map_merge
