#include "wifi_map_merge/lcm/vertex_sender.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include "wifi_map_merge/lcm/codec.h"
#include "wifi_map_merge/lcm/id_ranges.h"
#include "wifi_map_merge/lcm/replay_window.h"

namespace wifi_map_merge::lcm_link
{
namespace
{
std::string vertexName(const AppearanceVertex& vertex)
{
  return "vertex " + std::to_string(vertex.id);
}

/// The end of `edge` that is not `vertex`; throws when the edge does not touch it.
std::int64_t otherEnd(const AppearanceVertex& vertex, const AppearanceEdge& edge)
{
  if (edge.source == vertex.id) return static_cast<std::int64_t>(edge.target);
  if (edge.target == vertex.id) return static_cast<std::int64_t>(edge.source);
  throw std::invalid_argument(vertexName(vertex) + ": edge " + std::to_string(edge.source) + "-" +
                              std::to_string(edge.target) + " does not touch it");
}

/// Result (merger session a, id a) supersedes (b, b): a restarted merger (a larger session)
/// may count its ids from where the robot's heartbeat left them or from 1, so the session
/// comes first.
bool supersedes(std::int64_t session_a, std::int64_t id_a, std::int64_t session_b,
                std::int64_t id_b)
{
  return session_a != session_b ? session_a > session_b : id_a > id_b;
}
}  // namespace

struct VertexSender::Impl
{
  struct PendingResult
  {
    StreamKey merger;
    std::int64_t result_id = -1;  ///< -1: none
    std::int16_t num_parts = 0;
    std::map<std::int16_t, std::vector<wmm::placement_t>> parts;
  };

  Impl(Transport& transport, SenderOptions options);
  void publishVertex(const AppearanceVertex& vertex, const std::vector<AppearanceEdge>& edges,
                     const Bytes& thumbnail_jpeg);
  void publishHeartbeat();
  void poll();
  wmm::header_t nextHeader();
  void publishJournaled(wmm::vertex_t& message);
  /// Another stream's result or resend request, known before decoding it: counted, dropped.
  bool addressedElsewhere(const std::uint8_t* data, std::size_t size);
  void handleResend(const std::uint8_t* data, std::size_t size);
  void handleResult(const std::uint8_t* data, std::size_t size);
  std::optional<MergeResult> addResultPart(const wmm::result_t& message);
  void log(LogLevel level, const std::string& text) const;
  bool admit(const wmm::header_t& header, DecodeStatus status, const std::string& why,
             const char* what);

  Transport& transport_;
  SenderOptions options_;
  StreamKey stream_;
  Authenticator auth_;
  mutable std::mutex mutex_;
  std::int64_t sequence_ = 0;
  std::map<std::int64_t, wmm::vertex_t> journal_;  ///< everything sent, for resend requests
  std::set<std::int64_t> sent_ids_;
  std::size_t heartbeat_page_ = 0;
  double next_heartbeat_ = 0.0;
  ReplayGuard replay_;
  PendingResult pending_result_;
  std::optional<MergeResult> latest_result_;
  ResultCallback result_callback_;
  SenderCounters counters_;
};

VertexSender::Impl::Impl(Transport& transport, SenderOptions options)
    : transport_(transport),
      options_(std::move(options)),
      auth_(options_.key),
      replay_(options_.limits.max_streams)
{
  validateIdentity("SenderOptions", options_.robot_id, options_.session_id, options_.limits);
  if (!(options_.heartbeat_period > 0.0))
    throw std::invalid_argument("SenderOptions.heartbeat_period must be > 0");
  if (options_.session_id == 0) options_.session_id = newSessionId();
  if (!options_.logger) options_.logger = stderrLogger();
  if (!options_.clock) options_.clock = steadyClock();
  stream_ = {options_.robot_id, options_.session_id};
  next_heartbeat_ = options_.clock();
  transport_.subscribe(options_.channels.resend,
                       [this](const std::string&, const std::uint8_t* data, std::size_t size)
                       { handleResend(data, size); });
  transport_.subscribe(options_.channels.result,
                       [this](const std::string&, const std::uint8_t* data, std::size_t size)
                       { handleResult(data, size); });
}

wmm::header_t VertexSender::Impl::nextHeader()
{
  wmm::header_t header;
  header.robot_id = stream_.robot_id;
  header.session_id = stream_.session_id;
  header.sequence = ++sequence_;
  header.tag_size = 0;
  return header;
}

void VertexSender::Impl::log(LogLevel level, const std::string& text) const
{
  options_.logger(level, "sender " + stream_.str() + ": " + text);
}

void VertexSender::Impl::publishVertex(const AppearanceVertex& vertex,
                                       const std::vector<AppearanceEdge>& edges,
                                       const Bytes& thumbnail_jpeg)
{
  const Limits& limits = options_.limits;
  wmm::vertex_t message;
  message.vertex_id = static_cast<std::int64_t>(vertex.id);
  message.stamp = vertex.stamp;
  if (message.vertex_id < 0)
    throw std::invalid_argument(vertexName(vertex) + ": id above the int64 range");
  if (vertex.readings.size() > limits.max_readings || edges.size() > limits.max_edges)
    throw std::invalid_argument(vertexName(vertex) + ": more readings or edges than the limits");
  for (const WifiReading& reading : vertex.readings)
  {
    message.bssid.push_back(reading.bssid);
    message.rssi.push_back(reading.rssi);
  }
  message.num_readings = static_cast<std::int16_t>(message.bssid.size());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (journal_.count(message.vertex_id) != 0)
      throw std::invalid_argument(vertexName(vertex) + " was already published");
    for (const AppearanceEdge& edge : edges)
    {
      const std::int64_t target = otherEnd(vertex, edge);
      if (target >= message.vertex_id || journal_.count(target) == 0)
        throw std::invalid_argument(vertexName(vertex) + ": edge to " + std::to_string(target) +
                                    ", which is not an earlier published vertex");
      message.edge_target.push_back(target);
      message.edge_weight.push_back(edge.weight);
    }
  }
  message.num_edges = static_cast<std::int16_t>(message.edge_target.size());
  if (!thumbnail_jpeg.empty() && !looksLikeJpeg(thumbnail_jpeg))
    throw std::invalid_argument(vertexName(vertex) + ": thumbnail is not a JPEG");
  if (thumbnail_jpeg.size() <= limits.max_thumbnail_bytes) message.thumbnail = thumbnail_jpeg;
  message.thumbnail_size = static_cast<std::int16_t>(message.thumbnail.size());
  message.header.robot_id = stream_.robot_id;
  message.header.session_id = stream_.session_id;
  message.header.sequence = 1;
  message.header.tag_size = 0;
  // Sequence and tag have fixed sizes, so this is the size of every later encoding.
  const std::size_t encoded_with_tag =
      static_cast<std::size_t>(message.getEncodedSize()) + (auth_.enabled() ? kTagSize : 0);
  if (encoded_with_tag > limits.max_message_bytes && !message.thumbnail.empty())
  {
    message.thumbnail.clear();
    message.thumbnail_size = 0;
  }
  if (thumbnail_jpeg.size() != message.thumbnail.size())
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.thumbnails_dropped;
    log(LogLevel::kWarn, vertexName(vertex) + ": thumbnail of " +
                             std::to_string(thumbnail_jpeg.size()) +
                             " bytes dropped, it would not fit in one message");
  }
  const std::string error = checkVertex(message, limits);
  if (!error.empty()) throw std::invalid_argument(error);
  if (static_cast<std::size_t>(message.getEncodedSize()) + kTagSize > limits.max_message_bytes)
    throw std::invalid_argument(vertexName(vertex) + ": encodes to more than " +
                                std::to_string(limits.max_message_bytes) + " bytes");
  std::lock_guard<std::mutex> lock(mutex_);
  if (journal_.count(message.vertex_id) != 0)
    throw std::invalid_argument(vertexName(vertex) + " was already published");
  publishJournaled(message);
  journal_.emplace(message.vertex_id, message);
  sent_ids_.insert(message.vertex_id);
  ++counters_.vertices_published;
}

void VertexSender::Impl::publishJournaled(wmm::vertex_t& message)
{
  message.header = nextHeader();
  transport_.publish(options_.channels.vertex, encodeSigned(message, auth_));
}

void VertexSender::Impl::publishHeartbeat()
{
  std::lock_guard<std::mutex> lock(mutex_);
  const std::vector<IdRange> ranges = toRanges(sent_ids_);
  const std::size_t page_size = options_.limits.max_ranges_per_message;
  if (heartbeat_page_ * page_size >= ranges.size()) heartbeat_page_ = 0;
  const std::size_t begin = heartbeat_page_ * page_size;
  const std::size_t end = std::min(ranges.size(), begin + page_size);
  wmm::heartbeat_t message;
  message.header = nextHeader();
  message.vertex_count = static_cast<std::int64_t>(sent_ids_.size());
  message.highest_vertex_id = sent_ids_.empty() ? -1 : *sent_ids_.rbegin();
  message.total_ranges = static_cast<std::int32_t>(ranges.size());
  message.first_range_index = static_cast<std::int32_t>(begin);
  for (std::size_t i = begin; i < end; ++i)
  {
    message.range_first.push_back(ranges[i].first);
    message.range_last.push_back(ranges[i].last);
  }
  message.num_ranges = static_cast<std::int16_t>(end - begin);
  const Bytes digest = rangesDigest(ranges);
  std::copy(digest.begin(), digest.end(), message.ranges_digest);
  message.result_id_received = latest_result_ ? latest_result_->result_id : -1;
  ++heartbeat_page_;
  ++counters_.heartbeats_sent;
  transport_.publish(options_.channels.heartbeat, encodeSigned(message, auth_));
}

void VertexSender::Impl::poll()
{
  const double now = options_.clock();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (now < next_heartbeat_) return;
    next_heartbeat_ = now + options_.heartbeat_period;
  }
  publishHeartbeat();
}

bool VertexSender::Impl::admit(const wmm::header_t& header, DecodeStatus status,
                               const std::string& why, const char* what)
{
  return admitMessage(header, status, why, what, replay_, counters_,
                      [this](LogLevel level, const std::string& text) { log(level, text); });
}

bool VertexSender::Impl::addressedElsewhere(const std::uint8_t* data, std::size_t size)
{
  const auto target = peekTarget(data, size);
  if (!target || (target->first == stream_.robot_id && target->second == stream_.session_id))
    return false;
  std::lock_guard<std::mutex> lock(mutex_);
  ++counters_.not_for_us;
  return true;
}

void VertexSender::Impl::handleResend(const std::uint8_t* data, std::size_t size)
{
  if (addressedElsewhere(data, size)) return;
  wmm::resend_request_t message;
  std::string why;
  const DecodeStatus status =
      decodeChecked(data, size, options_.limits, auth_, message, why, checkResend);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!admit(message.header, status, why, "resend request")) return;
  if (message.target_robot_id != stream_.robot_id ||
      message.target_session_id != stream_.session_id)
  {
    ++counters_.not_for_us;
    return;
  }
  ++counters_.resend_requests_received;
  std::size_t answered = 0;
  for (int i = 0; i < message.num_ranges; ++i)
  {
    auto it = journal_.lower_bound(message.range_first[i]);
    for (; it != journal_.end() && it->first <= message.range_last[i]; ++it)
    {
      if (answered == options_.max_resend_per_request)
        return;  // the rest is asked again after the next heartbeat
      publishJournaled(it->second);
      ++answered;
      ++counters_.vertices_resent;
    }
  }
}

void VertexSender::Impl::handleResult(const std::uint8_t* data, std::size_t size)
{
  if (addressedElsewhere(data, size)) return;
  wmm::result_t message;
  std::string why;
  const DecodeStatus status =
      decodeChecked(data, size, options_.limits, auth_, message, why, checkResult);
  std::optional<MergeResult> completed;
  ResultCallback callback;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!admit(message.header, status, why, "result")) return;
    if (message.target_robot_id != stream_.robot_id ||
        message.target_session_id != stream_.session_id)
    {
      ++counters_.not_for_us;
      return;
    }
    ++counters_.result_parts_received;
    completed = addResultPart(message);
    callback = result_callback_;
  }
  if (completed && callback) callback(*completed);
}

std::optional<MergeResult> VertexSender::Impl::addResultPart(const wmm::result_t& message)
{
  const StreamKey merger{message.header.robot_id, message.header.session_id};
  if (latest_result_ && !supersedes(merger.session_id, message.result_id,
                                    latest_result_->merger.session_id, latest_result_->result_id))
    return std::nullopt;  // an old result, or a repeat of the one we have
  const bool pending = pending_result_.result_id >= 0;
  if (!pending || !(pending_result_.merger == merger) ||
      pending_result_.result_id != message.result_id)
  {
    if (pending && supersedes(pending_result_.merger.session_id, pending_result_.result_id,
                              merger.session_id, message.result_id))
      return std::nullopt;  // older than the result being assembled
    // Never mixes parts of two results, even of two merger sessions with the same id.
    pending_result_ = PendingResult{merger, message.result_id, message.num_parts, {}};
  }
  if (message.num_parts != pending_result_.num_parts)
  {
    ++counters_.rejected_malformed;
    log(LogLevel::kWarn, "refused result " + std::to_string(message.result_id) +
                             ": its parts disagree on the part count");
    return std::nullopt;
  }
  pending_result_.parts[message.part] = message.placements;
  if (pending_result_.parts.size() != static_cast<std::size_t>(pending_result_.num_parts))
    return std::nullopt;
  MergeResult result;
  result.stream = stream_;
  result.merger = pending_result_.merger;
  result.result_id = pending_result_.result_id;
  for (const auto& part : pending_result_.parts)
    for (const wmm::placement_t& placement : part.second)
    {
      VertexPlacement out;
      out.appearance_map = stream_.robot_id;
      out.id = static_cast<VertexId>(placement.vertex_id);
      out.grid_map = placement.map_name;
      out.position = {placement.x, placement.y};
      out.overlap_confidence = placement.confidence;
      out.position_sigma = placement.sigma;
      result.placements.push_back(out);
    }
  pending_result_ = PendingResult{};
  latest_result_ = result;
  ++counters_.results_completed;
  return result;
}

VertexSender::VertexSender(Transport& transport, SenderOptions options)
    : impl_(std::make_unique<Impl>(transport, std::move(options)))
{
}

VertexSender::~VertexSender() = default;

void VertexSender::publishVertex(const AppearanceVertex& vertex,
                                 const std::vector<AppearanceEdge>& edges,
                                 const Bytes& thumbnail_jpeg)
{
  impl_->publishVertex(vertex, edges, thumbnail_jpeg);
}

void VertexSender::publishHeartbeat()
{
  impl_->publishHeartbeat();
}

void VertexSender::poll()
{
  impl_->poll();
}

void VertexSender::onResult(ResultCallback callback)
{
  std::lock_guard<std::mutex> lock(impl_->mutex_);
  impl_->result_callback_ = std::move(callback);
}

std::optional<MergeResult> VertexSender::latestResult() const
{
  std::lock_guard<std::mutex> lock(impl_->mutex_);
  return impl_->latest_result_;
}

SenderCounters VertexSender::counters() const
{
  std::lock_guard<std::mutex> lock(impl_->mutex_);
  return impl_->counters_;
}

StreamKey VertexSender::stream() const
{
  return impl_->stream_;
}

std::size_t VertexSender::journalSize() const
{
  std::lock_guard<std::mutex> lock(impl_->mutex_);
  return impl_->journal_.size();
}

}  // namespace wifi_map_merge::lcm_link
