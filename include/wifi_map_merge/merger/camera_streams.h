// The merger's camera robots: each (robot, session) stream received over LCM is one
// appearance map. CameraStreams names the maps, journals every vertex on the JournalWriter's
// thread (group commit) before the live engine gets it, replays the journal at start, and
// resets it on request. The LCM thread only queues (onVertex), so it never waits for the disk.
// No ROS in here: MergerRos logs and publishes.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "wifi_map_merge/lcm/options.h"
#include "wifi_map_merge/merger/journal.h"
#include "wifi_map_merge/merger/journal_writer.h"
#include "wifi_map_merge/merger/live_merger.h"

namespace wifi_map_merge::lcm_link
{
class VertexReceiver;
struct ReceivedVertex;
struct ReceiverCounters;
}  // namespace wifi_map_merge::lcm_link

namespace wifi_map_merge::merger
{
struct CameraStreamsOptions
{
  std::string journal_path;
  bool journal_sync = true;
  bool start_fresh = false;  ///< empty the journal at start instead of replaying it
  VertexJournal::SyncFunction sync_function;  ///< default fdatasync (tests count the calls)
};

/// What a start replayed from the journal.
struct ReplaySummary
{
  std::string journal_path;
  bool started_fresh = false;                 ///< the journal was emptied, not replayed
  std::size_t vertices = 0;                   ///< records replayed
  std::map<std::string, std::size_t> robots;  ///< robot id -> vertices
  std::size_t appearance_maps = 0;
  double first_stamp = 0.0;  ///< oldest and newest vertex stamp (s); 0 when none
  double last_stamp = 0.0;
};

/// The one INFO line a start logs: how many vertices of which robots, and from when.
std::string describeReplay(const ReplaySummary& summary);

/// What to warn when no camera robot has been heard `silent_seconds` after start: empty while
/// `silent_seconds` < `threshold`, when `threshold` is 0 (off) or once a stream was `heard`;
/// else what the receiver saw instead (nothing, or messages it refused) and what to check.
std::string cameraSilenceWarning(double silent_seconds, double threshold, bool heard,
                                 const lcm_link::ReceiverCounters& counters,
                                 const std::string& lcm_url, const std::string& channel_prefix);

class CameraStreams
{
 public:
  using ErrorLogger = std::function<void(const std::string&)>;

  /// Opens the journal (std::runtime_error naming the path) and starts the writer. `live`
  /// must outlive this object.
  CameraStreams(const CameraStreamsOptions& options, LiveMerger& live, ErrorLogger on_error);
  ~CameraStreams();

  /// Before any vertex: replays the journal into the engine, or empties it when
  /// start_fresh. Throws JournalError on an unreadable line (refuse to start).
  ReplaySummary replay();
  /// Tells the receiver what the journal holds, so it is never asked for again.
  void giveJournalTo(lcm_link::VertexReceiver& receiver) const;
  /// The receiver's vertex callback (LCM thread): queues the vertex for the journal and
  /// returns; the engine gets it once it is on disk.
  void onVertex(const lcm_link::ReceivedVertex& received);
  /// Returns once every vertex received before is journaled and in the engine.
  void flush();
  /// Empties the journal and forgets every camera vertex and stream name (the engine's
  /// appearance maps too); vertices received later start new maps. Throws
  /// std::runtime_error when the journal cannot be emptied.
  void reset();

  /// The stream an appearance map came from, if any.
  std::optional<lcm_link::StreamKey> streamOf(const std::string& appearance_map) const;
  /// Vertices received (journaled or queued) since start or the last reset.
  std::size_t vertices() const;
  /// Seconds since this object was made (the merger's start).
  double secondsSinceStart() const;
  JournalWriterStats writerStats() const { return writer_->stats(); }

 private:
  std::string mapNameLocked(const std::string& robot_id, std::int64_t session_id);
  void onCommitted(const std::vector<QueuedVertex>& batch, const std::string& error);

  LiveMerger& live_;
  ErrorLogger on_error_;
  bool start_fresh_;
  SteadyTime started_ = std::chrono::steady_clock::now();
  VertexJournal journal_;
  mutable std::mutex mutex_;  ///< the names and ids below
  std::map<std::pair<std::string, std::int64_t>, std::string> stream_maps_;
  std::map<std::string, std::pair<std::string, std::int64_t>> map_streams_;
  std::set<std::tuple<std::string, std::int64_t, VertexId>> received_;
  std::unique_ptr<JournalWriter> writer_;  ///< last: its thread stops first
};

}  // namespace wifi_map_merge::merger
