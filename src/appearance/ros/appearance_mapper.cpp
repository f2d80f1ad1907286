// AppearanceMapper: construction, the image and WiFi callbacks (convert and queue), the worker
// that runs the builder, the save service and shutdown. Parameters, conversions, the LCM
// uplink and the published status live in the other appearance_*.cpp / lcm_uplink.cpp files.
#include "wifi_map_merge/appearance/ros/appearance_mapper.h"

#include <visualization_msgs/MarkerArray.h>

#include <stdexcept>

#include "lcm_uplink.h"
#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
namespace appearance
{
AppearanceMapper::AppearanceMapper(ros::NodeHandle nh, ros::NodeHandle private_nh)
    : parameters_(AppearanceMapperOptions::read(private_nh)),
      nh_(nh),
      private_nh_(private_nh),
      selector_(parameters_.keyframes),
      builder_(parameters_.builder)
{
  builder_.setVertexCallback([this](const NewVertex& vertex) { settled_batch_.push_back(vertex); });
  if (!parameters_.lcm_url.empty())
  {
    uplink_ = std::make_unique<LcmUplink>(parameters_, private_nh_);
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
  if (parameters_.image_transport == "compressed")
    image_subscriber_ = nh_.subscribe(parameters_.imageTopic(), 5,
                                      &AppearanceMapper::compressedImageCallback, this);
  else
    image_subscriber_ =
        nh_.subscribe(parameters_.imageTopic(), 5, &AppearanceMapper::imageCallback, this);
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
  offerImage(
      message->header.stamp, [&] { checkImageMessage(*message); },
      [&] { return toCvImage(*message); });
}

void AppearanceMapper::compressedImageCallback(const sensor_msgs::CompressedImageConstPtr& message)
{
  cv::Mat decoded;  // decoding is the check
  offerImage(
      message->header.stamp, [&] { decoded = toCvImage(*message); }, [&] { return decoded; });
}

void AppearanceMapper::offerImage(const ros::Time& when, const std::function<void()>& check,
                                  const std::function<cv::Mat()>& convert)
{
  ++images_received_;
  const double stamp = when.toSec();
  try
  {
    check();  // before the selector: a bad image must not take a keyframe
    const std::optional<Pose2D> pose = poseAt(when);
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
    event.image = convert();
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
