#include "wifi_map_merge/merger/fleet_alignment.h"

#include <sstream>

namespace wifi_map_merge::merger
{
void FleetAlignment::setGiven(const std::string& map, const Pose2D& pose, const std::string& source)
{
  given_[map] = Given{pose, source};
  // Given poses are in the merged frame already: the estimates hang off the first of them.
  if (root_.empty()) root_ = map;
}

void FleetAlignment::addMap(const std::string& map)
{
  maps_.emplace(map, true);
  if (root_.empty()) root_ = map;
}

std::string FleetAlignment::root() const
{
  return root_param_.empty() ? root_ : root_param_;
}

Pose2D FleetAlignment::rootPose() const
{
  const auto given = given_.find(root());
  return given == given_.end() ? Pose2D{} : given->second.pose;
}

bool FleetAlignment::offerEstimates(const std::vector<MapTransform>& transforms,
                                    const std::map<std::string, Pose2D>& in_root,
                                    const std::string& root,
                                    const std::map<std::string, std::string>& reasons)
{
  if (root.empty() || root != this->root()) return false;  // estimated against an old root
  bool changed = false;
  for (const MapTransform& t : transforms)
  {
    const auto placed = in_root.find(t.map);
    if (!t.aligned() || placed == in_root.end())
    {
      const auto why = reasons.find(t.map);
      if (!estimates_.count(t.map))
        reasons_[t.map] = "no WiFi common ground found that links it to '" + root + "'" +
                          (why == reasons.end() ? "" : " (" + why->second + ")");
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

std::vector<MapTransform> FleetAlignment::transforms() const
{
  std::vector<MapTransform> rows;
  const std::string root = this->root();
  for (const std::string& map : maps())
  {
    if (map == root) continue;
    MapTransform row;
    row.map = map;
    const auto estimate = estimates_.find(map);
    const std::optional<Pose2D> in_merged = pose(map);
    if (given_.count(map) && !root.empty())
    {
      // Given in the merged frame: the same pose seen from the root.
      row.parent = root;
      row.pose = relative(rootPose(), *in_merged);
      row.confidence = 1.0;
    }
    else if (estimate != estimates_.end())
      row = estimate->second.transform;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace wifi_map_merge::merger
