#include "wifi_map_merge/lcm/id_ranges.h"

#include <iterator>

#include "wifi_map_merge/lcm/auth.h"

namespace wifi_map_merge::lcm_link
{
std::vector<IdRange> toRanges(const std::set<std::int64_t>& ids)
{
  std::vector<IdRange> ranges;
  for (const std::int64_t id : ids)
  {
    if (!ranges.empty() && ranges.back().last + 1 == id)
      ranges.back().last = id;
    else
      ranges.push_back({id, id});
  }
  return ranges;
}

Bytes rangesDigest(const std::vector<IdRange>& ranges)
{
  Bytes data;
  data.reserve(ranges.size() * 16);
  const auto append = [&data](std::int64_t value)
  {
    const auto bits = static_cast<std::uint64_t>(value);
    for (int shift = 56; shift >= 0; shift -= 8)
      data.push_back(static_cast<std::uint8_t>(bits >> shift));
  };
  for (const IdRange& range : ranges)
  {
    append(range.first);
    append(range.last);
  }
  return sha256(data);
}

std::vector<IdRange> missingIn(const IdRange& range, const std::set<std::int64_t>& have,
                               std::size_t max_ranges)
{
  std::vector<IdRange> missing;
  std::int64_t next = range.first;
  for (auto it = have.lower_bound(range.first); it != have.end() && *it <= range.last; ++it)
  {
    if (*it > next) missing.push_back({next, *it - 1});
    if (missing.size() >= max_ranges) return missing;
    next = *it + 1;
  }
  if (next <= range.last && missing.size() < max_ranges) missing.push_back({next, range.last});
  return missing;
}

void RangeSet::insert(const IdRange& range)
{
  std::int64_t first = range.first;
  std::int64_t last = range.last;
  auto it = ranges_.upper_bound(first);
  if (it != ranges_.begin())
  {
    auto before = std::prev(it);
    if (before->second >= first - 1)
    {
      first = before->first;
      last = std::max(last, before->second);
      it = ranges_.erase(before);
    }
  }
  while (it != ranges_.end() && it->first <= last + 1)
  {
    last = std::max(last, it->second);
    it = ranges_.erase(it);
  }
  ranges_[first] = last;
}

void RangeSet::erase(std::int64_t id)
{
  eraseSpan(id, id);
}

void RangeSet::eraseSpan(std::int64_t first, std::int64_t last)
{
  auto it = ranges_.upper_bound(first);
  if (it != ranges_.begin()) --it;
  while (it != ranges_.end() && it->first <= last)
  {
    const std::int64_t range_first = it->first;
    const std::int64_t range_last = it->second;
    if (range_last < first)
    {
      ++it;
      continue;
    }
    it = ranges_.erase(it);
    if (range_first < first) ranges_[range_first] = first - 1;
    if (range_last > last) ranges_[last + 1] = range_last;
  }
}

bool RangeSet::contains(std::int64_t id) const
{
  auto it = ranges_.upper_bound(id);
  if (it == ranges_.begin()) return false;
  return std::prev(it)->second >= id;
}

bool RangeSet::overlaps(const IdRange& range) const
{
  // The range starting last at or before range.last ends last among those that could overlap.
  auto it = ranges_.upper_bound(range.last);
  if (it == ranges_.begin()) return false;
  return std::prev(it)->second >= range.first;
}

std::vector<IdRange> RangeSet::absentIn(const IdRange& range) const
{
  std::vector<IdRange> out;
  std::int64_t next = range.first;
  auto it = ranges_.upper_bound(range.first);
  if (it != ranges_.begin()) --it;
  for (; it != ranges_.end() && it->first <= range.last; ++it)
  {
    if (it->second < next) continue;
    if (it->first > next) out.push_back({next, it->first - 1});
    if (it->second >= range.last) return out;
    next = it->second + 1;
  }
  out.push_back({next, range.last});
  return out;
}

std::vector<IdRange> RangeSet::ranges(std::size_t max_ranges) const
{
  std::vector<IdRange> out;
  for (auto it = ranges_.begin(); it != ranges_.end() && out.size() < max_ranges; ++it)
    out.push_back({it->first, it->second});
  return out;
}

}  // namespace wifi_map_merge::lcm_link
