// Replay protection: the sequence numbers each sender stream (robot, session) used, as a
// sliding window like IPsec's (RFC 4303, 3.4.3): a sequence is accepted once, and only if it
// is within `size` of the highest seen.
#pragma once

#include <cstdint>
#include <list>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace wifi_map_merge::lcm_link
{
class ReplayWindow
{
 public:
  explicit ReplayWindow(std::size_t size = 4096);
  /// True, and remembers it, when `sequence` was not seen and is not too old.
  bool accept(std::int64_t sequence);

 private:
  std::size_t size_;
  std::int64_t highest_ = 0;
  std::vector<bool> seen_;  ///< seen_[s % size_] for s in (highest_ - size_, highest_]
};

/// One window per sender stream; the least recently used one goes when more than max_streams.
class ReplayGuard
{
 public:
  explicit ReplayGuard(std::size_t max_streams = 256, std::size_t window = 4096);
  bool accept(const std::string& robot_id, std::int64_t session_id, std::int64_t sequence);

 private:
  using Key = std::pair<std::string, std::int64_t>;
  std::size_t max_streams_;
  std::size_t window_;
  std::list<Key> recency_;  ///< front: most recently used
  std::map<Key, std::pair<ReplayWindow, std::list<Key>::iterator>> windows_;
};

}  // namespace wifi_map_merge::lcm_link
