#include "wifi_map_merge/lcm/vertex_receiver.h"

#include <algorithm>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include "vertex_receiver_impl.h"

namespace wifi_map_merge::lcm_link
{
namespace
{
bool inRanges(std::int64_t id, const std::vector<std::int64_t>& first,
              const std::vector<std::int64_t>& last)
{
  const auto it = std::upper_bound(first.begin(), first.end(), id);
  if (it == first.begin()) return false;
  return last[static_cast<std::size_t>(it - first.begin()) - 1] >= id;
}
}  // namespace

VertexReceiver::Impl::Impl(Transport& transport, ReceiverOptions options)
    : transport_(transport),
      options_(std::move(options)),
      auth_(options_.key),
      replay_(options_.limits.max_streams)
{
  validateIdentity("ReceiverOptions", options_.robot_id, options_.session_id, options_.limits);
  if (!(options_.resend_initial_backoff > 0.0) ||
      options_.resend_max_backoff < options_.resend_initial_backoff)
    throw std::invalid_argument(
        "ReceiverOptions.resend_initial_backoff must be > 0 and <= resend_max_backoff");
  if (!(options_.resend_grace >= 0.0))
    throw std::invalid_argument("ReceiverOptions.resend_grace must be >= 0");
  if (options_.max_ids_per_request == 0)
    throw std::invalid_argument("ReceiverOptions.max_ids_per_request must be > 0");
  const Limits& limits = options_.limits;
  const std::pair<const char*, std::size_t> positive[] = {
      {"max_streams", limits.max_streams},
      {"max_streams_without_key", limits.max_streams_without_key},
      {"max_held_vertices", limits.max_held_vertices},
      {"max_held_per_robot", limits.max_held_per_robot},
      {"max_held_total", limits.max_held_total}};
  for (const auto& [name, value] : positive)
    if (value == 0)
      throw std::invalid_argument(std::string("ReceiverOptions.limits.") + name + " must be > 0");
  if (options_.session_id == 0) options_.session_id = newSessionId();
  if (!options_.logger) options_.logger = stderrLogger();
  if (!options_.clock) options_.clock = steadyClock();
  self_ = {options_.robot_id, options_.session_id};
  transport_.subscribe(options_.channels.vertex,
                       [this](const std::string&, const std::uint8_t* data, std::size_t size)
                       { handleVertex(data, size); });
  transport_.subscribe(options_.channels.heartbeat,
                       [this](const std::string&, const std::uint8_t* data, std::size_t size)
                       { handleHeartbeat(data, size); });
}

void VertexReceiver::Impl::log(LogLevel level, const std::string& text) const
{
  options_.logger(level, "receiver: " + text);
}

wmm::header_t VertexReceiver::Impl::nextHeader()
{
  wmm::header_t header;
  header.robot_id = self_.robot_id;
  header.session_id = self_.session_id;
  header.sequence = ++sequence_;
  header.tag_size = 0;
  return header;
}

bool VertexReceiver::Impl::admit(const wmm::header_t& header, DecodeStatus status,
                                 const std::string& why, const char* what)
{
  return admitMessage(header, status, why, what, replay_, counters_,
                      [this](LogLevel level, const std::string& text) { log(level, text); });
}

VertexReceiver::Impl::Stream* VertexReceiver::Impl::findOrCreateStream(const wmm::header_t& header,
                                                                       Events& events)
{
  const StreamKey key{header.robot_id, header.session_id};
  auto found = streams_.find(key);
  if (found != streams_.end()) return &found->second;
  // Without a key anyone can start streams: at most max_streams_without_key robots (a
  // restarted robot's new session replaces its old one there, so restarts do not count).
  const bool keyless = !auth_.enabled() && newest_session_.count(key.robot_id) == 0 &&
                       newest_session_.size() >= options_.limits.max_streams_without_key;
  if (streams_.size() >= options_.limits.max_streams || keyless)
  {
    // One line per refused stream would let a flood of new streams flood the log.
    if (++counters_.rejected_limits % 1000 == 1)
      log(LogLevel::kError,
          "refused stream " + key.str() + ": already " + std::to_string(streams_.size()) +
              " streams (Limits." +
              (keyless ? "max_streams_without_key robots and no team key" : "max_streams") + "; " +
              std::to_string(counters_.rejected_limits) + " refusals so far)");
    return nullptr;
  }
  return &createStream(key, events);
}

VertexReceiver::Impl::Stream& VertexReceiver::Impl::createStream(const StreamKey& key,
                                                                 Events& events)
{
  Stream& stream = streams_[key];
  stream.key = key;
  ++counters_.streams;
  std::optional<StreamKey> superseded;
  const auto newest = newest_session_.find(key.robot_id);
  if (newest == newest_session_.end() || newest->second < key.session_id)
  {
    if (newest != newest_session_.end())
    {
      superseded = StreamKey{key.robot_id, newest->second};
      streams_[*superseded].superseded = true;
      ++counters_.sessions_superseded;
    }
    newest_session_[key.robot_id] = key.session_id;
  }
  else
  {
    stream.superseded = true;  // a late start of a session older than one we know
    ++counters_.sessions_superseded;
  }
  log(LogLevel::kInfo, "new stream " + key.str() +
                           (superseded ? ", supersedes " + superseded->str() : std::string()));
  events.sessions.emplace_back(key, superseded);
  return stream;
}

void VertexReceiver::Impl::addDelivered(const StreamKey& key, const std::vector<std::int64_t>& ids)
{
  Events events;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = streams_.find(key);
    Stream& stream = found != streams_.end() ? found->second : createStream(key, events);
    for (const std::int64_t id : ids)
    {
      stream.delivered.insert(id);
      stream.missing.erase(id);
      const auto held = stream.held.find(id);
      if (held != stream.held.end()) unhold(stream, held);
    }
    releaseHeld(stream, events);
    events.vertex_callback = vertex_callback_;
    events.session_callback = session_callback_;
  }
  fire(events);
}

void VertexReceiver::Impl::handleVertex(const std::uint8_t* data, std::size_t size)
{
  wmm::vertex_t message;
  std::string why;
  const DecodeStatus status =
      decodeChecked(data, size, options_.limits, auth_, message, why, checkVertex);
  Events events;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.received;
    if (!admit(message.header, status, why, "vertex")) return;
    Stream* stream = findOrCreateStream(message.header, events);
    if (stream != nullptr)
    {
      stream->heard = true;
      acceptVertex(*stream, std::move(message), events);
    }
    events.vertex_callback = vertex_callback_;
    events.session_callback = session_callback_;
  }
  fire(events);
}

void VertexReceiver::Impl::acceptVertex(Stream& stream, wmm::vertex_t&& message, Events& events)
{
  const std::int64_t id = message.vertex_id;
  if (stream.delivered.count(id) != 0 || stream.held.count(id) != 0)
  {
    ++counters_.duplicates;
    return;
  }
  if (stream.delivered.size() + stream.held.size() >= options_.limits.max_vertices_per_stream)
  {
    ++counters_.rejected_limits;
    log(LogLevel::kError, "refused vertex " + std::to_string(id) + " of " + stream.key.str() +
                              ": Limits.max_vertices_per_stream reached");
    return;
  }
  stream.missing.erase(id);
  std::vector<std::int64_t> absent;
  for (const std::int64_t target : message.edge_target)
    if (stream.delivered.count(target) == 0) absent.push_back(target);
  if (absent.empty())
  {
    deliver(stream, message, events);
    releaseHeld(stream, events);
    return;
  }
  // Edges only point to vertices the sender published before, so the absent ones are lost
  // or late: hold this vertex and ask for them.
  const double now = options_.clock();
  for (const std::int64_t target : absent)
    if (stream.held.count(target) == 0) addMissing(stream, {target, target}, stream.missing, now);
  hold(stream, std::move(message));
}

void VertexReceiver::Impl::deliver(Stream& stream, const wmm::vertex_t& message, Events& events)
{
  stream.delivered.insert(message.vertex_id);
  ++counters_.delivered;
  events.vertices.push_back(
      {stream.key, toAppearanceVertex(message), toAppearanceEdges(message), message.thumbnail});
}

void VertexReceiver::Impl::releaseHeld(Stream& stream, Events& events)
{
  // Targets have smaller ids, so one pass in id order releases whole chains.
  for (auto it = stream.held.begin(); it != stream.held.end();)
  {
    const auto& targets = it->second.message.edge_target;
    const bool ready =
        std::all_of(targets.begin(), targets.end(),
                    [&stream](std::int64_t t) { return stream.delivered.count(t) != 0; });
    if (!ready)
    {
      ++it;
      continue;
    }
    deliver(stream, it->second.message, events);
    it = unhold(stream, it);
  }
}

void VertexReceiver::Impl::handleHeartbeat(const std::uint8_t* data, std::size_t size)
{
  wmm::heartbeat_t message;
  std::string why;
  const DecodeStatus status =
      decodeChecked(data, size, options_.limits, auth_, message, why, checkHeartbeat);
  Events events;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++counters_.received;
    if (!admit(message.header, status, why, "heartbeat")) return;
    Stream* stream = findOrCreateStream(message.header, events);
    if (stream != nullptr)
    {
      stream->heard = true;
      applyHeartbeat(*stream, message, events);
    }
    events.vertex_callback = vertex_callback_;
    events.session_callback = session_callback_;
  }
  fire(events);
}

void VertexReceiver::Impl::applyHeartbeat(Stream& stream, const wmm::heartbeat_t& message,
                                          Events& events)
{
  ++counters_.heartbeats;
  const double now = options_.clock();
  stream.announced = message.vertex_count;
  stream.result_id_received = std::max(stream.result_id_received, message.result_id_received);
  stream.announced_digest.assign(message.ranges_digest, message.ranges_digest + 32);
  if (message.num_ranges > 0 || message.total_ranges == 0)
  {
    // The ids this page speaks for: everything from the previous page's end to its own end.
    const bool first_page = message.first_range_index == 0;
    const bool last_page = message.first_range_index + message.num_ranges == message.total_ranges;
    const std::int64_t span_first = first_page ? 0 : message.range_first.front();
    const std::int64_t span_last =
        last_page ? std::numeric_limits<std::int64_t>::max() : message.range_last.back();
    const RangeSet known = stream.missing;  // gaps not in it are new: maybe still in flight
    stream.missing.eraseSpan(span_first, span_last);
    for (int i = 0; i < message.num_ranges; ++i)
      for (const IdRange& gap : missingIn({message.range_first[i], message.range_last[i]},
                                          stream.delivered, options_.limits.max_ranges_per_message))
        addMissing(stream, gap, known, now);
    for (auto& [id, entry] : stream.held)
    {
      wmm::vertex_t& held = entry.message;
      stream.missing.erase(id);
      // An edge to an id this page says was never sent can never be satisfied.
      for (std::size_t e = 0; e < held.edge_target.size();)
      {
        const std::int64_t target = held.edge_target[e];
        if (target < span_first || target > span_last || stream.delivered.count(target) != 0 ||
            inRanges(target, message.range_first, message.range_last))
        {
          ++e;
          continue;
        }
        ++counters_.edges_rejected;
        log(LogLevel::kWarn, "vertex " + std::to_string(id) + " of " + stream.key.str() +
                                 ": dropped its edge to " + std::to_string(target) +
                                 ", a vertex the robot never sent");
        held.edge_target.erase(held.edge_target.begin() + static_cast<long>(e));
        held.edge_weight.erase(held.edge_weight.begin() + static_cast<long>(e));
        held.num_edges = static_cast<std::int16_t>(held.edge_target.size());
        stream.missing.erase(target);
      }
    }
    releaseHeld(stream, events);
  }
  requestMissing(stream, now);
  if (message.result_id_received < stream.result_id)
    repeatResult(stream, now);
  else if (message.result_id_received > stream.result_id)
    outbidResult(stream, now);
}

void VertexReceiver::Impl::poll()
{
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = options_.clock();
  for (auto& entry : streams_) requestMissing(entry.second, now);
}

void VertexReceiver::Impl::fire(Events& events)
{
  if (events.session_callback)
    for (const auto& [stream, superseded] : events.sessions)
      events.session_callback(stream, superseded);
  if (events.vertex_callback)
    for (const ReceivedVertex& vertex : events.vertices) events.vertex_callback(vertex);
}

VertexReceiver::VertexReceiver(Transport& transport, ReceiverOptions options)
    : impl_(std::make_unique<Impl>(transport, std::move(options)))
{
}

VertexReceiver::~VertexReceiver() = default;

void VertexReceiver::addDelivered(const StreamKey& stream, const std::vector<std::int64_t>& ids)
{
  impl_->addDelivered(stream, ids);
}

void VertexReceiver::onVertex(VertexCallback callback)
{
  std::lock_guard<std::mutex> lock(impl_->mutex_);
  impl_->vertex_callback_ = std::move(callback);
}

void VertexReceiver::onSession(SessionCallback callback)
{
  std::lock_guard<std::mutex> lock(impl_->mutex_);
  impl_->session_callback_ = std::move(callback);
}

std::int64_t VertexReceiver::publishResult(const StreamKey& stream,
                                           const std::vector<VertexPlacement>& placements)
{
  return impl_->publishResult(stream, placements);
}

void VertexReceiver::poll()
{
  impl_->poll();
}

ReceiverCounters VertexReceiver::counters() const
{
  std::lock_guard<std::mutex> lock(impl_->mutex_);
  return impl_->counters_;
}

std::vector<StreamStatus> VertexReceiver::streams() const
{
  return impl_->streams();
}

}  // namespace wifi_map_merge::lcm_link
