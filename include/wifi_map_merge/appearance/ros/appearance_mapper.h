// ROS glue of the camera robot's appearance-graph builder: the one class behind the node
// `appearance_mapper` and the nodelet `wifi_map_merge/AppearanceMapperNodelet`.
//
// Subscribes   camera/image_raw (sensor_msgs/Image, parameter ~image_topic), or with
//              ~image_transport "compressed" <image_topic>/compressed (sensor_msgs/
//              CompressedImage), as an image_transport subscriber would; wifi
//              (wifi_map_merge/WifiScan, ~wifi_topic); tf odom_frame -> base_frame (optional).
// Publishes    ~status (diagnostic_msgs/DiagnosticStatus, latched), ~graph_markers
//              (visualization_msgs/MarkerArray: vertices at their keyframe odometry pose);
//              with LCM, the merge results that come back: ~placements
//              (wifi_map_merge/VertexPlacements), ~placement_poses (geometry_msgs/PoseArray)
//              and ~placement_markers (visualization_msgs/MarkerArray), all latched.
// Services     ~save (wifi_map_merge/SaveMap): writes appearance_<map_name>/.
// LCM          with ~lcm_url set (and the lcm component built), every settled vertex is also
//              published on WMM_VERTEX by a VertexSender (docs/lcm.md), with a small thumbnail.
// Callbacks only convert and queue; a worker thread runs the builder. See docs/appearance.md.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/Transform.h>
#include <ros/ros.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "wifi_map_merge/SaveMap.h"
#include "wifi_map_merge/VertexPlacements.h"
#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/appearance/graph_builder.h"
#include "wifi_map_merge/appearance/keyframe_selector.h"

namespace wifi_map_merge
{
namespace appearance
{
struct AppearanceMapperOptions
{
  std::string image_topic = "camera/image_raw";
  std::string image_transport = "raw";  ///< "raw" or "compressed" (<image_topic>/compressed)
  std::string wifi_topic = "wifi";
  std::string map_name = "camera";
  std::string output_directory;  ///< empty: appearance_<map_name> in the working directory
  bool save_on_shutdown = true;
  std::string odom_frame = "odom";  ///< empty: no odometry, keyframes by interval only
  std::string base_frame = "base_link";
  KeyframeOptions keyframes;
  int queue_size = 20;         ///< keyframes waiting for the worker before the oldest is dropped
  double status_period = 1.0;  ///< seconds between ~status / ~graph_markers while busy
  AppearanceOptions builder;
  std::string lcm_url;             ///< empty: no LCM; e.g. udpm://239.255.76.67:7667?ttl=1
  std::string lcm_robot_id;        ///< empty: map_name
  std::string lcm_channel_prefix;  ///< prepended to WMM_VERTEX, WMM_HEARTBEAT, ...
  std::string lcm_key_file;        ///< team key for HMAC-SHA256; empty: no authentication
  int lcm_thumbnail_width = 160;   ///< pixels of the JPEG thumbnail sent; 0: none
  /// Seconds after the first vertex sent without any result or resend request from a merger
  /// before a (throttled) warning; 0: off.
  double merger_silence_warning = 30.0;
  /// tf frame of each grid map the merger names in its results (~grid_map_frames, a list of
  /// "map_name=frame"); a map not listed is taken as its own frame.
  std::map<std::string, std::string> grid_map_frames;
  double placement_marker_scale = 0.25;  ///< metres

  /// Reads and validates every ~parameter; throws std::invalid_argument naming the one to fix.
  static AppearanceMapperOptions read(const ros::NodeHandle& private_nh);
  std::string outputDirectory() const;
  /// The topic images come on: image_topic, or image_topic/compressed.
  std::string imageTopic() const;
};

/// Conversions (free functions, no state). Throw AppearanceInputError on bad input.
/// Accepts 8-bit mono, BGR, RGB, BGRA, RGBA with consistent sizes.
void checkImageMessage(const sensor_msgs::Image& image);
/// The image as a BGR or grey cv::Mat (a copy).
cv::Mat toCvImage(const sensor_msgs::Image& image);
/// The decoded image (cv::imdecode: JPEG, PNG, ...) as BGR or grey; data that does not decode
/// is an AppearanceInputError naming the message's format.
cv::Mat toCvImage(const sensor_msgs::CompressedImage& image);
WifiScanSample toWifiScanSample(const wifi_map_merge::WifiScan& scan);
Pose2D toPose2D(const geometry_msgs::Transform& transform);
/// A small JPEG of the keyframe for the LCM vertex (the merger may show it); empty when
/// `width` is 0 or the image empty.
std::vector<unsigned char> thumbnailOf(const cv::Mat& image, int width);

/// One merge result as ~placements: one entry per placement, frames from `grid_map_frames`.
VertexPlacements toPlacementsMessage(const std::vector<VertexPlacement>& placements,
                                     const std::string& appearance_map, const std::string& merger,
                                     std::int64_t result_id,
                                     const std::map<std::string, std::string>& grid_map_frames,
                                     const ros::Time& stamp);
/// The placed vertices of the grid map that holds most of them (one PoseArray has one
/// frame; ties: the first name), in its frame; no pose when none is placed.
geometry_msgs::PoseArray toPoseArray(const VertexPlacements& placements);
/// For rviz: DELETEALL, then per grid map a sphere list of its placed vertices in its frame
/// (ns "placements <map>"), darker where the confidence is lower.
visualization_msgs::MarkerArray toPlacementMarkers(const VertexPlacements& placements,
                                                   double scale);
/// What the camera robot warns when no merger answered `silent_seconds` after its first
/// vertex went out; empty before `threshold` s, when `threshold` is 0 (off), before any
/// vertex was sent, or once a merger's result or resend request arrived.
std::string mergerSilenceWarning(double silent_seconds, double threshold,
                                 std::uint64_t vertices_sent, std::uint64_t merger_messages,
                                 const std::string& lcm_url, const std::string& channel_prefix);

class AppearanceMapper
{
 public:
  /// Runs on the worker thread, once per vertex in id order, with its edges to earlier
  /// vertices (the LCM sender connects here). Must not call back into the mapper's save().
  using VertexHook = AppearanceGraphBuilder::VertexCallback;

  /// Throws std::invalid_argument naming a ~parameter that is wrong.
  AppearanceMapper(ros::NodeHandle nh, ros::NodeHandle private_nh);
  ~AppearanceMapper();
  AppearanceMapper(const AppearanceMapper&) = delete;
  AppearanceMapper& operator=(const AppearanceMapper&) = delete;

  void addVertexHook(VertexHook hook);
  /// Unsubscribes, processes what is queued, settles the last vertices, saves when
  /// ~save_on_shutdown. Idempotent; also run by the destructor.
  void shutdown();
  /// Writes the settled vertices to `directory` (empty: the default); false with a reason.
  bool save(const std::string& directory, std::string* message);

 private:
  struct LcmUplink;  // src/appearance/ros/lcm_uplink.h: no LCM header here
  struct Event
  {
    double stamp = 0.0;
    cv::Mat image;  ///< empty for a WiFi scan
    WifiScanSample scan;
    std::optional<Pose2D> pose;
  };

  void imageCallback(const sensor_msgs::ImageConstPtr& message);
  void compressedImageCallback(const sensor_msgs::CompressedImageConstPtr& message);
  /// Both image callbacks: `check` throws AppearanceInputError on a bad image (before the
  /// selector: a bad image must not take a keyframe), `convert` gives a keyframe's pixels.
  void offerImage(const ros::Time& stamp, const std::function<void()>& check,
                  const std::function<cv::Mat()>& convert);
  void wifiCallback(const wifi_map_merge::WifiScanConstPtr& message);
  bool saveService(wifi_map_merge::SaveMap::Request& request,
                   wifi_map_merge::SaveMap::Response& response);
  std::optional<Pose2D> poseAt(const ros::Time& stamp) const;
  void push(Event event);
  void workerLoop();
  void process(Event& event);
  void deliverSettled();
  void publish();
  diagnostic_msgs::DiagnosticStatus status() const;

  AppearanceMapperOptions parameters_;
  ros::NodeHandle nh_, private_nh_;
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  ros::Subscriber image_subscriber_, wifi_subscriber_;
  ros::Publisher status_publisher_, marker_publisher_;
  ros::ServiceServer save_server_;

  std::mutex selector_mutex_;  ///< image callbacks may run concurrently in a nodelet manager
  KeyframeSelector selector_;
  double last_image_stamp_ = -1e300;

  mutable std::mutex queue_mutex_;
  std::condition_variable queue_changed_;
  std::deque<Event> queue_;
  bool stopping_ = false;

  mutable std::mutex builder_mutex_;
  AppearanceGraphBuilder builder_;
  std::map<VertexId, Pose2D> vertex_poses_;
  std::vector<VertexHook> hooks_;
  std::vector<NewVertex> settled_batch_;  ///< filled by the builder, emptied by the worker
  std::map<VertexId, std::vector<unsigned char>> thumbnails_;  ///< JPEGs until sent on LCM
  std::unique_ptr<LcmUplink> uplink_;

  std::atomic<std::size_t> images_received_{0}, keyframes_{0}, dropped_{0}, rejected_{0};
  std::string last_rejection_;
  std::thread worker_;
  std::once_flag shutdown_once_;
  ros::WallTime last_publish_;
};

}  // namespace appearance
}  // namespace wifi_map_merge
