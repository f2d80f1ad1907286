// The declared name nearest to a misspelt one, for "did you mean ...?" in the messages of the
// command line and the ROS parameter readers (neither CLI11 nor roscpp suggests anything).
#pragma once

#include <string>
#include <vector>

namespace wifi_map_merge
{
/// Levenshtein distance: insertions, deletions and substitutions of one character.
std::size_t editDistance(const std::string& a, const std::string& b);

/// The candidate nearest to `name`, or "" when none is near enough to be a likely typo (at
/// most a third of the name's characters changed, and at least two allowed).
std::string nearestName(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace wifi_map_merge
