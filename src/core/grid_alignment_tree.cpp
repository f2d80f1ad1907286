// Many maps in one frame (core/grid_alignment.h): every pair estimated, then the spanning tree
// of the most confident pairs from the root; and transforms.csv.
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "wifi_map_merge/core/csv_reader.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/grid_alignment.h"
#include "wifi_map_merge/core/parallel.h"

namespace wifi_map_merge
{
namespace
{
const std::vector<std::string> kTransformColumns = {"map", "parent", "x", "y", "yaw", "confidence"};
const std::vector<std::string> kCovarianceColumns = {"cov_xx", "cov_xy", "cov_xt",
                                                     "cov_yy", "cov_yt", "cov_tt"};

/// The pair's estimate seen the other way round: parent's frame in map's.
PairAlignment reversed(const PairAlignment& pair)
{
  PairAlignment out = pair;
  std::swap(out.parent, out.map);
  out.pose = inverse(pair.pose);
  // First-order: the inverse's Jacobian carries the covariance across.
  const double c = std::cos(pair.pose.yaw), s = std::sin(pair.pose.yaw);
  Eigen::Matrix3d jacobian;
  jacobian << -c, -s, -s * pair.pose.x + c * pair.pose.y, s, -c, -c * pair.pose.x - s * pair.pose.y,
      0.0, 0.0, -1.0;
  out.covariance = jacobian * pair.covariance * jacobian.transpose();
  return out;
}

}  // namespace

std::size_t alignmentStride(std::size_t scans, std::size_t max_scans)
{
  if (max_scans == 0 || scans <= max_scans) return 1;
  return (scans + max_scans - 1) / max_scans;
}

GridWifiMap alignmentSample(const GridWifiMap& map, std::size_t max_scans)
{
  const std::size_t stride = alignmentStride(map.scans.size(), max_scans);
  GridWifiMap out;
  out.name = map.name;
  out.scans.reserve((map.scans.size() + stride - 1) / stride);
  for (std::size_t i = 0; i < map.scans.size(); i += stride) out.scans.push_back(map.scans[i]);
  return out;
}

double alignmentConfidence(const PairAlignment& pair, const GridAlignmentOptions& options)
{
  if (pair.inliers == 0 || pair.correspondences == 0) return 0.0;
  const double share =
      static_cast<double>(pair.inliers) / static_cast<double>(pair.correspondences);
  const double z =
      options.confidence_bias +
      options.confidence_log_inliers * std::log1p(static_cast<double>(pair.inliers)) +
      options.confidence_inlier_share * share +
      options.confidence_agreement * pair.signal_agreement +
      options.confidence_log_together * std::log1p(static_cast<double>(pair.predicted_overlap));
  return 1.0 / (1.0 + std::exp(-z));
}

std::vector<MapTransform> alignGridMaps(const std::vector<GridWifiMap>& maps,
                                        const GridAlignmentOptions& options,
                                        const std::string& root_name, const GridRefinement& refine,
                                        std::vector<PairAlignment>* pairs_out)
{
  std::vector<const GridWifiMap*> pointers;
  for (const GridWifiMap& map : maps) pointers.push_back(&map);
  return alignGridMaps(pointers, options, root_name, refine, pairs_out);
}

std::vector<MapTransform> alignGridMaps(const std::vector<const GridWifiMap*>& maps,
                                        const GridAlignmentOptions& options,
                                        const std::string& root_name, const GridRefinement& refine,
                                        std::vector<PairAlignment>* pairs_out)
{
  std::vector<const GridWifiMap*> sorted = maps;
  std::vector<GridWifiMap> samples;  // of the maps too large to align whole
  samples.reserve(maps.size());      // the pointers into it stay valid
  for (const GridWifiMap*& map : sorted)
    if (alignmentStride(map->scans.size(), options.max_scans) > 1)
      map = &samples.emplace_back(alignmentSample(*map, options.max_scans));
  std::sort(sorted.begin(), sorted.end(),
            [](const GridWifiMap* a, const GridWifiMap* b) { return a->name < b->name; });
  if (sorted.empty()) return {};
  const std::string root = root_name.empty() ? sorted.front()->name : root_name;
  if (std::none_of(sorted.begin(), sorted.end(),
                   [&](const GridWifiMap* m) { return m->name == root; }))
    throw std::invalid_argument("root grid map '" + root + "' is not one of the dataset's");

  std::vector<std::pair<std::size_t, std::size_t>> jobs;
  for (std::size_t i = 0; i < sorted.size(); ++i)
    for (std::size_t j = i + 1; j < sorted.size(); ++j) jobs.emplace_back(i, j);
  std::vector<PairAlignment> pairs(jobs.size());
  parallelFor(
      jobs.size(), [&](std::size_t k)
      { pairs[k] = alignPair(*sorted[jobs[k].first], *sorted[jobs[k].second], options, refine); });

  // Prim's algorithm on confidence: the tree grows from the root by the most confident pair
  // joining a map in the tree to one outside it.
  std::set<std::string> in_tree = {root};
  std::vector<MapTransform> out;
  for (bool grown = true; grown;)
  {
    grown = false;
    const PairAlignment* best = nullptr;
    bool best_reversed = false;
    for (const PairAlignment& pair : pairs)
    {
      if (!pair.aligned) continue;
      const bool parent_in = in_tree.count(pair.parent) > 0, map_in = in_tree.count(pair.map) > 0;
      if (parent_in == map_in) continue;
      if (!best || pair.confidence > best->confidence)
      {
        best = &pair;
        best_reversed = map_in;
      }
    }
    if (!best) break;
    const PairAlignment edge = best_reversed ? reversed(*best) : *best;
    in_tree.insert(edge.map);
    out.push_back({edge.map, edge.parent, edge.pose, edge.confidence, edge.covariance});
    grown = true;
  }
  if (pairs_out) *pairs_out = pairs;
  for (const GridWifiMap* map : sorted)
    if (!in_tree.count(map->name))
      out.push_back({map->name, "", Pose2D{}, 0.0, Eigen::Matrix3d::Zero()});
  return out;
}

std::map<std::string, Pose2D> posesInRoot(const std::vector<MapTransform>& transforms,
                                          const std::string& root)
{
  std::map<std::string, const MapTransform*> by_map;
  for (const MapTransform& t : transforms)
    if (t.aligned()) by_map[t.map] = &t;
  std::map<std::string, Pose2D> poses = {{root, Pose2D{}}};
  for (const auto& [name, first] : by_map)
  {
    Pose2D pose;  // the map's frame in the frame reached so far
    std::string at = name;
    std::set<std::string> seen;
    bool reached = false;
    while (!reached)
    {
      if (at == root)
        reached = true;
      else if (!by_map.count(at) || !seen.insert(at).second)
        break;  // unaligned, or a cycle
      else
      {
        pose = compose(by_map[at]->pose, pose);
        at = by_map[at]->parent;
      }
    }
    if (reached) poses[name] = pose;
  }
  return poses;
}

void writeTransformsCsv(const std::vector<MapTransform>& transforms, const std::string& path)
{
  std::ostringstream out;
  for (std::size_t i = 0; i < kTransformColumns.size(); ++i)
    out << (i ? "," : "") << kTransformColumns[i];
  for (const std::string& column : kCovarianceColumns) out << "," << column;
  out << "\n";
  for (const MapTransform& t : transforms)
  {
    out << t.map << "," << t.parent;
    if (!t.aligned())
    {
      out << ",,,,,,,,,,\n";
      continue;
    }
    out << "," << formatNumber(t.pose.x, 4) << "," << formatNumber(t.pose.y, 4) << ","
        << formatNumber(t.pose.yaw, 6) << "," << formatNumber(t.confidence, 4);
    const Eigen::Matrix3d& c = t.covariance;
    for (const double v : {c(0, 0), c(0, 1), c(0, 2), c(1, 1), c(1, 2), c(2, 2)})
    {
      std::ostringstream value;
      value.precision(6);
      value << v;
      out << "," << value.str();
    }
    out << "\n";
  }
  writeAtomically(path, out.str());
}

std::vector<MapTransform> readTransformsCsv(const std::string& path)
{
  CsvReader reader(path, kTransformColumns);
  std::vector<MapTransform> out;
  std::set<std::string> maps;
  std::vector<std::string> fields;
  while (reader.next(fields))
  {
    MapTransform t;
    t.map = fields[0];
    t.parent = fields[1];
    if (!isValidMapName(t.map)) reader.fail("map '" + t.map + "' is not a valid map name");
    if (!maps.insert(t.map).second) reader.fail("map '" + t.map + "' is listed twice");
    if (t.parent.empty())
    {
      out.push_back(t);
      continue;
    }
    if (!isValidMapName(t.parent)) reader.fail("parent '" + t.parent + "' is not a valid map name");
    if (t.parent == t.map) reader.fail("map '" + t.map + "' is its own parent");
    t.pose = {reader.number(fields[2], "x"), reader.number(fields[3], "y"),
              reader.number(fields[4], "yaw")};
    t.confidence = reader.number(fields[5], "confidence");
    if (t.confidence < 0.0 || t.confidence > 1.0) reader.fail("confidence is outside [0, 1]");
    if (fields.size() >= kTransformColumns.size() + kCovarianceColumns.size() &&
        !fields[kTransformColumns.size()].empty())
    {
      double v[6];
      for (std::size_t i = 0; i < 6; ++i)
        v[i] = reader.number(fields[kTransformColumns.size() + i], kCovarianceColumns[i]);
      t.covariance << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
    }
    out.push_back(t);
  }
  return out;
}

}  // namespace wifi_map_merge
