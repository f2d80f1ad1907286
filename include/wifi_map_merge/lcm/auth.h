// Optional HMAC-SHA256 authentication of every wmm message with a team key, and the
// key-file rules. OpenSSL does the cryptography.
#pragma once

#include <stdexcept>
#include <string>

#include "wifi_map_merge/lcm/transport.h"

namespace wifi_map_merge::lcm_link
{
constexpr std::size_t kTagSize = 32;     // HMAC-SHA256
constexpr std::size_t kMinKeySize = 16;  // shorter keys are refused as guessable
constexpr std::size_t kMaxKeySize = 4096;

class KeyFileError : public std::runtime_error
{
 public:
  KeyFileError(const std::string& path, const std::string& reason);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// The key is the file's bytes minus one trailing "\n" or "\r\n". Refused (KeyFileError naming
/// the file): missing, not a regular file, readable or writable by group or others, empty,
/// shorter than kMinKeySize or longer than kMaxKeySize.
Bytes loadTeamKey(const std::string& path);

class Authenticator
{
 public:
  /// An empty key disables authentication: no tag is written and none is required.
  explicit Authenticator(Bytes key = {});
  bool enabled() const { return !key_.empty(); }
  Bytes tag(const Bytes& message) const;
  /// Constant-time comparison.
  bool verify(const Bytes& message, const Bytes& tag) const;

 private:
  Bytes key_;
};

Bytes sha256(const Bytes& data);

}  // namespace wifi_map_merge::lcm_link
