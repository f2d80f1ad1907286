// The camera robot's end of the link: publishes appearance-graph vertices on WMM_VERTEX,
// keeps a journal of everything it sent to answer WMM_RESEND requests, announces what it
// sent on WMM_HEARTBEAT every heartbeat_period, and assembles merge results from WMM_RESULT.
// Thread-safe; callbacks run without the internal lock held.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"
#include "wifi_map_merge/lcm/options.h"
#include "wifi_map_merge/lcm/transport.h"

namespace wifi_map_merge::lcm_link
{
struct SenderOptions
{
  std::string robot_id;         ///< `[a-z0-9_]+`: becomes the appearance map's name
  std::int64_t session_id = 0;  ///< 0: newSessionId()
  Channels channels;
  Bytes key;  ///< team key (loadTeamKey); empty: no authentication
  Limits limits;
  double heartbeat_period = 1.0;             ///< seconds
  std::size_t max_resend_per_request = 256;  ///< vertices answered per request
  Logger logger;                             ///< default stderrLogger()
  Clock clock;                               ///< default steadyClock()
};

/// One merge result for this robot's stream; appearance_map = robot id. Results are ordered
/// by the merger's session, then by id: a restarted merger's results supersede the earlier
/// session's whatever their ids.
struct MergeResult
{
  StreamKey stream;
  StreamKey merger;  ///< the merger that sent it (its robot id and session)
  std::int64_t result_id = -1;
  std::vector<VertexPlacement> placements;
};

struct SenderCounters
{
  std::uint64_t vertices_published = 0;
  std::uint64_t vertices_resent = 0;
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t resend_requests_received = 0;
  std::uint64_t thumbnails_dropped = 0;
  std::uint64_t result_parts_received = 0;
  std::uint64_t results_completed = 0;
  std::uint64_t not_for_us = 0;  ///< requests and results of other streams
  std::uint64_t rejected_auth = 0;
  std::uint64_t rejected_malformed = 0;
  std::uint64_t replayed = 0;
};

class VertexSender
{
 public:
  using ResultCallback = std::function<void(const MergeResult&)>;

  /// Throws std::invalid_argument naming the bad option.
  VertexSender(Transport& transport, SenderOptions options);
  ~VertexSender();
  VertexSender(const VertexSender&) = delete;
  VertexSender& operator=(const VertexSender&) = delete;

  /// Publishes one vertex with its edges to earlier vertices (each edge has the vertex at one
  /// end and, at the other, a smaller id already published) and an optional JPEG thumbnail.
  /// A thumbnail above the size limits is dropped (counted, logged). Throws
  /// std::invalid_argument for a vertex that breaks the contract or is already published.
  void publishVertex(const AppearanceVertex& vertex, const std::vector<AppearanceEdge>& edges,
                     const Bytes& thumbnail_jpeg = {});
  /// Publishes a heartbeat now (poll() does it every heartbeat_period).
  void publishHeartbeat();
  /// Publishes the heartbeat when due; call it regularly (LcmLoop does).
  void poll();

  void onResult(ResultCallback callback);
  std::optional<MergeResult> latestResult() const;
  SenderCounters counters() const;
  StreamKey stream() const;
  std::size_t journalSize() const;

 private:
  struct Impl;  // keeps LCM's generated types out of this header
  std::unique_ptr<Impl> impl_;
};

}  // namespace wifi_map_merge::lcm_link
