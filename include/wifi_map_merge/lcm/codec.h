// Between the wire and the engine: signing and verifying wmm messages, decoding them without
// trusting a byte, and checking every field against the contract (shared/contract/FORMATS.md)
// and the Limits. Each check returns an empty string or the reason a message is refused.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <wmm/heartbeat_t.hpp>
#include <wmm/resend_request_t.hpp>
#include <wmm/result_t.hpp>
#include <wmm/vertex_t.hpp>

#include "wifi_map_merge/core/wifi_types.h"
#include "wifi_map_merge/lcm/auth.h"
#include "wifi_map_merge/lcm/options.h"
#include "wifi_map_merge/lcm/replay_window.h"

namespace wifi_map_merge::lcm_link
{
enum class DecodeStatus
{
  kOk,
  kMalformed,  ///< not a message of this type, or a field breaks the rules
  kBadTag      ///< authentication on and the tag is missing or wrong
};

/// Fills header.tag (or leaves it empty when auth is off) and encodes.
template <class Message>
Bytes encodeSigned(Message& message, const Authenticator& auth);

/// Decodes exactly `size` bytes, checks the header and, when auth is on, the tag. `why` gets
/// the reason of a refusal. Never throws.
template <class Message>
DecodeStatus decodeVerified(const std::uint8_t* data, std::size_t size, const Limits& limits,
                            const Authenticator& auth, Message& message, std::string& why);

/// The (target robot, target session) of an encoded result_t or resend_request_t, read in place
/// without decoding the rest or checking its tag; nullopt when they cannot be read there (the
/// full decode then says what is wrong). Every camera robot hears every robot's results on one
/// channel: decoding and verifying the others' cost each of N robots N times its own work.
std::optional<std::pair<std::string, std::int64_t>> peekTarget(const std::uint8_t* data,
                                                               std::size_t size);

std::string checkHeader(const wmm::header_t& header, const Limits& limits);
/// `[a-z0-9_]+` up to max_length: robot ids become appearance-map names.
bool isValidRobotId(const std::string& id, std::size_t max_length);
/// Throws std::invalid_argument naming `<options>.robot_id` or `<options>.session_id`.
void validateIdentity(const std::string& options, const std::string& robot_id,
                      std::int64_t session_id, const Limits& limits);
std::string checkVertex(const wmm::vertex_t& message, const Limits& limits);
std::string checkHeartbeat(const wmm::heartbeat_t& message, const Limits& limits);
std::string checkResend(const wmm::resend_request_t& message, const Limits& limits);
std::string checkResult(const wmm::result_t& message, const Limits& limits);
/// Shared by heartbeat and resend: sorted, disjoint, non-negative, equal lengths.
std::string checkRanges(const std::vector<std::int64_t>& first,
                        const std::vector<std::int64_t>& last, const Limits& limits);
bool looksLikeJpeg(const std::vector<std::uint8_t>& bytes);

/// After decodeChecked, what every received message passes: a refusal (bad tag, malformed)
/// or a replayed sequence is counted and logged, and false says to drop the message.
/// `Counters` has rejected_auth, rejected_malformed and replayed; log(LogLevel, text).
template <class Counters, class Log>
bool admitMessage(const wmm::header_t& header, DecodeStatus status, const std::string& why,
                  const char* what, ReplayGuard& replay, Counters& counters, const Log& log);

AppearanceVertex toAppearanceVertex(const wmm::vertex_t& message);
/// Edges of the message as engine edges, source = the message's vertex.
std::vector<AppearanceEdge> toAppearanceEdges(const wmm::vertex_t& message);

}  // namespace wifi_map_merge::lcm_link

#include "wifi_map_merge/lcm/codec_impl.h"
