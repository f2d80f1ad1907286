// Template definitions of codec.h; include codec.h instead.
#pragma once

#include <algorithm>
#include <exception>

namespace wifi_map_merge::lcm_link
{
namespace detail
{
template <class Message>
Bytes encodeLcm(const Message& message)
{
  Bytes bytes(static_cast<std::size_t>(message.getEncodedSize()));
  message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}
}  // namespace detail

template <class Message>
Bytes encodeSigned(Message& message, const Authenticator& auth)
{
  message.header.tag.clear();
  message.header.tag_size = 0;
  if (!auth.enabled()) return detail::encodeLcm(message);
  message.header.tag = auth.tag(detail::encodeLcm(message));
  message.header.tag_size = static_cast<std::int16_t>(message.header.tag.size());
  return detail::encodeLcm(message);
}

template <class Message>
DecodeStatus decodeVerified(const std::uint8_t* data, std::size_t size, const Limits& limits,
                            const Authenticator& auth, Message& message, std::string& why)
{
  if (size > limits.max_message_bytes)
  {
    why = "message of " + std::to_string(size) + " bytes, above the limit of " +
          std::to_string(limits.max_message_bytes);
    return DecodeStatus::kMalformed;
  }
  try
  {
    // Generated decoders resize vectors from counts before checking the remaining length;
    // all counts are int16_t, so the worst is a few MB, and a negative count throws.
    const int used = message.decode(data, 0, static_cast<int>(size));
    if (used < 0 || static_cast<std::size_t>(used) != size)
    {
      why = used < 0 ? "not a valid " + std::string(Message::getTypeName()) + " encoding"
                     : "trailing bytes after a " + std::string(Message::getTypeName());
      return DecodeStatus::kMalformed;
    }
  }
  catch (const std::exception& error)
  {
    why = std::string("not a valid ") + Message::getTypeName() + " encoding (" + error.what() + ")";
    return DecodeStatus::kMalformed;
  }
  why = checkHeader(message.header, limits);
  if (!why.empty()) return DecodeStatus::kMalformed;
  // Decoders skip some bytes (a string's terminating NUL): demand the one canonical encoding,
  // so that no byte of a datagram escapes the tag check below.
  const Bytes canonical = detail::encodeLcm(message);
  if (canonical.size() != size || !std::equal(canonical.begin(), canonical.end(), data))
  {
    why = std::string("non-canonical ") + Message::getTypeName() + " encoding";
    return DecodeStatus::kMalformed;
  }
  if (!auth.enabled()) return DecodeStatus::kOk;
  if (message.header.tag.empty())
  {
    why = "no authentication tag, and the team key requires one";
    return DecodeStatus::kBadTag;
  }
  const Bytes tag = message.header.tag;
  message.header.tag.clear();
  message.header.tag_size = 0;
  // LCM encodings are canonical, so the re-encoded message is the one the sender signed.
  const bool good = auth.verify(detail::encodeLcm(message), tag);
  message.header.tag = tag;
  message.header.tag_size = static_cast<std::int16_t>(tag.size());
  if (!good)
  {
    why = "authentication tag does not match (altered, forged or another key)";
    return DecodeStatus::kBadTag;
  }
  return DecodeStatus::kOk;
}

/// decodeVerified, then the message type's own content check (checkVertex, checkHeartbeat, ...).
template <class Message, class Check>
DecodeStatus decodeChecked(const std::uint8_t* data, std::size_t size, const Limits& limits,
                           const Authenticator& auth, Message& message, std::string& why,
                           Check check)
{
  const DecodeStatus status = decodeVerified(data, size, limits, auth, message, why);
  if (status != DecodeStatus::kOk) return status;
  why = check(message, limits);
  return why.empty() ? DecodeStatus::kOk : DecodeStatus::kMalformed;
}

template <class Counters, class Log>
bool admitMessage(const wmm::header_t& header, DecodeStatus status, const std::string& why,
                  const char* what, ReplayGuard& replay, Counters& counters, const Log& log)
{
  if (status != DecodeStatus::kOk)
  {
    ++(status == DecodeStatus::kBadTag ? counters.rejected_auth : counters.rejected_malformed);
    log(LogLevel::kWarn, std::string("refused ") + what + ": " + why);
    return false;
  }
  if (!replay.accept(header.robot_id, header.session_id, header.sequence))
  {
    ++counters.replayed;
    log(LogLevel::kDebug, std::string("dropped ") + what + " of " + header.robot_id + "/" +
                              std::to_string(header.session_id) + " #" +
                              std::to_string(header.sequence) + ": sequence seen before");
    return false;
  }
  return true;
}

}  // namespace wifi_map_merge::lcm_link
