// The camera robot's end of the LCM link (AppearanceMapper::LcmUplink): a VertexSender on its
// own LCM thread (heartbeats, resend answers, merge results). Private to the node's library:
// only its .cpp files include it, so appearance_mapper.h stays free of LCM headers.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "wifi_map_merge/appearance/ros/appearance_mapper.h"
#ifdef WMM_APPEARANCE_WITH_LCM
#include "wifi_map_merge/lcm/lcm_transport.h"
#include "wifi_map_merge/lcm/vertex_sender.h"
#endif

namespace wifi_map_merge
{
namespace appearance
{
struct AppearanceMapper::LcmUplink
{
#ifdef WMM_APPEARANCE_WITH_LCM
  /// Throws std::invalid_argument naming ~lcm_url or ~lcm_key_file.
  explicit LcmUplink(const AppearanceMapperParameters& p);
  void publish(const NewVertex& vertex, const std::vector<unsigned char>& thumbnail);
  std::string summary() const;

  std::unique_ptr<lcm_link::LcmTransport> transport;
  lcm_link::VertexSender sender;
  lcm_link::LcmLoop loop;
#else
  explicit LcmUplink(const AppearanceMapperParameters&) {}
  void publish(const NewVertex&, const std::vector<unsigned char>&) {}
  std::string summary() const
  {
    return "";
  }
#endif
};

}  // namespace appearance
}  // namespace wifi_map_merge
