// Sets of vertex ids as sorted, disjoint, inclusive ranges: what heartbeats announce and
// resend requests ask for. Ids of an appearance graph are mostly consecutive, so a few
// ranges describe thousands of vertices.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "wifi_map_merge/lcm/transport.h"

namespace wifi_map_merge::lcm_link
{
struct IdRange
{
  std::int64_t first = 0;
  std::int64_t last = 0;  ///< inclusive
  bool operator==(const IdRange& other) const { return first == other.first && last == other.last; }
};

std::vector<IdRange> toRanges(const std::set<std::int64_t>& ids);
/// SHA-256 over the ranges, each written as two big-endian int64 (see heartbeat_t.lcm).
Bytes rangesDigest(const std::vector<IdRange>& ranges);
/// Ids of [first, last] absent from `have`, as ranges; at most max_ranges of them.
std::vector<IdRange> missingIn(const IdRange& range, const std::set<std::int64_t>& have,
                               std::size_t max_ranges);

/// A mutable set of ids kept as ranges (first -> last), for the receiver's missing ids.
class RangeSet
{
 public:
  void insert(const IdRange& range);
  void erase(std::int64_t id);
  /// Removes every id in [first, last].
  void eraseSpan(std::int64_t first, std::int64_t last);
  bool contains(std::int64_t id) const;
  /// Whether an id of [first, last] is in the set.
  bool overlaps(const IdRange& range) const;
  /// The parts of `range` not in the set, in order.
  std::vector<IdRange> absentIn(const IdRange& range) const;
  bool empty() const { return ranges_.empty(); }
  std::vector<IdRange> ranges(std::size_t max_ranges) const;

 private:
  std::map<std::int64_t, std::int64_t> ranges_;
};

}  // namespace wifi_map_merge::lcm_link
