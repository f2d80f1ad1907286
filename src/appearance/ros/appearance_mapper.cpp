#include "wifi_map_merge/appearance/ros/appearance_mapper.h"

#include <cv_bridge/cv_bridge.h>
#include <diagnostic_msgs/KeyValue.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/utils.h>
#include <visualization_msgs/MarkerArray.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/ros_parameter.h"
#ifdef WMM_APPEARANCE_WITH_LCM
#include "wifi_map_merge/lcm/auth.h"
#include "wifi_map_merge/lcm/lcm_transport.h"
#include "wifi_map_merge/lcm/vertex_sender.h"
#endif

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
}  // namespace

AppearanceMapperParameters AppearanceMapperParameters::read(const ros::NodeHandle& nh)
{
  AppearanceMapperParameters p;
  readInto(nh, "image_topic", p.image_topic);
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

  AppearanceParameters& b = p.builder;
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
  readInto(nh, "lcm_url", p.lcm_url);
  readInto(nh, "lcm_robot_id", p.lcm_robot_id);
  readInto(nh, "lcm_channel_prefix", p.lcm_channel_prefix);
  readInto(nh, "lcm_key_file", p.lcm_key_file);
  readInto(nh, "lcm_thumbnail_width", p.lcm_thumbnail_width);

  requireNonEmpty(p.image_topic, "image_topic");
  requireNonEmpty(p.wifi_topic, "wifi_topic");
  if (!isValidMapName(p.map_name))
    throw std::invalid_argument("parameter ~map_name must match [a-z0-9_]+, got '" + p.map_name +
                                "'");
  if (!p.odom_frame.empty()) requireNonEmpty(p.base_frame, "base_frame");
  if (p.queue_size < 1)
    throw std::invalid_argument("parameter ~queue_size must be >= 1, got " +
                                std::to_string(p.queue_size));
  if (!(p.status_period > 0.0))
    throw std::invalid_argument("parameter ~status_period must be > 0 seconds");
  if (p.lcm_robot_id.empty()) p.lcm_robot_id = p.map_name;
  if (!isValidMapName(p.lcm_robot_id))
    throw std::invalid_argument("parameter ~lcm_robot_id must match [a-z0-9_]+, got '" +
                                p.lcm_robot_id + "'");
  if (p.lcm_thumbnail_width < 0 || p.lcm_thumbnail_width > 640)
    throw std::invalid_argument("parameter ~lcm_thumbnail_width must be in [0, 640] pixels, got " +
                                std::to_string(p.lcm_thumbnail_width));
#ifndef WMM_APPEARANCE_WITH_LCM
  if (!p.lcm_url.empty())
    throw std::invalid_argument(
        "parameter ~lcm_url is set but this build has no LCM support "
        "(build with the lcm component: WMM_COMPONENTS)");
#endif
  validate(p.keyframes, "~keyframe_");
  validate(p.builder, "~");
  return p;
}

std::string AppearanceMapperParameters::outputDirectory() const
{
  return output_directory.empty() ? "appearance_" + map_name : output_directory;
}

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

/// The camera robot's end of the LCM link: a VertexSender on its own LCM thread (heartbeats,
/// resend answers, merge results).
struct AppearanceMapper::LcmUplink
{
#ifdef WMM_APPEARANCE_WITH_LCM
  static lcm_link::SenderOptions options(const AppearanceMapperParameters& p)
  {
    lcm_link::SenderOptions options;
    options.robot_id = p.lcm_robot_id;
    options.channels = lcm_link::Channels::withPrefix(p.lcm_channel_prefix);
    if (!p.lcm_key_file.empty())
    {
      try
      {
        options.key = lcm_link::loadTeamKey(p.lcm_key_file);
      }
      catch (const lcm_link::KeyFileError& error)
      {
        throw std::invalid_argument(std::string("parameter ~lcm_key_file: ") + error.what());
      }
    }
    options.logger = [](lcm_link::LogLevel level, const std::string& text)
    {
      if (level == lcm_link::LogLevel::kWarn || level == lcm_link::LogLevel::kError)
        ROS_WARN_STREAM_THROTTLE(5.0, "appearance_mapper: LCM " << text);
      else if (level == lcm_link::LogLevel::kInfo)
        ROS_INFO_STREAM("appearance_mapper: LCM " << text);
    };
    return options;
  }
  static std::unique_ptr<lcm_link::LcmTransport> open(const std::string& url)
  {
    try
    {
      return std::make_unique<lcm_link::LcmTransport>(url);
    }
    catch (const std::runtime_error& error)
    {
      throw std::invalid_argument(std::string("parameter ~lcm_url: ") + error.what());
    }
  }

  explicit LcmUplink(const AppearanceMapperParameters& p)
      : transport(open(p.lcm_url)),
        sender(*transport, options(p)),
        loop(*transport, [this] { sender.poll(); })
  {
    sender.onResult(
        [](const lcm_link::MergeResult& result)
        {
          std::size_t placed = 0;
          for (const VertexPlacement& placement : result.placements) placed += placement.placed();
          ROS_INFO_STREAM("appearance_mapper: merge result " << result.result_id << ": " << placed
                                                             << " of " << result.placements.size()
                                                             << " vertices placed in a grid map");
        });
  }
  void publish(const NewVertex& vertex, const std::vector<unsigned char>& thumbnail)
  {
    sender.publishVertex(vertex.vertex, vertex.edges, thumbnail);
  }
  std::string summary() const
  {
    const lcm_link::SenderCounters c = sender.counters();
    return "published " + std::to_string(c.vertices_published) + ", resent " +
           std::to_string(c.vertices_resent) + ", rejected " +
           std::to_string(c.rejected_auth + c.rejected_malformed) + ", results " +
           std::to_string(c.results_completed);
  }

  std::unique_ptr<lcm_link::LcmTransport> transport;
  lcm_link::VertexSender sender;
  lcm_link::LcmLoop loop;
#else
  explicit LcmUplink(const AppearanceMapperParameters&) {}
  void publish(const NewVertex&, const std::vector<unsigned char>&) {}
  std::string summary() const { return ""; }
#endif
};

namespace
{
/// A small JPEG of the keyframe for the LCM vertex (the merger may show it); empty when off.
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
}  // namespace

AppearanceMapper::AppearanceMapper(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : parameters_(AppearanceMapperParameters::read(private_nh)),
      nh_(nh),
      private_nh_(private_nh),
      selector_(parameters_.keyframes),
      builder_(parameters_.builder)
{
  builder_.setVertexCallback([this](const NewVertex& vertex) { settled_batch_.push_back(vertex); });
  if (!parameters_.lcm_url.empty())
  {
    uplink_ = std::make_unique<LcmUplink>(parameters_);
    ROS_INFO_STREAM("appearance_mapper: publishing vertices over LCM "
                    << parameters_.lcm_url << " as robot " << parameters_.lcm_robot_id);
  }
  if (!parameters_.odom_frame.empty())
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(tf_buffer_, nh_);
  status_publisher_ = private_nh_.advertise<diagnostic_msgs::DiagnosticStatus>("status", 1, true);
  marker_publisher_ =
      private_nh_.advertise<visualization_msgs::MarkerArray>("graph_markers", 1, true);
  save_server_ = private_nh_.advertiseService("save", &AppearanceMapper::saveService, this);
  worker_ = std::thread(&AppearanceMapper::workerLoop, this);
  image_subscriber_ =
      nh_.subscribe(parameters_.image_topic, 5, &AppearanceMapper::imageCallback, this);
  wifi_subscriber_ =
      nh_.subscribe(parameters_.wifi_topic, 50, &AppearanceMapper::wifiCallback, this);
  publish();
  ROS_INFO_STREAM("appearance_mapper: images on " << image_subscriber_.getTopic() << ", WiFi on "
                                                  << wifi_subscriber_.getTopic() << ", map '"
                                                  << parameters_.map_name << "'");
}

AppearanceMapper::~AppearanceMapper()
{
  shutdown();
}

void AppearanceMapper::addVertexHook(VertexHook hook)
{
  std::lock_guard<std::mutex> lock(builder_mutex_);
  hooks_.push_back(std::move(hook));
}

std::optional<Pose2D> AppearanceMapper::poseAt(const ros::Time& stamp) const
{
  if (!tf_listener_) return std::nullopt;
  for (const ros::Time& when : {stamp, ros::Time(0)})  // at the image, else the latest known
  {
    try
    {
      return toPose2D(
          tf_buffer_.lookupTransform(parameters_.odom_frame, parameters_.base_frame, when)
              .transform);
    }
    catch (const tf2::TransformException&)
    {
    }
  }
  ROS_WARN_THROTTLE(10.0, "appearance_mapper: no transform %s -> %s; keyframes by interval only",
                    parameters_.odom_frame.c_str(), parameters_.base_frame.c_str());
  return std::nullopt;
}

void AppearanceMapper::imageCallback(const sensor_msgs::ImageConstPtr& message)
{
  ++images_received_;
  const double stamp = message->header.stamp.toSec();
  try
  {
    checkImageMessage(*message);  // before the selector: a bad image must not take a keyframe
    const std::optional<Pose2D> pose = poseAt(message->header.stamp);
    {
      std::lock_guard<std::mutex> lock(selector_mutex_);
      if (stamp < last_image_stamp_)
        throw AppearanceInputError("time going backwards: previous image was at " +
                                   std::to_string(last_image_stamp_));
      last_image_stamp_ = stamp;
      if (!selector_.offer(stamp, pose)) return;
    }
    Event event;
    event.stamp = stamp;
    event.image = toCvImage(*message);
    event.pose = pose;
    ++keyframes_;
    push(std::move(event));
  }
  catch (const AppearanceInputError& error)
  {
    ++rejected_;
    {
      std::lock_guard<std::mutex> lock(builder_mutex_);
      last_rejection_ = "image at " + std::to_string(stamp) + ": " + error.what();
    }
    ROS_WARN_STREAM_THROTTLE(5.0, "appearance_mapper: image on " << image_subscriber_.getTopic()
                                                                 << " at " << stamp
                                                                 << " rejected: " << error.what());
  }
}

void AppearanceMapper::wifiCallback(const wifi_map_merge::WifiScanConstPtr& message)
{
  Event event;
  event.stamp = message->header.stamp.toSec();
  event.scan = toWifiScanSample(*message);
  push(std::move(event));
}

void AppearanceMapper::push(Event event)
{
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    if (stopping_) return;
    if (!event.image.empty())
    {
      std::size_t images = 0;
      for (const Event& queued : queue_) images += queued.image.empty() ? 0 : 1;
      if (images >= static_cast<std::size_t>(parameters_.queue_size))
      {
        for (auto it = queue_.begin(); it != queue_.end(); ++it)
          if (!it->image.empty())
          {
            queue_.erase(it);  // the oldest keyframe: the newest describes the robot best
            break;
          }
        ++dropped_;
        ROS_WARN_THROTTLE(5.0, "appearance_mapper: worker behind, dropped %zu keyframes so far",
                          dropped_.load());
      }
    }
    queue_.push_back(std::move(event));
  }
  queue_changed_.notify_one();
}

void AppearanceMapper::workerLoop()
{
  while (true)
  {
    Event event;
    bool idle = false;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_changed_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and everything queued is done
      event = std::move(queue_.front());
      queue_.pop_front();
      idle = queue_.empty();
    }
    process(event);
    if (idle || (ros::WallTime::now() - last_publish_).toSec() >= parameters_.status_period)
      publish();
  }
}

void AppearanceMapper::process(Event& event)
{
  {
    std::lock_guard<std::mutex> lock(builder_mutex_);
    try
    {
      if (event.image.empty())
        builder_.addWifiScan(event.scan);
      else
      {
        const VertexId id = builder_.addImage(event.stamp, event.image);
        if (event.pose) vertex_poses_[id] = *event.pose;
        if (uplink_) thumbnails_[id] = thumbnailOf(event.image, parameters_.lcm_thumbnail_width);
      }
    }
    catch (const AppearanceInputError& error)
    {
      ++rejected_;
      last_rejection_ = error.what();
      ROS_WARN_STREAM_THROTTLE(
          5.0, "appearance_mapper: " << (event.image.empty() ? "WiFi scan on " : "image on ")
                                     << (event.image.empty() ? wifi_subscriber_.getTopic()
                                                             : image_subscriber_.getTopic())
                                     << " rejected: " << error.what());
    }
  }
  deliverSettled();
}

void AppearanceMapper::deliverSettled()
{
  std::vector<NewVertex> settled;
  std::vector<VertexHook> hooks;
  std::vector<std::vector<unsigned char>> thumbnails;
  {
    std::lock_guard<std::mutex> lock(builder_mutex_);
    settled.swap(settled_batch_);
    hooks = hooks_;
    for (const NewVertex& vertex : settled)
    {
      const auto found = thumbnails_.find(vertex.vertex.id);
      thumbnails.emplace_back();
      if (found == thumbnails_.end()) continue;
      thumbnails.back().swap(found->second);
      thumbnails_.erase(found);
    }
  }
  // Outside the lock: a slow hook (the LCM sender) never holds up a save.
  for (std::size_t i = 0; i < settled.size() && uplink_; ++i)
  {
    try
    {
      uplink_->publish(settled[i], thumbnails[i]);
    }
    catch (const std::exception& error)
    {
      ROS_ERROR_STREAM_THROTTLE(5.0, "appearance_mapper: LCM refused vertex "
                                         << settled[i].vertex.id << ": " << error.what());
    }
  }
  for (const NewVertex& vertex : settled)
    for (const VertexHook& hook : hooks)
    {
      try
      {
        hook(vertex);
      }
      catch (const std::exception& error)
      {
        ROS_ERROR_STREAM_THROTTLE(5.0, "appearance_mapper: vertex hook failed on vertex "
                                           << vertex.vertex.id << ": " << error.what());
      }
    }
}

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

bool AppearanceMapper::save(const std::string& directory, std::string* message)
{
  const std::string target = directory.empty() ? parameters_.outputDirectory() : directory;
  try
  {
    std::lock_guard<std::mutex> lock(builder_mutex_);
    const AppearanceMap map = builder_.map(parameters_.map_name);
    if (map.vertices.empty())
    {
      *message = "nothing to save: no vertex with its WiFi scan yet";
      return false;
    }
    saveAppearanceFolder(builder_, map, target);
    const BuilderStatistics statistics = builder_.statistics();
    *message = "saved " + std::to_string(map.vertices.size()) + " vertices and " +
               std::to_string(map.edges.size()) + " edges to " + target;
    if (statistics.images > statistics.settled)
      *message += " (" + std::to_string(statistics.images - statistics.settled) +
                  " newer vertices wait for a WiFi scan)";
    return true;
  }
  catch (const std::exception& error)
  {
    *message = "cannot save to " + target + ": " + error.what();
    return false;
  }
}

bool AppearanceMapper::saveService(wifi_map_merge::SaveMap::Request& request,
                                   wifi_map_merge::SaveMap::Response& response)
{
  response.success = save(request.directory, &response.message);
  if (response.success)
    ROS_INFO_STREAM("appearance_mapper: " << response.message);
  else
    ROS_WARN_STREAM("appearance_mapper: " << response.message);
  return true;
}

void AppearanceMapper::shutdown()
{
  std::call_once(shutdown_once_,
                 [this]
                 {
                   image_subscriber_.shutdown();
                   wifi_subscriber_.shutdown();
                   {
                     std::lock_guard<std::mutex> lock(queue_mutex_);
                     stopping_ = true;
                   }
                   queue_changed_.notify_all();
                   if (worker_.joinable()) worker_.join();
                   {
                     std::lock_guard<std::mutex> lock(builder_mutex_);
                     builder_.finish();
                   }
                   deliverSettled();
                   if (!parameters_.save_on_shutdown) return;
                   std::string message;
                   if (save("", &message))
                     ROS_INFO_STREAM("appearance_mapper: on shutdown, " << message);
                   else
                     ROS_WARN_STREAM("appearance_mapper: on shutdown, " << message);
                 });
}

}  // namespace appearance
}  // namespace wifi_map_merge
