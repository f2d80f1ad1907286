// Settings shared by VertexSender and VertexReceiver: channel names, size limits, the logger
// and the clock (both injectable so tests are deterministic).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace wifi_map_merge::lcm_link
{
struct Channels
{
  std::string vertex = "WMM_VERTEX";
  std::string heartbeat = "WMM_HEARTBEAT";
  std::string resend = "WMM_RESEND";
  std::string result = "WMM_RESULT";

  /// The default names behind a prefix, e.g. "TEAM2_" gives "TEAM2_WMM_VERTEX", ...
  static Channels withPrefix(const std::string& prefix);
};

/// Bounds on everything a peer can make us store or allocate.
struct Limits
{
  std::size_t max_message_bytes = 60000;  ///< LCM's comfortable single-datagram size
  std::size_t max_readings = 1024;
  std::size_t max_edges = 1024;
  std::size_t max_thumbnail_bytes = 32000;  ///< a larger thumbnail is dropped by the sender
  std::size_t max_text_length = 64;         ///< robot ids, BSSIDs, map names
  std::size_t max_ranges_per_message = 1024;
  std::size_t max_placements_per_part = 400;
  std::size_t max_result_parts = 1000;
  std::uint64_t max_vertices_per_stream = 1000000;
  std::size_t max_streams = 256;  ///< replay windows and receiver streams kept
  /// Robots (their newest streams) a receiver without a team key accepts: anyone on the
  /// network could start streams. A restarted robot's new session does not count again.
  std::size_t max_streams_without_key = 64;
  // Vertices held waiting for an edge's target; past a bound the oldest held one is dropped
  // (and asked for again once a heartbeat shows it missing). A held vertex takes at most
  // about max_message_bytes, so the total bounds that memory to ~0.4 GB (~8 kB each: 50 MB
  // for a vertex of 20 readings and a 5 kB thumbnail).
  std::size_t max_held_vertices = 2000;   ///< per stream
  std::size_t max_held_per_robot = 4000;  ///< over all sessions of one robot id
  std::size_t max_held_total = 6000;      ///< over all streams
};

/// The stream a message belongs to: one robot during one process run.
struct StreamKey
{
  std::string robot_id;
  std::int64_t session_id = 0;

  bool operator<(const StreamKey& other) const;
  bool operator==(const StreamKey& other) const;
  /// "robot/session", for logs.
  std::string str() const;
};

enum class LogLevel
{
  kDebug,
  kInfo,
  kWarn,
  kError
};
using Logger = std::function<void(LogLevel, const std::string&)>;
/// Prints "[wmm_lcm] WARN: ..." lines on stderr.
Logger stderrLogger();
const char* toString(LogLevel level);

/// Seconds on a monotonic clock.
using Clock = std::function<double()>;
Clock steadyClock();

/// A fresh session id for a process start: microseconds since the epoch times 16 plus random
/// bits, so a later start of the same robot has a larger id (the receiver relies on that).
std::int64_t newSessionId();

}  // namespace wifi_map_merge::lcm_link
