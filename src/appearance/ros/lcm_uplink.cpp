#include "lcm_uplink.h"

#ifdef WMM_APPEARANCE_WITH_LCM
#include <stdexcept>

#include "wifi_map_merge/lcm/auth.h"

namespace wifi_map_merge
{
namespace appearance
{
namespace
{
lcm_link::SenderOptions senderOptions(const AppearanceMapperOptions& p)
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

std::unique_ptr<lcm_link::LcmTransport> openTransport(const std::string& url)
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
}  // namespace

AppearanceMapper::LcmUplink::LcmUplink(const AppearanceMapperOptions& p, ros::NodeHandle private_nh)
    : parameters_(p),
      placements_publisher_(private_nh.advertise<VertexPlacements>("placements", 1, true)),
      poses_publisher_(private_nh.advertise<geometry_msgs::PoseArray>("placement_poses", 1, true)),
      markers_publisher_(
          private_nh.advertise<visualization_msgs::MarkerArray>("placement_markers", 1, true)),
      transport_(openTransport(p.lcm_url)),
      sender_(*transport_, senderOptions(p)),
      loop_(*transport_, [this] { sender_.poll(); })
{
  sender_.onResult([this](const lcm_link::MergeResult& result) { onResult(result); });
  if (p.merger_silence_warning > 0.0)
    silence_timer_ = private_nh.createWallTimer(ros::WallDuration(1.0),
                                                &AppearanceMapper::LcmUplink::onSilenceTimer, this);
}

void AppearanceMapper::LcmUplink::onResult(const lcm_link::MergeResult& result)
{
  std::size_t placed = 0;
  for (const VertexPlacement& placement : result.placements) placed += placement.placed();
  ROS_INFO_STREAM("appearance_mapper: merge result " << result.result_id << ": " << placed << " of "
                                                     << result.placements.size()
                                                     << " vertices placed in a grid map");
  const VertexPlacements message =
      toPlacementsMessage(result.placements, parameters_.lcm_robot_id, result.merger.str(),
                          result.result_id, parameters_.grid_map_frames, ros::Time::now());
  placements_publisher_.publish(message);
  poses_publisher_.publish(toPoseArray(message));
  markers_publisher_.publish(toPlacementMarkers(message, parameters_.placement_marker_scale));
}

void AppearanceMapper::LcmUplink::onSilenceTimer(const ros::WallTimerEvent&)
{
  if (!sent_any_) return;
  const lcm_link::SenderCounters c = sender_.counters();
  const double silent =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - first_sent_).count();
  const std::string warning =
      mergerSilenceWarning(silent, parameters_.merger_silence_warning, c.vertices_published,
                           c.resend_requests_received + c.result_parts_received,
                           parameters_.lcm_url, parameters_.lcm_channel_prefix);
  if (!warning.empty())
    ROS_WARN_STREAM_THROTTLE(parameters_.merger_silence_warning, "appearance_mapper: " << warning);
}

void AppearanceMapper::LcmUplink::publish(const NewVertex& vertex,
                                          const std::vector<unsigned char>& thumbnail)
{
  sender_.publishVertex(vertex.vertex, vertex.edges, thumbnail);
  if (!sent_any_)
  {
    first_sent_ = std::chrono::steady_clock::now();
    sent_any_ = true;
  }
}

std::string AppearanceMapper::LcmUplink::summary() const
{
  const lcm_link::SenderCounters c = sender_.counters();
  return "published " + std::to_string(c.vertices_published) + ", resent " +
         std::to_string(c.vertices_resent) + ", rejected " +
         std::to_string(c.rejected_auth + c.rejected_malformed) + ", results " +
         std::to_string(c.results_completed);
}

}  // namespace appearance
}  // namespace wifi_map_merge
#endif  // WMM_APPEARANCE_WITH_LCM
