// The receiver's private state, shared by vertex_receiver.cpp (vertices, heartbeats, resend
// requests) and receiver_results.cpp (results, stream status). Not installed.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "wifi_map_merge/lcm/codec.h"
#include "wifi_map_merge/lcm/replay_window.h"
#include "wifi_map_merge/lcm/vertex_receiver.h"

namespace wifi_map_merge::lcm_link
{
struct VertexReceiver::Impl
{
  struct HeldVertex
  {
    wmm::vertex_t message;
    std::uint64_t arrival = 0;  ///< order of holding, over all streams
  };
  struct Stream
  {
    StreamKey key;
    std::set<std::int64_t> delivered;
    std::map<std::int64_t, HeldVertex> held;           ///< waiting for an edge's target
    std::map<std::uint64_t, std::int64_t> held_order;  ///< arrival -> id, oldest first
    RangeSet missing;
    std::int64_t announced = -1;
    Bytes announced_digest;
    bool superseded = false;
    bool heard = false;  ///< a message of it arrived (not only addDelivered)
    // Resend pacing (receiver_resend.cpp): gaps found lately wait resend_grace (they may be
    // in flight); one request is outstanding at a time, until its ids all arrived or its
    // backoff expired.
    RangeSet fresh;  ///< missing ids found less than resend_grace ago
    double fresh_until = 0.0;
    RangeSet asked;  ///< the ids of the outstanding request
    double asked_until = 0.0;
    double backoff = 0.0;
    std::int64_t result_id = 0;            ///< latest published, 0: none
    std::int64_t result_id_received = -1;  ///< from heartbeats; may be an earlier merger's
    std::vector<wmm::result_t> result_parts;
    double next_result_repeat = 0.0;
  };
  /// What a locked section found to report; fired after the lock is released.
  struct Events
  {
    VertexCallback vertex_callback;
    SessionCallback session_callback;
    std::vector<ReceivedVertex> vertices;
    std::vector<std::pair<StreamKey, std::optional<StreamKey>>> sessions;
  };

  Impl(Transport& transport, ReceiverOptions options);
  std::int64_t publishResult(const StreamKey& stream,
                             const std::vector<VertexPlacement>& placements);
  void poll();
  std::vector<StreamStatus> streams() const;
  void handleVertex(const std::uint8_t* data, std::size_t size);
  void handleHeartbeat(const std::uint8_t* data, std::size_t size);
  bool admit(const wmm::header_t& header, DecodeStatus status, const std::string& why,
             const char* what);
  Stream* findOrCreateStream(const wmm::header_t& header, Events& events);
  Stream& createStream(const StreamKey& key, Events& events);  ///< no limit checked
  void addDelivered(const StreamKey& key, const std::vector<std::int64_t>& ids);
  void acceptVertex(Stream& stream, wmm::vertex_t&& message, Events& events);
  void deliver(Stream& stream, const wmm::vertex_t& message, Events& events);
  void releaseHeld(Stream& stream, Events& events);
  // Held vertices within Limits (receiver_held.cpp): per stream, per robot, in total.
  void hold(Stream& stream, wmm::vertex_t&& message);
  std::map<std::int64_t, HeldVertex>::iterator unhold(
      Stream& stream, std::map<std::int64_t, HeldVertex>::iterator it);
  /// The stream with the oldest held vertex, of `robot_id` or of anyone when empty.
  Stream* oldestHolder(const std::string& robot_id);
  void dropOldestHeld(Stream& stream, const char* limit);
  void applyHeartbeat(Stream& stream, const wmm::heartbeat_t& message, Events& events);
  /// Adds the ids of `gap` to stream.missing; those not in `known` are fresh.
  void addMissing(Stream& stream, const IdRange& gap, const RangeSet& known, double now);
  void requestMissing(Stream& stream, double now);
  void repeatResult(Stream& stream, double now);
  void outbidResult(Stream& stream, double now);
  void fire(Events& events);
  wmm::header_t nextHeader();
  void log(LogLevel level, const std::string& text) const;

  Transport& transport_;
  ReceiverOptions options_;
  StreamKey self_;
  Authenticator auth_;
  mutable std::mutex mutex_;
  std::int64_t sequence_ = 0;
  ReplayGuard replay_;
  std::map<StreamKey, Stream> streams_;
  std::map<std::string, std::int64_t> newest_session_;  ///< robot -> largest session id seen
  std::uint64_t held_arrivals_ = 0;
  std::size_t held_total_ = 0;
  std::map<std::string, std::size_t> held_per_robot_;
  VertexCallback vertex_callback_;
  SessionCallback session_callback_;
  ReceiverCounters counters_;
};

}  // namespace wifi_map_merge::lcm_link
