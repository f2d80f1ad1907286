// VertexReceiver: the vertices held until their edges' targets arrive, bounded per stream,
// per robot and in total (Limits). Past a bound the oldest held vertex goes (counted in
// held_dropped); the robot's next heartbeat shows it missing and it is asked for again, so a
// camera robot only loses time, while a stranger's vertices with edges to ids never sent
// cannot fill the memory.
#include "vertex_receiver_impl.h"

namespace wifi_map_merge::lcm_link
{
void VertexReceiver::Impl::hold(Stream& stream, wmm::vertex_t&& message)
{
  const Limits& limits = options_.limits;
  while (stream.held.size() >= limits.max_held_vertices)
    dropOldestHeld(stream, "Limits.max_held_vertices (per stream)");
  while (held_per_robot_[stream.key.robot_id] >= limits.max_held_per_robot)
    dropOldestHeld(*oldestHolder(stream.key.robot_id), "Limits.max_held_per_robot");
  while (held_total_ >= limits.max_held_total)
    dropOldestHeld(*oldestHolder(""), "Limits.max_held_total");
  const std::int64_t id = message.vertex_id;
  const std::uint64_t arrival = ++held_arrivals_;
  stream.held.emplace(id, HeldVertex{std::move(message), arrival});
  stream.held_order.emplace(arrival, id);
  ++held_per_robot_[stream.key.robot_id];
  ++held_total_;
  ++counters_.held;
}

std::map<std::int64_t, VertexReceiver::Impl::HeldVertex>::iterator VertexReceiver::Impl::unhold(
    Stream& stream, std::map<std::int64_t, HeldVertex>::iterator it)
{
  stream.held_order.erase(it->second.arrival);
  --held_per_robot_[stream.key.robot_id];
  --held_total_;
  return stream.held.erase(it);
}

VertexReceiver::Impl::Stream* VertexReceiver::Impl::oldestHolder(const std::string& robot_id)
{
  // Streams are sorted by robot, then session: one robot's streams are one range.
  auto it = robot_id.empty() ? streams_.begin() : streams_.lower_bound(StreamKey{robot_id, 0});
  Stream* oldest = nullptr;
  for (; it != streams_.end() && (robot_id.empty() || it->first.robot_id == robot_id); ++it)
  {
    Stream& stream = it->second;
    if (stream.held_order.empty()) continue;
    if (oldest == nullptr || stream.held_order.begin()->first < oldest->held_order.begin()->first)
      oldest = &stream;
  }
  return oldest;  // never null: called only while the count it bounds is positive
}

void VertexReceiver::Impl::dropOldestHeld(Stream& stream, const char* limit)
{
  const std::int64_t id = stream.held_order.begin()->second;
  unhold(stream, stream.held.find(id));
  ++counters_.held_dropped;
  // One line for the first drop and one per thousand after: a flood must not flood the log.
  if (counters_.held_dropped % 1000 == 1)
    log(LogLevel::kWarn, "dropped held vertex " + std::to_string(id) + " of " + stream.key.str() +
                             ", the oldest held (" + limit + " reached; " +
                             std::to_string(counters_.held_dropped) + " dropped so far)");
}

}  // namespace wifi_map_merge::lcm_link
