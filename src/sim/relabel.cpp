#include "wifi_map_merge/sim/relabel.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wifi_map_merge/sim/team.h"

namespace wifi_map_merge
{
namespace sim
{
namespace
{
namespace fs = std::filesystem;

constexpr double kMaxStampGap = 0.5;  // seconds a vertex may lie beyond the recorded poses

/// Rows of a truth CSV `wmm simulate` wrote: the header must start with `columns` and every
/// row has at least that many fields.
std::vector<std::vector<std::string>> readRows(const fs::path& path,
                                               const std::vector<std::string>& columns)
{
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), 0, "cannot open (run `wmm simulate` first)");
  std::string line;
  std::getline(in, line);
  std::string expected;
  for (const std::string& c : columns) expected += (expected.empty() ? "" : ",") + c;
  if (line.rfind(expected, 0) != 0)
    throw InputError(path.string(), 1, "header must start with " + expected);
  std::vector<std::vector<std::string>> rows;
  for (std::size_t n = 2; std::getline(in, line); ++n)
  {
    if (line.empty()) continue;
    std::vector<std::string> fields;
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    if (fields.size() < columns.size())
      throw InputError(path.string(), n, "expected " + std::to_string(columns.size()) + " fields");
    rows.push_back(fields);
  }
  return rows;
}

double number(const std::string& text, const fs::path& path, std::size_t row,
              const std::string& column)
{
  std::size_t used = 0;
  double value = NAN;
  try
  {
    value = std::stod(text, &used);
  }
  catch (const std::exception&)
  {
    used = 0;
  }
  if (used != text.size() || !std::isfinite(value))
    throw InputError(path.string(), row + 2, "column '" + column + "' is not a finite number");
  return value;
}

struct StampedPosition
{
  double stamp;
  Eigen::Vector2d position;
};

std::vector<StampedPosition> readPoses(const fs::path& path)
{
  std::vector<StampedPosition> poses;
  const auto rows = readRows(path, {"stamp", "x", "y"});
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    poses.push_back({number(rows[i][0], path, i, "stamp"),
                     {number(rows[i][1], path, i, "x"), number(rows[i][2], path, i, "y")}});
    if (i > 0 && poses[i].stamp <= poses[i - 1].stamp)
      throw InputError(path.string(), i + 2, "stamps must increase");
  }
  if (poses.empty()) throw InputError(path.string(), 1, "no pose");
  return poses;
}

Eigen::Vector2d positionAt(const std::vector<StampedPosition>& poses, double stamp,
                           const fs::path& path)
{
  if (stamp < poses.front().stamp - kMaxStampGap || stamp > poses.back().stamp + kMaxStampGap)
    throw InputError(
        path.string(), 0,
        "a vertex stamp " + std::to_string(stamp) + " lies outside the recorded poses");
  const auto after =
      std::lower_bound(poses.begin(), poses.end(), stamp,
                       [](const StampedPosition& p, double s) { return p.stamp < s; });
  if (after == poses.begin()) return after->position;
  if (after == poses.end()) return poses.back().position;
  const auto before = after - 1;
  const double t = (stamp - before->stamp) / (after->stamp - before->stamp);
  return (1.0 - t) * before->position + t * after->position;
}
}  // namespace

std::vector<TruthVertex> relabelFromPoses(const std::string& directory, double inside_radius)
{
  const fs::path truth = fs::path(directory) / "truth";
  SimulatedDataset data;
  data.dataset = readDataset(directory);
  const fs::path frames_path = truth / "frames.csv";
  const auto frames = readRows(frames_path, {"map", "tx", "ty", "theta"});
  for (std::size_t i = 0; i < frames.size(); ++i)
  {
    MapFrame frame;
    frame.map = frames[i][0];
    frame.translation = {number(frames[i][1], frames_path, i, "tx"),
                         number(frames[i][2], frames_path, i, "ty")};
    frame.theta = number(frames[i][3], frames_path, i, "theta");
    const fs::path grid_path = truth / ("grid_" + frame.map + ".csv");
    const auto rows = readRows(grid_path, {"stamp", "x", "y", "world_x", "world_y"});
    for (std::size_t k = 0; k < rows.size(); ++k)
      data.grid_truth[frame.map].push_back(
          {number(rows[k][0], grid_path, k, "stamp"),
           {number(rows[k][1], grid_path, k, "x"), number(rows[k][2], grid_path, k, "y")},
           {number(rows[k][3], grid_path, k, "world_x"),
            number(rows[k][4], grid_path, k, "world_y")}});
    data.frames.push_back(frame);
  }
  const fs::path walls_path = truth / "walls.csv";
  if (fs::exists(walls_path))
  {
    const auto rows = readRows(walls_path, {"x0", "y0", "x1", "y1"});
    for (std::size_t k = 0; k < rows.size(); ++k)
    {
      Wall wall;
      wall.a = {number(rows[k][0], walls_path, k, "x0"), number(rows[k][1], walls_path, k, "y0")};
      wall.b = {number(rows[k][2], walls_path, k, "x1"), number(rows[k][3], walls_path, k, "y1")};
      data.walls.push_back(wall);
    }
  }
  const fs::path poses_path = truth / "poses_camera_robot.csv";
  const std::vector<StampedPosition> poses = readPoses(poses_path);
  std::vector<TruthVertex> all;
  for (const AppearanceMap& map : data.dataset.appearance_maps)
  {
    std::vector<VertexId> ids;
    std::vector<Eigen::Vector2d> positions;
    for (const AppearanceVertex& v : map.vertices)
    {
      ids.push_back(v.id);
      positions.push_back(positionAt(poses, v.stamp, poses_path));
    }
    const std::vector<TruthVertex> labelled =
        labelVertices(data, map.name, ids, positions, inside_radius);
    all.insert(all.end(), labelled.begin(), labelled.end());
  }
  writeTruth(all, directory);
  return all;
}

}  // namespace sim
}  // namespace wifi_map_merge
