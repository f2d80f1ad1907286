// The order of one grid robot's WiFi map updates (WifiMapUpdate: scans appended from
// `first_scan` on) against its whole maps (WifiMap). The two come on two topics, so in any
// order: an update that comes before the whole map it follows is held until that map is in;
// what a whole map already holds is skipped. ROS-free (Update is any pointer to a message
// with `first_scan` and `scans`); test/merger/test_update_chain.cpp.
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <vector>

namespace wifi_map_merge::merger
{
template <class Update>
class UpdateChain
{
 public:
  /// An update to apply now: its scans from `skip` on follow the map the receiver holds.
  struct Ready
  {
    Update update;
    std::size_t skip = 0;
  };
  /// Updates held waiting for their predecessors, at most: an update older than every held
  /// one is dropped past that (the next whole map brings its scans).
  static constexpr std::size_t kMaxHeld = 64;

  /// A whole map of `scans` scans was taken: the updates held that follow it, in order.
  std::vector<Ready> whole(std::size_t scans)
  {
    expected_ = scans;
    return drain();
  }
  /// The receiver holds no version (its whole map was refused): updates wait for the next one.
  void forget()
  {
    expected_.reset();
    held_.clear();
  }
  /// An update arrived: the updates that now follow the held map, in order (it, and any held
  /// ones it joins up with), or none when it is held or holds nothing new.
  std::vector<Ready> add(Update update)
  {
    const std::size_t first = update->first_scan;
    held_[first] = std::move(update);
    std::vector<Ready> ready = expected_ ? drain() : std::vector<Ready>();
    if (held_.size() > kMaxHeld)
    {
      held_.erase(held_.begin());
      ++dropped_;
    }
    return ready;
  }
  /// Scans the receiver holds by this chain's count (the publisher's), if it holds any.
  std::optional<std::size_t> expected() const { return expected_; }
  std::size_t held() const { return held_.size(); }
  std::size_t stale() const { return stale_; }      ///< updates whose scans were all held
  std::size_t dropped() const { return dropped_; }  ///< held updates dropped past kMaxHeld

 private:
  std::vector<Ready> drain()
  {
    std::vector<Ready> ready;
    while (!held_.empty() && held_.begin()->first <= *expected_)
    {
      Update next = std::move(held_.begin()->second);
      held_.erase(held_.begin());
      const std::size_t first = next->first_scan, end = first + next->scans.size();
      if (end <= *expected_)
      {
        ++stale_;
        continue;
      }
      ready.push_back({std::move(next), *expected_ - first});
      expected_ = end;
    }
    return ready;
  }

  std::optional<std::size_t> expected_;
  std::map<std::size_t, Update> held_;  ///< by first_scan
  std::size_t stale_ = 0, dropped_ = 0;
};

}  // namespace wifi_map_merge::merger
