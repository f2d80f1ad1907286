#include "wifi_map_merge/merger/fleet_alignment.h"

#include <sstream>

namespace wifi_map_merge::merger
{
void FleetAlignment::setGiven(const std::string& map, const Pose2D& pose, const std::string& source)
{
  given_[map] = Given{pose, source};
}

void FleetAlignment::addMap(const std::string& map)
{
  if (maps_.emplace(map, true).second && first_added_.empty()) first_added_ = map;
}

std::string FleetAlignment::root() const
{
  if (!root_param_.empty()) return root_param_;
  // Given poses are in the merged frame already: the estimates hang off one of them.
  if (!given_.empty()) return given_.begin()->first;
  return first_added_;
}

Pose2D FleetAlignment::rootPose() const
{
  const auto given = given_.find(root());
  return given == given_.end() ? Pose2D{} : given->second.pose;
}

bool FleetAlignment::offerEstimates(const std::vector<MapTransform>& transforms,
                                    const std::map<std::string, Pose2D>& in_root,
                                    const std::string& root)
{
  if (root.empty() || root != this->root()) return false;  // estimated against an old root
  bool changed = false;
  for (const MapTransform& t : transforms)
  {
    const auto placed = in_root.find(t.map);
    if (!t.aligned() || placed == in_root.end())
    {
      if (!estimates_.count(t.map))
        reasons_[t.map] = "no WiFi common ground found that links it to '" + root + "'";
      continue;
    }
    const auto old = estimates_.find(t.map);
    if (old != estimates_.end() && old->second.transform.confidence >= t.confidence) continue;
    estimates_[t.map] = Estimate{t, placed->second};
    reasons_.erase(t.map);
    changed = changed || !given_.count(t.map);
  }
  return changed;
}

std::optional<Pose2D> FleetAlignment::pose(const std::string& map) const
{
  const auto given = given_.find(map);
  if (given != given_.end()) return given->second.pose;
  if (map == root()) return rootPose();
  const auto estimate = estimates_.find(map);
  if (estimate != estimates_.end()) return compose(rootPose(), estimate->second.in_root);
  return std::nullopt;
}

std::map<std::string, Pose2D> FleetAlignment::alignedPoses() const
{
  std::map<std::string, Pose2D> poses;
  for (const std::string& map : maps())
    if (const auto p = pose(map)) poses[map] = *p;
  return poses;
}

std::vector<std::string> FleetAlignment::maps() const
{
  std::map<std::string, bool> all = maps_;
  for (const auto& [map, given] : given_) all.emplace(map, true);
  std::vector<std::string> names;
  for (const auto& [map, present] : all) names.push_back(map);
  return names;
}

std::string FleetAlignment::describe(const std::string& map) const
{
  const auto given = given_.find(map);
  if (given != given_.end()) return "aligned: given by " + given->second.source;
  if (map == root()) return "aligned: root of the merged frame";
  const auto estimate = estimates_.find(map);
  if (estimate != estimates_.end())
  {
    std::ostringstream text;
    text << "aligned: estimated from WiFi against '" << estimate->second.transform.parent
         << "' (confidence " << estimate->second.transform.confidence << ")";
    return text.str();
  }
  const auto reason = reasons_.find(map);
  if (reason != reasons_.end()) return "not aligned: " + reason->second;
  return root().empty() ? "not aligned: no root map yet"
                        : "not aligned: not estimated yet (needs its wifi_map and the root's)";
}

std::vector<MapTransform> FleetAlignment::transforms(const std::string& merged_frame) const
{
  std::vector<MapTransform> rows;
  for (const std::string& map : maps())
  {
    MapTransform row;
    row.map = map;
    const auto estimate = estimates_.find(map);
    if (given_.count(map) || map == root())
    {
      row.parent = merged_frame;
      row.pose = *pose(map);
      row.confidence = 1.0;
    }
    else if (estimate != estimates_.end())
      row = estimate->second.transform;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace wifi_map_merge::merger
