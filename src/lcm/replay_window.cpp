#include "wifi_map_merge/lcm/replay_window.h"

namespace wifi_map_merge::lcm_link
{
ReplayWindow::ReplayWindow(std::size_t size) : size_(size), seen_(size, false) {}

bool ReplayWindow::accept(std::int64_t sequence)
{
  if (sequence <= 0) return false;
  const auto slot = [this](std::int64_t s) { return static_cast<std::size_t>(s) % size_; };
  if (sequence > highest_)
  {
    const std::int64_t advance = sequence - highest_;
    if (advance >= static_cast<std::int64_t>(size_))
      seen_.assign(size_, false);
    else
      for (std::int64_t s = highest_ + 1; s <= sequence; ++s) seen_[slot(s)] = false;
    highest_ = sequence;
    seen_[slot(sequence)] = true;
    return true;
  }
  if (highest_ - sequence >= static_cast<std::int64_t>(size_)) return false;  // too old to tell
  if (seen_[slot(sequence)]) return false;
  seen_[slot(sequence)] = true;
  return true;
}

ReplayGuard::ReplayGuard(std::size_t max_streams, std::size_t window)
    : max_streams_(max_streams), window_(window)
{
}

bool ReplayGuard::accept(const std::string& robot_id, std::int64_t session_id,
                         std::int64_t sequence)
{
  const Key key{robot_id, session_id};
  auto it = windows_.find(key);
  if (it == windows_.end())
  {
    if (windows_.size() >= max_streams_)
    {
      windows_.erase(recency_.back());
      recency_.pop_back();
    }
    recency_.push_front(key);
    it = windows_.emplace(key, std::make_pair(ReplayWindow(window_), recency_.begin())).first;
  }
  else
  {
    recency_.splice(recency_.begin(), recency_, it->second.second);
  }
  return it->second.first.accept(sequence);
}

}  // namespace wifi_map_merge::lcm_link
