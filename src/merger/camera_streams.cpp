#include "wifi_map_merge/merger/camera_streams.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>

#include "wifi_map_merge/lcm/vertex_receiver.h"

namespace wifi_map_merge::merger
{
namespace ll = lcm_link;

namespace
{
/// A stamp as UTC time when it looks like one (after 2001), else as seconds (simulated time).
std::string stampText(double stamp)
{
  if (stamp < 1e9)
  {
    std::ostringstream out;
    out << stamp << " s";
    return out.str();
  }
  const std::time_t seconds = static_cast<std::time_t>(std::floor(stamp));
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M:%S UTC", &utc);
  return text;
}
}  // namespace

std::string describeReplay(const ReplaySummary& s)
{
  std::ostringstream out;
  if (s.started_fresh)
  {
    out << "started fresh (~start_fresh): journal " << s.journal_path
        << " emptied, nothing replayed";
    return out.str();
  }
  if (s.vertices == 0)
  {
    out << "replayed 0 vertices: journal " << s.journal_path << " is empty";
    return out.str();
  }
  out << "replayed " << s.vertices << " vertices of " << s.appearance_maps
      << " appearance maps from " << s.journal_path << " (";
  bool first = true;
  for (const auto& [robot, count] : s.robots)
  {
    out << (first ? "" : ", ") << robot << ": " << count;
    first = false;
  }
  out << "), vertex stamps from " << stampText(s.first_stamp) << " to " << stampText(s.last_stamp);
  return out.str();
}

std::string cameraSilenceWarning(double silent_seconds, double threshold, bool heard,
                                 const ll::ReceiverCounters& counters, const std::string& lcm_url,
                                 const std::string& channel_prefix)
{
  if (heard || threshold <= 0.0 || silent_seconds < threshold) return "";
  std::ostringstream out;
  out << "no camera robot heard in " << static_cast<long long>(silent_seconds) << " s on LCM "
      << lcm_url << " (channels " << channel_prefix << "WMM_*): ";
  if (counters.rejected_auth > 0)
    out << counters.rejected_auth
        << " messages refused for their authentication tag: give every robot the same "
           "~lcm_key_file";
  else if (counters.rejected_malformed + counters.rejected_limits > 0)
    out << counters.rejected_malformed + counters.rejected_limits
        << " messages refused as malformed or past a limit (see the lcm log lines)";
  else if (counters.received > 0)
    out << counters.received << " messages but no vertex stream yet";
  else
    out << "no message at all; check that the camera robots use the same lcm_url (ttl=1 or more "
           "across hosts) and channel prefix, and the multicast route (docs/lcm.md)";
  return out.str();
}

CameraStreams::CameraStreams(const CameraStreamsOptions& options, LiveMerger& live,
                             ErrorLogger on_error)
    : live_(live),
      on_error_(std::move(on_error)),
      start_fresh_(options.start_fresh),
      journal_(options.journal_path, options.journal_sync, options.sync_function)
{
  writer_ = std::make_unique<JournalWriter>(
      journal_, [this](const std::vector<QueuedVertex>& batch, const std::string& error)
      { onCommitted(batch, error); });
}

CameraStreams::~CameraStreams()
{
  writer_.reset();
}

ReplaySummary CameraStreams::replay()
{
  ReplaySummary summary;
  summary.journal_path = journal_.path();
  if (start_fresh_)
  {
    journal_.clear();
    summary.started_fresh = true;
    return summary;
  }
  const std::vector<JournalRecord> records = journal_.load();  // JournalError: refuse to start
  std::map<std::string, ReceivedGraph> maps;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const JournalRecord& r : records)
    {
      if (!received_.emplace(r.robot_id, r.session_id, r.vertex.id).second) continue;
      ReceivedGraph& graph = maps[mapNameLocked(r.robot_id, r.session_id)];
      graph.vertices.push_back(r.vertex);
      graph.edges.insert(graph.edges.end(), r.edges.begin(), r.edges.end());
      ++summary.robots[r.robot_id];
      summary.first_stamp =
          summary.vertices == 0 ? r.vertex.stamp : std::min(summary.first_stamp, r.vertex.stamp);
      summary.last_stamp =
          std::max(summary.vertices == 0 ? r.vertex.stamp : summary.last_stamp, r.vertex.stamp);
      ++summary.vertices;
    }
  }
  for (const auto& [name, graph] : maps) live_.addVertices(name, graph.vertices, graph.edges);
  summary.appearance_maps = maps.size();
  return summary;
}

void CameraStreams::giveJournalTo(ll::VertexReceiver& receiver) const
{
  std::map<ll::StreamKey, std::vector<std::int64_t>> journaled;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [robot, session, id] : received_)
      journaled[ll::StreamKey{robot, session}].push_back(static_cast<std::int64_t>(id));
  }
  for (const auto& [stream, ids] : journaled) receiver.addDelivered(stream, ids);
}

std::string CameraStreams::mapNameLocked(const std::string& robot_id, std::int64_t session_id)
{
  const auto key = std::make_pair(robot_id, session_id);
  const auto found = stream_maps_.find(key);
  if (found != stream_maps_.end()) return found->second;
  // The first session of a robot is its map; a restarted robot's later sessions get
  // robot_2, robot_3, ... in the order they first appear (the journal's order).
  std::size_t sessions = 0;
  for (const auto& [stream, name] : stream_maps_) sessions += stream.first == robot_id ? 1 : 0;
  const std::string name = sessions == 0 ? robot_id : robot_id + "_" + std::to_string(sessions + 1);
  stream_maps_[key] = name;
  map_streams_[name] = key;
  return name;
}

void CameraStreams::onVertex(const ll::ReceivedVertex& received)
{
  QueuedVertex queued;
  queued.receipt = std::chrono::steady_clock::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string& robot = received.stream.robot_id;
    const std::int64_t session = received.stream.session_id;
    // Sent again after our restart: already counted.
    if (!received_.emplace(robot, session, received.vertex.id).second) return;
    queued.appearance_map = mapNameLocked(robot, session);
    queued.record = JournalRecord{robot, session, received.vertex, {}};
    // The receiver delivered every edge's target before; after a reset, targets from before
    // it are forgotten, and so are the edges to them.
    for (const AppearanceEdge& edge : received.edges)
      if (received_.count(std::make_tuple(robot, session, edge.target)))
        queued.record.edges.push_back(edge);
  }
  writer_->enqueue(std::move(queued));
}

void CameraStreams::onCommitted(const std::vector<QueuedVertex>& batch, const std::string& error)
{
  if (!error.empty())
    on_error_(std::to_string(batch.size()) + " vertices (" + batch.front().appearance_map + "/" +
              std::to_string(batch.front().record.vertex.id) +
              " first) kept in memory only, not journaled: " + error);
  // One call per vertex, with its own receipt time: the engine's latency figures stay per vertex.
  for (const QueuedVertex& v : batch)
    live_.addVertices(v.appearance_map, {v.record.vertex}, v.record.edges, v.receipt);
}

void CameraStreams::flush()
{
  writer_->flush();
}

void CameraStreams::reset()
{
  std::future<void> cleared;
  {
    // Queued under the lock: a vertex is either before the clear (forgotten with the rest)
    // or after it (the first of the new journal).
    std::lock_guard<std::mutex> lock(mutex_);
    stream_maps_.clear();
    map_streams_.clear();
    received_.clear();
    cleared = writer_->clear([this] { live_.clearAppearanceMaps(); });
  }
  cleared.get();
}

std::optional<ll::StreamKey> CameraStreams::streamOf(const std::string& appearance_map) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = map_streams_.find(appearance_map);
  if (found == map_streams_.end()) return std::nullopt;
  return ll::StreamKey{found->second.first, found->second.second};
}

double CameraStreams::secondsSinceStart() const
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

std::size_t CameraStreams::vertices() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return received_.size();
}

}  // namespace wifi_map_merge::merger
