// The node's message conversions: pure functions, tested without a node.
#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/utils.h>

#include <algorithm>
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
}  // namespace appearance
}  // namespace wifi_map_merge
