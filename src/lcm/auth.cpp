#include "wifi_map_merge/lcm/auth.h"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

namespace wifi_map_merge::lcm_link
{
KeyFileError::KeyFileError(const std::string& path, const std::string& reason)
    : std::runtime_error("team key file " + path + ": " + reason), path_(path)
{
}

Bytes loadTeamKey(const std::string& path)
{
  struct stat info
  {
  };
  if (::stat(path.c_str(), &info) != 0) throw KeyFileError(path, "cannot be read (missing?)");
  if (!S_ISREG(info.st_mode)) throw KeyFileError(path, "is not a regular file");
  if ((info.st_mode & 077) != 0)
  {
    char mode[8];
    std::snprintf(mode, sizeof(mode), "%04o", static_cast<unsigned>(info.st_mode & 07777));
    throw KeyFileError(path, std::string("is accessible by group or others (mode ") + mode +
                                 "); run chmod 600 " + path);
  }
  if (info.st_size > static_cast<off_t>(kMaxKeySize + 2))
    throw KeyFileError(path, "is larger than " + std::to_string(kMaxKeySize) + " bytes");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw KeyFileError(path, "cannot be opened");
  Bytes key((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (!key.empty() && key.back() == '\n') key.pop_back();
  if (!key.empty() && key.back() == '\r') key.pop_back();
  if (key.empty()) throw KeyFileError(path, "is empty");
  if (key.size() < kMinKeySize)
    throw KeyFileError(path, "holds " + std::to_string(key.size()) + " bytes, fewer than " +
                                 std::to_string(kMinKeySize));
  if (key.size() > kMaxKeySize)
    throw KeyFileError(path, "is larger than " + std::to_string(kMaxKeySize) + " bytes");
  return key;
}

Authenticator::Authenticator(Bytes key) : key_(std::move(key)) {}

Bytes Authenticator::tag(const Bytes& message) const
{
  Bytes tag(EVP_MAX_MD_SIZE);
  unsigned int size = 0;
  HMAC(EVP_sha256(), key_.data(), static_cast<int>(key_.size()), message.data(), message.size(),
       tag.data(), &size);
  tag.resize(size);
  return tag;
}

bool Authenticator::verify(const Bytes& message, const Bytes& tag) const
{
  if (tag.size() != kTagSize) return false;
  const Bytes expected = this->tag(message);
  return expected.size() == tag.size() &&
         CRYPTO_memcmp(expected.data(), tag.data(), tag.size()) == 0;
}

Bytes sha256(const Bytes& data)
{
  Bytes digest(EVP_MAX_MD_SIZE);
  unsigned int size = 0;
  EVP_Digest(data.data(), data.size(), digest.data(), &size, EVP_sha256(), nullptr);
  digest.resize(size);
  return digest;
}

}  // namespace wifi_map_merge::lcm_link
