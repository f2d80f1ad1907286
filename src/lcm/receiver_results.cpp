// VertexReceiver: merge results (split into parts, repeated until acknowledged) and the
// per-stream status.
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "vertex_receiver_impl.h"

namespace wifi_map_merge::lcm_link
{
std::int64_t VertexReceiver::Impl::publishResult(const StreamKey& key,
                                                 const std::vector<VertexPlacement>& placements)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const auto found = streams_.find(key);
  if (found == streams_.end())
    throw std::invalid_argument("publishResult: unknown stream " + key.str());
  Stream& stream = found->second;
  // Above what this stream got from us and from any merger before us: a restarted merger
  // starts at 1 again otherwise, and the robot would keep the dead merger's larger id.
  const std::int64_t result_id = std::max(stream.result_id, stream.result_id_received) + 1;
  if (result_id <= 0)
    throw std::invalid_argument("publishResult for " + key.str() + ": result ids exhausted");
  const std::size_t per_part = options_.limits.max_placements_per_part;
  const std::size_t num_parts =
      std::max<std::size_t>(1, (placements.size() + per_part - 1) / per_part);
  if (num_parts > options_.limits.max_result_parts)
    throw std::invalid_argument("publishResult: " + std::to_string(placements.size()) +
                                " placements need more than Limits.max_result_parts parts");
  std::vector<wmm::result_t> parts(num_parts);
  for (std::size_t p = 0; p < num_parts; ++p)
  {
    wmm::result_t& part = parts[p];
    part.header.robot_id = self_.robot_id;  // sized like the header repeatResult() writes
    part.header.session_id = self_.session_id;
    part.header.sequence = 1;
    part.header.tag_size = 0;
    part.target_robot_id = key.robot_id;
    part.target_session_id = key.session_id;
    part.result_id = result_id;
    part.part = static_cast<std::int16_t>(p);
    part.num_parts = static_cast<std::int16_t>(num_parts);
    const std::size_t end = std::min(placements.size(), (p + 1) * per_part);
    for (std::size_t i = p * per_part; i < end; ++i)
    {
      const VertexPlacement& in = placements[i];
      wmm::placement_t out;
      out.vertex_id = static_cast<std::int64_t>(in.id);
      out.map_name = in.grid_map;
      out.x = in.placed() ? in.position.x() : 0.0;
      out.y = in.placed() ? in.position.y() : 0.0;
      out.confidence = in.overlap_confidence;
      out.sigma = in.position_sigma;
      part.placements.push_back(out);
    }
    part.num_placements = static_cast<std::int16_t>(part.placements.size());
    const std::string error = checkResult(part, options_.limits);
    if (!error.empty())
      throw std::invalid_argument("publishResult for " + key.str() + ": " + error);
    if (static_cast<std::size_t>(part.getEncodedSize()) + kTagSize >
        options_.limits.max_message_bytes)
      throw std::invalid_argument("publishResult for " + key.str() +
                                  ": a part exceeds Limits.max_message_bytes");
  }
  stream.result_id = result_id;
  stream.result_parts = std::move(parts);
  stream.next_result_repeat = 0.0;
  repeatResult(stream, options_.clock());
  return stream.result_id;
}

void VertexReceiver::Impl::outbidResult(Stream& stream, double now)
{
  // The robot holds a result with a larger id than our latest: an earlier merger session's.
  // Ours is newer, so it goes out again under the next id, or the robot would keep the old one.
  if (stream.result_parts.empty() ||
      stream.result_id_received == std::numeric_limits<std::int64_t>::max())
    return;
  stream.result_id = stream.result_id_received + 1;
  for (wmm::result_t& part : stream.result_parts) part.result_id = stream.result_id;
  // Within result_repeat_interval as any repeat: forged heartbeats cannot make it a flood.
  log(LogLevel::kInfo,
      stream.key.str() + " holds result " + std::to_string(stream.result_id_received) +
          " of an earlier merger session: ours goes out as " + std::to_string(stream.result_id));
  repeatResult(stream, now);
}

void VertexReceiver::Impl::repeatResult(Stream& stream, double now)
{
  if (stream.result_id == 0 || now < stream.next_result_repeat) return;
  for (wmm::result_t& part : stream.result_parts)
  {
    part.header = nextHeader();
    transport_.publish(options_.channels.result, encodeSigned(part, auth_));
    ++counters_.results_published;
  }
  stream.next_result_repeat = now + options_.result_repeat_interval;
}

std::vector<StreamStatus> VertexReceiver::Impl::streams() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<StreamStatus> out;
  for (const auto& [key, stream] : streams_)
  {
    StreamStatus status;
    status.stream = key;
    status.delivered = stream.delivered.size();
    status.held = stream.held.size();
    status.announced = stream.announced;
    status.in_sync = stream.announced >= 0 &&
                     static_cast<std::int64_t>(stream.delivered.size()) == stream.announced &&
                     rangesDigest(toRanges(stream.delivered)) == stream.announced_digest;
    status.superseded = stream.superseded;
    status.heard = stream.heard;
    status.missing = stream.missing.ranges(std::numeric_limits<std::size_t>::max());
    status.result_id = stream.result_id;
    status.result_id_received = stream.result_id_received;
    out.push_back(status);
  }
  return out;
}

}  // namespace wifi_map_merge::lcm_link
