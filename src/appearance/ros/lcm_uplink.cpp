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
lcm_link::SenderOptions senderOptions(const AppearanceMapperParameters& p)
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

AppearanceMapper::LcmUplink::LcmUplink(const AppearanceMapperParameters& p)
    : transport(openTransport(p.lcm_url)),
      sender(*transport, senderOptions(p)),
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

void AppearanceMapper::LcmUplink::publish(const NewVertex& vertex,
                                          const std::vector<unsigned char>& thumbnail)
{
  sender.publishVertex(vertex.vertex, vertex.edges, thumbnail);
}

std::string AppearanceMapper::LcmUplink::summary() const
{
  const lcm_link::SenderCounters c = sender.counters();
  return "published " + std::to_string(c.vertices_published) + ", resent " +
         std::to_string(c.vertices_resent) + ", rejected " +
         std::to_string(c.rejected_auth + c.rejected_malformed) + ", results " +
         std::to_string(c.results_completed);
}

}  // namespace appearance
}  // namespace wifi_map_merge
#endif  // WMM_APPEARANCE_WITH_LCM
