// buildFromBag: a rosbag through the appearance_mapper node's steps (see appearance_bag.h).
#include "wifi_map_merge/appearance/ros/appearance_bag.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "wifi_map_merge/appearance/keyframe_selector.h"

namespace wifi_map_merge
{
namespace appearance
{
namespace
{
/// A bag records absolute names (/camera/image_raw); the options may name them relatively.
bool sameTopic(const std::string& topic, const std::string& wanted)
{
  return topic == wanted || topic == "/" + wanted;
}

std::string topicsOf(rosbag::View& view)
{
  std::string topics;
  for (const auto* connection : view.getConnections())
    topics += " " + connection->topic + " (" + connection->datatype + ")";
  return topics.empty() ? " no message" : topics;
}

class BagReader
{
 public:
  /// `duration`: the bag's, so that the whole /tf fits in the buffer.
  BagReader(const std::string& bag_path, const AppearanceMapperOptions& parameters,
            AppearanceGraphBuilder& builder, const std::function<void(const std::string&)>& warn,
            const ros::Duration& duration)
      : bag_path_(bag_path),
        parameters_(parameters),
        builder_(builder),
        warn_(warn),
        selector_(parameters.keyframes),
        tf_(std::max(duration + ros::Duration(10.0), ros::Duration(3600.0)))
  {
  }

  /// The bag's /tf and /tf_static, before any image: each image's pose is then interpolated
  /// at its stamp, whichever of the image and the next transform the bag holds first.
  void loadTf(rosbag::Bag& bag);
  void read(const rosbag::MessageInstance& message);
  const BagCounters& counters() const { return counters_; }

 private:
  void addTf(const rosbag::MessageInstance& message, bool is_static);
  void image(const rosbag::MessageInstance& message);
  void scan(const rosbag::MessageInstance& message);
  std::optional<Pose2D> poseAt(const ros::Time& stamp) const;
  void reject(const std::string& topic, double stamp, const std::string& reason);

  const std::string& bag_path_;
  const AppearanceMapperOptions& parameters_;
  AppearanceGraphBuilder& builder_;
  const std::function<void(const std::string&)>& warn_;
  KeyframeSelector selector_;
  tf2::BufferCore tf_;
  double last_image_stamp_ = -1e300;
  BagCounters counters_;
};

void BagReader::read(const rosbag::MessageInstance& message)
{
  const std::string& topic = message.getTopic();
  if (sameTopic(topic, parameters_.imageTopic()))
    image(message);
  else if (sameTopic(topic, parameters_.wifi_topic))
    scan(message);
}

void BagReader::loadTf(rosbag::Bag& bag)
{
  if (parameters_.odom_frame.empty()) return;
  rosbag::View view(bag, rosbag::TopicQuery({"/tf", "tf", "/tf_static", "tf_static"}));
  for (const rosbag::MessageInstance& message : view)
    addTf(message, sameTopic(message.getTopic(), "tf_static"));
}

void BagReader::addTf(const rosbag::MessageInstance& message, bool is_static)
{
  const auto transforms = message.instantiate<tf2_msgs::TFMessage>();
  if (!transforms) return;
  for (const auto& transform : transforms->transforms)
    tf_.setTransform(transform, "bag", is_static);  // a bad one is refused by tf2, not fatal
}

std::optional<Pose2D> BagReader::poseAt(const ros::Time& stamp) const
{
  if (parameters_.odom_frame.empty()) return std::nullopt;
  try
  {
    return toPose2D(
        tf_.lookupTransform(parameters_.odom_frame, parameters_.base_frame, stamp).transform);
  }
  catch (const tf2::TransformException&)
  {
  }
  // After the last transform, the latest known (as the node); before the first, none yet.
  try
  {
    const auto latest =
        tf_.lookupTransform(parameters_.odom_frame, parameters_.base_frame, ros::Time(0));
    if (stamp >= latest.header.stamp) return toPose2D(latest.transform);
  }
  catch (const tf2::TransformException&)
  {
  }
  return std::nullopt;
}

void BagReader::image(const rosbag::MessageInstance& message)
{
  ++counters_.images;
  const auto raw = message.instantiate<sensor_msgs::Image>();
  const auto compressed = raw ? nullptr : message.instantiate<sensor_msgs::CompressedImage>();
  const ros::Time when = raw          ? raw->header.stamp
                         : compressed ? compressed->header.stamp
                                      : ros::Time();
  try
  {
    if (!raw && !compressed)
      throw AppearanceInputError("a " + message.getDataType() +
                                 ", not a sensor_msgs/Image or sensor_msgs/CompressedImage");
    cv::Mat decoded;  // the node's order: check, time order, odometry, keyframe, then pixels
    if (raw)
      checkImageMessage(*raw);
    else
      decoded = toCvImage(*compressed);
    const double stamp = when.toSec();
    if (stamp < last_image_stamp_)
      throw AppearanceInputError("time going backwards: previous image was at " +
                                 std::to_string(last_image_stamp_));
    last_image_stamp_ = stamp;
    if (!selector_.offer(stamp, poseAt(when))) return;
    ++counters_.keyframes;
    builder_.addImage(stamp, raw ? toCvImage(*raw) : decoded);
  }
  catch (const AppearanceInputError& error)
  {
    reject(message.getTopic(), when.toSec(), error.what());
  }
}

void BagReader::scan(const rosbag::MessageInstance& message)
{
  ++counters_.scans;
  const auto scan = message.instantiate<wifi_map_merge::WifiScan>();
  if (!scan)
    return reject(message.getTopic(), message.getTime().toSec(),
                  "a " + message.getDataType() + ", not a wifi_map_merge/WifiScan");
  try
  {
    builder_.addWifiScan(toWifiScanSample(*scan));
  }
  catch (const AppearanceInputError& error)
  {
    reject(message.getTopic(), scan->header.stamp.toSec(), error.what());
  }
}

void BagReader::reject(const std::string& topic, double stamp, const std::string& reason)
{
  ++counters_.rejected;
  warn_(bag_path_ + ": " + topic + " at " + std::to_string(stamp) + " rejected: " + reason);
}
}  // namespace

BagCounters buildFromBag(const std::string& bag_path, const AppearanceMapperOptions& parameters,
                         AppearanceGraphBuilder& builder,
                         const std::function<void(const std::string&)>& warn)
{
  rosbag::Bag bag;
  try
  {
    bag.open(bag_path, rosbag::bagmode::Read);
  }
  catch (const rosbag::BagException& error)
  {
    throw std::runtime_error(bag_path + ": cannot read the bag: " + error.what());
  }
  rosbag::View view(bag);
  BagReader reader(bag_path, parameters, builder, warn, view.getEndTime() - view.getBeginTime());
  reader.loadTf(bag);
  for (const rosbag::MessageInstance& message : view) reader.read(message);
  const BagCounters& counters = reader.counters();
  if (counters.images == 0)
    throw std::runtime_error(bag_path + ": no image on topic '" + parameters.imageTopic() +
                             "' (use --image-topic, or --image-transport compressed for " +
                             parameters.image_topic +
                             "/compressed); the bag has:" + topicsOf(view));
  if (counters.scans == 0)
    throw std::runtime_error(bag_path + ": no wifi_map_merge/WifiScan on topic '" +
                             parameters.wifi_topic +
                             "' (use --wifi-topic); the bag has:" + topicsOf(view));
  builder.finish();
  return counters;
}

}  // namespace appearance
}  // namespace wifi_map_merge
