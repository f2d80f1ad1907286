// The merger's end of the link: decodes and checks WMM_VERTEX messages of every camera robot,
// delivers each vertex exactly once per (robot, session) to a callback, finds what is missing
// from WMM_HEARTBEAT and asks for it on WMM_RESEND with exponential backoff, and publishes
// merge results on WMM_RESULT (repeated while a robot's heartbeat says it lacks them).
//
// Sessions: each (robot, session) is its own stream and its own appearance map; vertices and
// edges of two sessions are never mixed. A robot's stream with a larger session id supersedes
// its older ones: the old stream keeps what it delivered, still accepts its late vertices,
// but gets no more resend requests (its process is gone). onSession reports both events.
// Thread-safe; callbacks run on the thread that pumps the transport, without the internal
// lock held, so they may call back in (e.g. publishResult).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"
#include "wifi_map_merge/lcm/id_ranges.h"
#include "wifi_map_merge/lcm/options.h"
#include "wifi_map_merge/lcm/transport.h"

namespace wifi_map_merge::lcm_link
{
struct ReceiverOptions
{
  std::string robot_id = "merger";  ///< who signs resend requests and results
  std::int64_t session_id = 0;      ///< 0: newSessionId()
  Channels channels;
  Bytes key;  ///< team key (loadTeamKey); empty: no authentication
  Limits limits;
  double resend_grace = 0.1;            ///< seconds a newly found gap waits (it may be in flight)
  double resend_initial_backoff = 0.5;  ///< seconds before asking again for the same gap
  double resend_max_backoff = 8.0;
  std::size_t max_ids_per_request = 256;  ///< VertexSender answers 256 per request
  double result_repeat_interval = 1.0;    ///< least time between two repeats of a result
  Logger logger;                          ///< default stderrLogger()
  Clock clock;                            ///< default steadyClock()
};

/// One vertex as the merger gets it: every edge's target was delivered before, in the same
/// stream; edge.source is the vertex itself.
struct ReceivedVertex
{
  StreamKey stream;
  AppearanceVertex vertex;
  std::vector<AppearanceEdge> edges;
  Bytes thumbnail_jpeg;  ///< empty: none
};

struct ReceiverCounters
{
  std::uint64_t received = 0;  ///< datagrams on the four channels
  std::uint64_t delivered = 0;
  std::uint64_t duplicates = 0;      ///< vertices already delivered or held
  std::uint64_t held = 0;            ///< vertices that waited for an edge's target
  std::uint64_t held_dropped = 0;    ///< held vertices dropped, the oldest, past a Limits bound
  std::uint64_t edges_rejected = 0;  ///< edges to vertices the sender never sent
  std::uint64_t heartbeats = 0;
  std::uint64_t resend_requests_sent = 0;
  std::uint64_t resend_ids_requested = 0;
  std::uint64_t results_published = 0;  ///< result messages, repeats included
  std::uint64_t streams = 0;
  std::uint64_t sessions_superseded = 0;
  std::uint64_t rejected_auth = 0;
  std::uint64_t rejected_malformed = 0;
  std::uint64_t rejected_limits = 0;  ///< too many streams or vertices in a stream
  std::uint64_t replayed = 0;         ///< sequence seen before (replays and network duplicates)
};

struct StreamStatus
{
  StreamKey stream;
  std::size_t delivered = 0;
  std::size_t held = 0;
  std::int64_t announced = -1;  ///< vertex_count of the last heartbeat; -1: none yet
  bool in_sync = false;         ///< delivered ids are exactly the ones the last heartbeat announced
  bool superseded = false;
  bool heard = false;  ///< a message of it arrived; false for a stream only addDelivered knows
  std::vector<IdRange> missing;
  std::int64_t result_id = 0;            ///< latest published; 0: none
  std::int64_t result_id_received = -1;  ///< newest result the robot reports complete
};

class VertexReceiver
{
 public:
  using VertexCallback = std::function<void(const ReceivedVertex&)>;
  /// A stream seen for the first time, and the stream of the same robot it superseded.
  using SessionCallback =
      std::function<void(const StreamKey& stream, const std::optional<StreamKey>& superseded)>;

  /// Subscribes to the vertex and heartbeat channels of `transport`, which must outlive the
  /// receiver. Throws std::invalid_argument naming the bad option.
  VertexReceiver(Transport& transport, ReceiverOptions options);
  ~VertexReceiver();
  VertexReceiver(const VertexReceiver&) = delete;
  VertexReceiver& operator=(const VertexReceiver&) = delete;

  void onVertex(VertexCallback callback);
  void onSession(SessionCallback callback);

  /// Vertex ids of `stream` the caller has already (a merger's journal after a restart):
  /// never asked for, never delivered again (arrivals count as duplicates), and edges to them
  /// are satisfied. Creates the stream when new (onSession reports it; no limit applies).
  void addDelivered(const StreamKey& stream, const std::vector<std::int64_t>& ids);

  /// Publishes a merge result (placements of this stream's vertices; appearance_map is
  /// ignored) under a new result id, split into parts under the size limit; repeated while
  /// the robot's heartbeats say it has not got it. Returns the result id. Ids go on above the
  /// one the robot's heartbeat reports, so a restarted merger's results supersede those of the
  /// merger before it (and when the robot reports a larger id later, the latest result is sent
  /// again under the next id).
  std::int64_t publishResult(const StreamKey& stream,
                             const std::vector<VertexPlacement>& placements);
  /// Asks again for missing vertices whose backoff expired; call it regularly.
  void poll();

  ReceiverCounters counters() const;
  std::vector<StreamStatus> streams() const;

 private:
  struct Impl;  // keeps LCM's generated types out of this header
  std::unique_ptr<Impl> impl_;
};

}  // namespace wifi_map_merge::lcm_link
