#include "wifi_map_merge/core/alignment_evaluation.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "wifi_map_merge/core/csv_reader.h"
#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
std::map<std::string, Pose2D> readTrueFrames(const std::string& dataset_directory)
{
  std::map<std::string, Pose2D> frames;
  const std::string path =
      (std::filesystem::path(dataset_directory) / "truth" / "frames.csv").string();
  if (!std::filesystem::exists(path)) return frames;
  CsvReader csv(path, {"map", "tx", "ty", "theta"});
  std::vector<std::string> f;
  while (csv.next(f))
    frames[f[0]] = {csv.number(f[1], "tx"), csv.number(f[2], "ty"), csv.number(f[3], "theta")};
  return frames;
}

Pose2D trueRelativePose(const std::map<std::string, Pose2D>& world_to_map,
                        const std::string& parent, const std::string& map)
{
  const auto p = world_to_map.find(parent), m = world_to_map.find(map);
  if (p == world_to_map.end() || m == world_to_map.end())
    throw std::invalid_argument("truth/frames.csv has no frame for grid map '" +
                                (p == world_to_map.end() ? parent : map) + "'");
  // map -> world -> parent.
  return compose(p->second, inverse(m->second));
}

std::vector<TransformError> evaluateTransforms(const std::vector<MapTransform>& transforms,
                                               const std::map<std::string, Pose2D>& world_to_map,
                                               const std::vector<GridWifiMap>& maps)
{
  std::vector<TransformError> rows;
  for (const MapTransform& t : transforms)
  {
    TransformError row;
    row.map = t.map;
    row.parent = t.parent;
    row.estimated = t.aligned();
    if (row.estimated)
    {
      Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
      std::size_t count = 0;
      for (const GridWifiMap& m : maps)
        if (m.name == t.map)
          for (const GridScan& scan : m.scans)
          {
            centroid += scan.position;
            ++count;
          }
      if (count) centroid /= static_cast<double>(count);
      const Pose2D truth = trueRelativePose(world_to_map, t.parent, t.map);
      row.translation_error = (t.pose.apply(centroid) - truth.apply(centroid)).norm();
      row.rotation_error_deg = std::abs(wrapAngle(t.pose.yaw - truth.yaw)) * 180.0 / M_PI;
    }
    rows.push_back(row);
  }
  return rows;
}

void writeTransformErrorsCsv(const std::vector<TransformError>& rows, const std::string& path)
{
  std::ostringstream out;
  out << "map,parent,estimated,translation_error,rotation_error_deg\n";
  for (const TransformError& r : rows)
  {
    out << r.map << "," << r.parent << "," << (r.estimated ? 1 : 0) << ",";
    if (r.estimated)
      out << r.translation_error << "," << r.rotation_error_deg;
    else
      out << ",";
    out << "\n";
  }
  writeAtomically(path, out.str());
}

}  // namespace wifi_map_merge
