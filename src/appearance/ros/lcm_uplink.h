// The camera robot's end of the LCM link (AppearanceMapper::LcmUplink): a VertexSender on its
// own LCM thread (heartbeats, resend answers, merge results); the results it gets back go out
// on ~placements, ~placement_poses and ~placement_markers; it warns while no merger answers.
// Private to the node's library: only its .cpp files include it, so appearance_mapper.h stays free
// of LCM headers.
#pragma once

#include <atomic>
#include <chrono>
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
  /// Throws std::invalid_argument naming ~lcm_url or ~lcm_key_file. Advertises the
  /// placement topics in `private_nh`.
  LcmUplink(const AppearanceMapperOptions& p, ros::NodeHandle private_nh);
  void publish(const NewVertex& vertex, const std::vector<unsigned char>& thumbnail);
  std::string summary() const;

 private:
  void onResult(const lcm_link::MergeResult& result);
  void onSilenceTimer(const ros::WallTimerEvent& event);

  const AppearanceMapperOptions& parameters_;
  ros::Publisher placements_publisher_, poses_publisher_, markers_publisher_;
  ros::WallTimer silence_timer_;
  std::atomic<bool> sent_any_{false};
  std::chrono::steady_clock::time_point first_sent_;  ///< written once, before sent_any_
  std::unique_ptr<lcm_link::LcmTransport> transport_;
  lcm_link::VertexSender sender_;
  lcm_link::LcmLoop loop_;  ///< last: its thread stops first
#else
  LcmUplink(const AppearanceMapperOptions&, ros::NodeHandle) {}
  void publish(const NewVertex&, const std::vector<unsigned char>&) {}
  std::string summary() const
  {
    return "";
  }
#endif
};

}  // namespace appearance
}  // namespace wifi_map_merge
