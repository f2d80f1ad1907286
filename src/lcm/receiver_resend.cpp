// VertexReceiver: resend requests, paced (under a burst the merger asked for 4-7x
// more vertices than were missing). A gap found by a heartbeat or an edge waits resend_grace,
// as its vertex may still be in flight; then at most one request per stream is outstanding,
// for at most max_ids_per_request ids (what the sender answers at once), until all of them
// arrived (the next request goes out at once, the backoff back to its start) or its backoff
// expired (the ids still missing are asked again, the backoff doubled up to its maximum).
#include <algorithm>
#include <limits>

#include "vertex_receiver_impl.h"

namespace wifi_map_merge::lcm_link
{
void VertexReceiver::Impl::addMissing(Stream& stream, const IdRange& gap, const RangeSet& known,
                                      double now)
{
  for (const IdRange& part : known.absentIn(gap))
  {
    if (stream.fresh.empty()) stream.fresh_until = now + options_.resend_grace;
    stream.fresh.insert(part);
  }
  stream.missing.insert(gap);
}

void VertexReceiver::Impl::requestMissing(Stream& stream, double now)
{
  if (stream.superseded || stream.missing.empty()) return;
  if (!stream.fresh.empty() && now >= stream.fresh_until) stream.fresh = RangeSet();
  bool answered = true;
  for (const IdRange& range : stream.asked.ranges(std::numeric_limits<std::size_t>::max()))
    answered = answered && !stream.missing.overlaps(range);
  if (!answered && now < stream.asked_until) return;  // the outstanding request may be answered

  // The missing ids that are neither fresh nor too many for one answer.
  std::vector<IdRange> ask;
  std::uint64_t ids = 0;
  const std::size_t max_ranges = options_.limits.max_ranges_per_message;
  for (const IdRange& range : stream.missing.ranges(std::numeric_limits<std::size_t>::max()))
  {
    for (IdRange part : stream.fresh.absentIn(range))
    {
      const std::uint64_t room = options_.max_ids_per_request - ids;
      if (static_cast<std::uint64_t>(part.last - part.first) >= room)
        part.last = part.first + static_cast<std::int64_t>(room) - 1;
      ask.push_back(part);
      ids += static_cast<std::uint64_t>(part.last - part.first) + 1;
      if (ids == options_.max_ids_per_request || ask.size() == max_ranges) break;
    }
    if (ids == options_.max_ids_per_request || ask.size() == max_ranges) break;
  }
  if (ask.empty()) return;

  wmm::resend_request_t message;
  message.header = nextHeader();
  message.target_robot_id = stream.key.robot_id;
  message.target_session_id = stream.key.session_id;
  stream.asked = RangeSet();
  for (const IdRange& range : ask)
  {
    message.range_first.push_back(range.first);
    message.range_last.push_back(range.last);
    stream.asked.insert(range);
  }
  message.num_ranges = static_cast<std::int16_t>(ask.size());
  transport_.publish(options_.channels.resend, encodeSigned(message, auth_));
  ++counters_.resend_requests_sent;
  counters_.resend_ids_requested += ids;
  stream.backoff = answered || stream.backoff == 0.0
                       ? options_.resend_initial_backoff
                       : std::min(2.0 * stream.backoff, options_.resend_max_backoff);
  stream.asked_until = now + stream.backoff;
}

}  // namespace wifi_map_merge::lcm_link
