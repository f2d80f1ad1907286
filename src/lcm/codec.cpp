#include "wifi_map_merge/lcm/codec.h"

#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>

namespace wifi_map_merge::lcm_link
{
namespace
{
std::string countError(const char* what, long count, std::size_t limit)
{
  if (count < 0) return std::string("negative ") + what + " count " + std::to_string(count);
  if (static_cast<std::size_t>(count) > limit)
    return std::to_string(count) + " " + what + ", above the limit of " + std::to_string(limit);
  return "";
}

/// Printable ASCII without ',' (it would break the CSV files of the contract).
bool isValidText(const std::string& text, std::size_t max_length)
{
  if (text.empty() || text.size() > max_length) return false;
  for (const char c : text)
    if (c < 0x21 || c > 0x7e || c == ',') return false;
  return true;
}

bool isValidMapName(const std::string& name, std::size_t max_length)
{
  return name.empty() || isValidRobotId(name, max_length);
}
}  // namespace

bool StreamKey::operator<(const StreamKey& other) const
{
  return std::tie(robot_id, session_id) < std::tie(other.robot_id, other.session_id);
}

bool StreamKey::operator==(const StreamKey& other) const
{
  return robot_id == other.robot_id && session_id == other.session_id;
}

std::string StreamKey::str() const
{
  return robot_id + "/" + std::to_string(session_id);
}

bool isValidRobotId(const std::string& id, std::size_t max_length)
{
  if (id.empty() || id.size() > max_length) return false;
  for (const char c : id)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

void validateIdentity(const std::string& options, const std::string& robot_id,
                      std::int64_t session_id, const Limits& limits)
{
  if (!isValidRobotId(robot_id, limits.max_text_length))
    throw std::invalid_argument(options + ".robot_id '" + robot_id + "' is not [a-z0-9_]+");
  if (session_id < 0) throw std::invalid_argument(options + ".session_id must not be negative");
}

bool looksLikeJpeg(const std::vector<std::uint8_t>& bytes)
{
  return bytes.size() >= 4 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF;
}

std::optional<std::pair<std::string, std::int64_t>> peekTarget(const std::uint8_t* data,
                                                               std::size_t size)
{
  // LCM lays the fields out in order, big-endian, after an 8-byte fingerprint: the header's
  // robot_id (int32 length with its NUL, the bytes, the NUL), session_id and sequence (int64),
  // tag_size (int16) and the tag; then target_robot_id and target_session_id.
  std::size_t at = 8;
  const auto readBigEndian = [&](std::size_t bytes, std::uint64_t& value)
  {
    if (at + bytes > size) return false;
    value = 0;
    for (std::size_t i = 0; i < bytes; ++i) value = (value << 8) | data[at + i];
    at += bytes;
    return true;
  };
  std::uint64_t length = 0, tag_size = 0, session = 0;
  if (!readBigEndian(4, length) || length < 1 || length > (1u << 30)) return std::nullopt;
  at += length + 16;  // robot_id, session_id, sequence
  if (!readBigEndian(2, tag_size) || tag_size >= (1u << 15)) return std::nullopt;  // int16 >= 0
  at += tag_size;
  if (!readBigEndian(4, length) || length < 1 || length > (1u << 30) || at + length > size)
    return std::nullopt;
  std::string target(reinterpret_cast<const char*>(data + at), length - 1);
  at += length;
  if (!readBigEndian(8, session)) return std::nullopt;
  return std::make_pair(std::move(target), static_cast<std::int64_t>(session));
}

std::string checkHeader(const wmm::header_t& header, const Limits& limits)
{
  if (!isValidRobotId(header.robot_id, limits.max_text_length))
    return "robot id is not [a-z0-9_]+ of at most " + std::to_string(limits.max_text_length) +
           " characters";
  if (header.session_id <= 0)
    return "session id " + std::to_string(header.session_id) + " is not positive";
  if (header.sequence <= 0)
    return "sequence " + std::to_string(header.sequence) + " is not positive";
  if (header.tag_size != 0 && static_cast<std::size_t>(header.tag_size) != kTagSize)
    return "authentication tag of " + std::to_string(header.tag_size) + " bytes, not 0 or 32";
  return "";
}

std::string checkVertex(const wmm::vertex_t& message, const Limits& limits)
{
  const std::string id = "vertex " + std::to_string(message.vertex_id);
  if (message.vertex_id < 0) return id + ": negative id";
  if (!std::isfinite(message.stamp)) return id + ": stamp is not finite";
  std::string error = countError("readings", message.num_readings, limits.max_readings);
  if (error.empty()) error = countError("edges", message.num_edges, limits.max_edges);
  if (error.empty())
    error = countError("thumbnail bytes", message.thumbnail_size, limits.max_thumbnail_bytes);
  if (!error.empty()) return id + ": " + error;
  std::set<std::string> bssids;
  for (int i = 0; i < message.num_readings; ++i)
  {
    const std::string& bssid = message.bssid[i];
    const double rssi = message.rssi[i];
    if (!isValidText(bssid, limits.max_text_length))
      return id + ": reading " + std::to_string(i) + " has an empty or unprintable BSSID";
    if (!bssids.insert(bssid).second) return id + ": BSSID " + bssid + " heard twice";
    if (!std::isfinite(rssi) || rssi < kMinRssi || rssi > kMaxRssi)
      return id + ": RSSI " + std::to_string(rssi) + " of " + bssid + " is outside [-120, 0]";
  }
  std::set<std::int64_t> targets;
  for (int i = 0; i < message.num_edges; ++i)
  {
    const std::int64_t target = message.edge_target[i];
    const double weight = message.edge_weight[i];
    if (target < 0 || target >= message.vertex_id)
      return id + ": edge to " + std::to_string(target) +
             ", not an earlier vertex (edges go to smaller ids)";
    if (!targets.insert(target).second)
      return id + ": edge to " + std::to_string(target) + " twice";
    if (!std::isfinite(weight) || weight <= 0.0)
      return id + ": edge to " + std::to_string(target) + " has weight " + std::to_string(weight) +
             ", not > 0";
  }
  if (message.thumbnail_size > 0 && !looksLikeJpeg(message.thumbnail))
    return id + ": thumbnail is not a JPEG";
  return "";
}

std::string checkRanges(const std::vector<std::int64_t>& first,
                        const std::vector<std::int64_t>& last, const Limits& limits)
{
  std::string error =
      countError("ranges", static_cast<long>(first.size()), limits.max_ranges_per_message);
  if (!error.empty()) return error;
  if (first.size() != last.size()) return "range lists of different lengths";
  for (std::size_t i = 0; i < first.size(); ++i)
  {
    if (first[i] < 0 || last[i] < first[i])
      return "range " + std::to_string(i) + " [" + std::to_string(first[i]) + ", " +
             std::to_string(last[i]) + "] is empty or negative";
    if (i > 0 && first[i] <= last[i - 1])
      return "ranges are not sorted and disjoint at range " + std::to_string(i);
  }
  return "";
}

std::string checkHeartbeat(const wmm::heartbeat_t& message, const Limits& limits)
{
  const std::string error = checkRanges(message.range_first, message.range_last, limits);
  if (!error.empty()) return "heartbeat: " + error;
  if (message.vertex_count < 0 ||
      static_cast<std::uint64_t>(message.vertex_count) > limits.max_vertices_per_stream)
    return "heartbeat: vertex count " + std::to_string(message.vertex_count) +
           " is negative or above the limit";
  if (message.total_ranges < 0 || message.first_range_index < 0 ||
      static_cast<long>(message.first_range_index) + message.num_ranges > message.total_ranges)
    return "heartbeat: range page does not fit in the announced range count";
  std::uint64_t ids_in_page = 0;
  for (int i = 0; i < message.num_ranges; ++i)
  {
    ids_in_page += static_cast<std::uint64_t>(message.range_last[i] - message.range_first[i]) + 1;
    if (ids_in_page > static_cast<std::uint64_t>(message.vertex_count))
      return "heartbeat: ranges hold more ids than the vertex count";
    if (message.range_last[i] > message.highest_vertex_id)
      return "heartbeat: range above the highest vertex id";
  }
  if ((message.vertex_count == 0) != (message.total_ranges == 0))
    return "heartbeat: vertex count and range count disagree";
  if (message.result_id_received < -1) return "heartbeat: result id received below -1";
  return "";
}

std::string checkResend(const wmm::resend_request_t& message, const Limits& limits)
{
  if (!isValidRobotId(message.target_robot_id, limits.max_text_length) ||
      message.target_session_id <= 0)
    return "resend request: invalid target stream";
  const std::string error = checkRanges(message.range_first, message.range_last, limits);
  return error.empty() ? "" : "resend request: " + error;
}

std::string checkResult(const wmm::result_t& message, const Limits& limits)
{
  if (!isValidRobotId(message.target_robot_id, limits.max_text_length) ||
      message.target_session_id <= 0)
    return "result: invalid target stream";
  if (message.result_id <= 0)
    return "result: result id " + std::to_string(message.result_id) + " is not positive";
  if (message.num_parts <= 0 ||
      static_cast<std::size_t>(message.num_parts) > limits.max_result_parts || message.part < 0 ||
      message.part >= message.num_parts)
    return "result: part " + std::to_string(message.part) + " of " +
           std::to_string(message.num_parts) + " is out of range";
  const std::string error =
      countError("placements", message.num_placements, limits.max_placements_per_part);
  if (!error.empty()) return "result: " + error;
  for (const wmm::placement_t& placement : message.placements)
  {
    const std::string id = "result: vertex " + std::to_string(placement.vertex_id);
    if (placement.vertex_id < 0) return id + " has a negative id";
    if (!isValidMapName(placement.map_name, limits.max_text_length))
      return id + ": map name is not [a-z0-9_]*";
    if (!std::isfinite(placement.x) || !std::isfinite(placement.y) ||
        !std::isfinite(placement.sigma) || placement.sigma < 0.0)
      return id + ": position or sigma is not finite and non-negative";
    if (!std::isfinite(placement.confidence) || placement.confidence < 0.0 ||
        placement.confidence > 1.0)
      return id + ": confidence is outside [0, 1]";
  }
  return "";
}

AppearanceVertex toAppearanceVertex(const wmm::vertex_t& message)
{
  AppearanceVertex vertex;
  vertex.id = static_cast<VertexId>(message.vertex_id);
  vertex.stamp = message.stamp;
  for (int i = 0; i < message.num_readings; ++i)
    vertex.readings.push_back({message.bssid[i], message.rssi[i]});
  return vertex;
}

std::vector<AppearanceEdge> toAppearanceEdges(const wmm::vertex_t& message)
{
  std::vector<AppearanceEdge> edges;
  for (int i = 0; i < message.num_edges; ++i)
    edges.push_back({static_cast<VertexId>(message.vertex_id),
                     static_cast<VertexId>(message.edge_target[i]), message.edge_weight[i]});
  return edges;
}

}  // namespace wifi_map_merge::lcm_link
