#include "wifi_map_merge/sim/realdata.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "wifi_map_merge/core/csv_reader.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/sim/grid_team.h"
#include "wifi_map_merge/sim/rng.h"

namespace wifi_map_merge
{
namespace sim
{
namespace
{
constexpr double kNotDetected = 100.0;

/// All lines of a gzip file (zlib reads plain files too).
std::vector<std::string> readGzipLines(const std::string& path)
{
  std::unique_ptr<gzFile_s, int (*)(gzFile)> file(gzopen(path.c_str(), "rb"), gzclose);
  if (!file) throw InputError(path, 0, "cannot open");
  std::string text;
  char buffer[1 << 16];
  int read = 0;
  while ((read = gzread(file.get(), buffer, sizeof buffer)) > 0) text.append(buffer, read);
  if (read < 0) throw InputError(path, 0, "not a readable gzip file");
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
  {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

double parseNumber(const std::string& text, const std::string& path, std::size_t line,
                   const std::string& column)
{
  try
  {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return value;
  }
  catch (const std::exception&)
  {
  }
  throw InputError(path, line, "column " + column + ": not a number: '" + text + "'");
}

std::string databasePath(const RealDataOptions& o, const std::string& part)
{
  return o.data_directory + "/" + o.name + "_" + part + ".csv.gz";
}

/// The (building, floor) the conversion uses: the one with the most training records.
std::pair<int, int> chooseFloor(const std::vector<FingerprintRecord>& train, int floor)
{
  std::map<std::pair<int, int>, int> counts;
  for (const FingerprintRecord& r : train)
    if (floor < 0 || r.floor == floor) ++counts[{r.building, r.floor}];
  if (counts.empty())
    throw std::invalid_argument("realdata: no training record on floor " + std::to_string(floor));
  return std::max_element(counts.begin(), counts.end(),
                          [](const auto& a, const auto& b) { return a.second < b.second; })
      ->first;
}

std::vector<FingerprintRecord> onFloor(std::vector<FingerprintRecord> records,
                                       std::pair<int, int> floor)
{
  records.erase(std::remove_if(records.begin(), records.end(),
                               [&](const FingerprintRecord& r)
                               { return r.building != floor.first || r.floor != floor.second; }),
                records.end());
  return records;
}

/// The camera robot: the test records in walking order, edges between close consecutive ones.
void addCamera(SimulatedDataset& data, const std::vector<FingerprintRecord>& test,
               const RealDataOptions& o, std::vector<VertexId>& ids,
               std::vector<Eigen::Vector2d>& positions)
{
  AppearanceMap camera;
  camera.name = "cam";
  for (std::size_t i = 0; i < test.size(); ++i)
  {
    camera.vertices.push_back({i, static_cast<double>(i), test[i].readings});
    ids.push_back(i);
    positions.push_back(test[i].position);
    if (i == 0) continue;
    const double distance = (test[i].position - test[i - 1].position).norm();
    if (distance < o.edge_max_distance)
      camera.edges.push_back({i - 1, i, std::round(20.0 + 280.0 * std::exp(-distance / 1.5))});
  }
  data.dataset.appearance_maps.push_back(std::move(camera));
}

/// The grid robots' maps from the grid part's records: one robot (a), or the records dealt
/// between o.grid_robots (splitRecords); each robot's frame drawn from `rng` when random.
/// Returns the common area of each pair of neighbours (empty for one robot).
std::vector<double> addGridRobots(SimulatedDataset& data,
                                  const std::vector<const FingerprintRecord*>& part,
                                  const RealDataOptions& o, int axis, Rng& rng)
{
  const int robots = std::max(1, o.grid_robots);
  for (int m = 0; m < robots; ++m)
  {
    MapFrame frame;
    frame.map = gridTeamMapName(static_cast<std::size_t>(m));
    if (o.random_frames)
    {
      frame.theta = rng.uniform(-M_PI, M_PI);
      frame.translation = {rng.uniform(-20.0, 20.0), rng.uniform(-20.0, 20.0)};
    }
    data.frames.push_back(frame);
  }
  std::vector<int> robot_of(part.size(), 0);
  std::vector<double> common;
  if (o.grid_robots > 0)
  {
    std::vector<double> along;
    for (const FingerprintRecord* r : part) along.push_back(r->position[axis]);
    Rng deal_rng = rng.fork(1);
    RecordSplit dealt = splitRecords(along, o.grid_robots, o.common_area, deal_rng);
    robot_of = std::move(dealt.robot_of);
    common = std::move(dealt.common_area);
  }
  for (int m = 0; m < robots; ++m)
  {
    const MapFrame& frame = data.frames[m];
    GridWifiMap grid;
    grid.name = frame.map;
    for (std::size_t i = 0; i < part.size(); ++i)
    {
      if (robot_of[i] != m) continue;
      const double stamp = static_cast<double>(grid.scans.size());
      grid.scans.push_back({stamp, frame.toMap(part[i]->position), part[i]->readings});
      data.grid_truth[grid.name].push_back(
          {stamp, frame.toMap(part[i]->position), part[i]->position});
    }
    data.dataset.grid_maps.push_back(std::move(grid));
  }
  return common;
}

/// A vertex not within the inside radius of a record but on the grid part of the floor lies in
/// the first map that covered its stretch of the axis (the outermost robots' stretches open
/// outwards) and has a record within `radius`: the records only sample the area covered.
template <typename GridSide>
void labelCovered(SimulatedDataset& data, int axis, const GridSide& grid_side, double radius)
{
  const double inf = std::numeric_limits<double>::infinity();
  double part_low = inf, part_high = -inf;
  std::map<std::string, std::pair<double, double>> stretch;
  for (const auto& [map, records] : data.grid_truth)
  {
    auto& [low, high] = stretch[map];
    low = inf;
    high = -inf;
    for (const GridPoseTruth& r : records)
    {
      low = std::min(low, r.world[axis]);
      high = std::max(high, r.world[axis]);
    }
    part_low = std::min(part_low, low);
    part_high = std::max(part_high, high);
  }
  for (TruthVertex& t : data.truth)
  {
    if (!t.grid_map.empty() || !grid_side(t.world)) continue;
    for (const MapFrame& frame : data.frames)
    {
      auto [low, high] = stretch[frame.map];
      const double c = t.world[axis];
      if ((low > part_low && c < low) || (high < part_high && c > high)) continue;
      const auto& records = data.grid_truth[frame.map];
      if (std::none_of(records.begin(), records.end(),
                       [&](const GridPoseTruth& r)
                       { return (r.world - t.world).norm() <= radius; }))
        continue;
      t.grid_map = frame.map;
      t.position = frame.toMap(t.world);
      break;
    }
  }
}

/// Every pair of the team's maps: the overlap of their records (scanOverlap) and, for
/// neighbours, the common area of their dealt band.
std::vector<GridOverlapTruth> teamOverlaps(const SimulatedDataset& data,
                                           const std::vector<double>& common, double radius)
{
  std::vector<GridOverlapTruth> overlaps;
  for (std::size_t a = 0; a < data.frames.size(); ++a)
    for (std::size_t b = a + 1; b < data.frames.size(); ++b)
    {
      std::vector<Eigen::Vector2d> pa, pb;
      for (const GridPoseTruth& p : data.grid_truth.at(data.frames[a].map)) pa.push_back(p.world);
      for (const GridPoseTruth& p : data.grid_truth.at(data.frames[b].map)) pb.push_back(p.world);
      GridOverlapTruth o{data.frames[a].map, data.frames[b].map, scanOverlap(pa, pb, radius)};
      if (b == a + 1) o.common_area = common[a];
      overlaps.push_back(o);
    }
  return overlaps;
}

}  // namespace

std::vector<FingerprintRecord> readFingerprintCsvGz(const std::string& path)
{
  const std::vector<std::string> lines = readGzipLines(path);
  if (lines.empty()) throw InputError(path, 1, "empty file");
  const std::vector<std::string> header = splitCsv(lines[0]);
  const auto column = [&](const std::string& name) -> std::size_t
  {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(path, 1, "missing column " + name);
    return it - header.begin();
  };
  const std::size_t x = column("X_m"), y = column("Y_m"), z = column("Z_m");
  const std::size_t floor = column("FLOOR"), building = column("BUILDING");
  std::vector<std::size_t> ap_columns;
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i].rfind("AP", 0) == 0) ap_columns.push_back(i);
  if (ap_columns.empty()) throw InputError(path, 1, "no AP columns");

  std::vector<FingerprintRecord> records;
  for (std::size_t n = 1; n < lines.size(); ++n)
  {
    if (lines[n].empty()) continue;
    const std::vector<std::string> fields = splitCsv(lines[n]);
    if (fields.size() != header.size())
      throw InputError(path, n + 1,
                       "expected " + std::to_string(header.size()) + " fields, got " +
                           std::to_string(fields.size()));
    FingerprintRecord r;
    r.position = {parseNumber(fields[x], path, n + 1, "X_m"),
                  parseNumber(fields[y], path, n + 1, "Y_m")};
    r.height = parseNumber(fields[z], path, n + 1, "Z_m");
    r.floor = static_cast<int>(std::lround(parseNumber(fields[floor], path, n + 1, "FLOOR")));
    r.building =
        static_cast<int>(std::lround(parseNumber(fields[building], path, n + 1, "BUILDING")));
    for (const std::size_t c : ap_columns)
    {
      const double rssi = parseNumber(fields[c], path, n + 1, header[c]);
      if (rssi == kNotDetected) continue;
      if (rssi < kMinRssi || rssi > kMaxRssi)
        throw InputError(path, n + 1,
                         "column " + header[c] + ": RSSI " + fields[c] + " out of [-120, 0]");
      r.readings.push_back({header[c], rssi});
    }
    records.push_back(std::move(r));
  }
  return records;
}

SimulatedDataset convertRealData(const RealDataOptions& o)
{
  if (o.grid_fraction <= 0.0 || o.grid_fraction >= 1.0)
    throw std::invalid_argument("realdata: grid fraction must be in (0, 1)");
  if (o.inside_radius <= 0.0) throw std::invalid_argument("realdata: inside radius must be > 0");
  if (o.coverage_radius < 0.0)
    throw std::invalid_argument("realdata: coverage radius must be >= 0");
  const std::vector<FingerprintRecord> all_train = readFingerprintCsvGz(databasePath(o, "train"));
  const std::pair<int, int> floor = chooseFloor(all_train, o.floor);
  const std::vector<FingerprintRecord> train = onFloor(all_train, floor);
  const std::vector<FingerprintRecord> test =
      onFloor(readFingerprintCsvGz(databasePath(o, "test")), floor);
  if (test.empty())
    throw std::invalid_argument("realdata: " + o.name + " has no test record on floor " +
                                std::to_string(floor.second));

  // Split the floor across its longer side; the seed picks which side the grid robot mapped.
  Eigen::Vector2d low = train.front().position, high = low;
  for (const FingerprintRecord& r : train)
  {
    low = low.cwiseMin(r.position);
    high = high.cwiseMax(r.position);
  }
  const int axis = (high - low).x() >= (high - low).y() ? 0 : 1;
  Rng rng(o.seed);
  const bool keep_low = rng.bernoulli(0.5);
  std::vector<double> coordinates;
  for (const FingerprintRecord& r : train) coordinates.push_back(r.position[axis]);
  std::sort(coordinates.begin(), coordinates.end());
  const double quantile = keep_low ? o.grid_fraction : 1.0 - o.grid_fraction;
  const double split = coordinates[static_cast<std::size_t>(quantile * (coordinates.size() - 1))];

  SimulatedDataset data;
  std::vector<const FingerprintRecord*> part;  // the grid part of the floor
  for (const FingerprintRecord& r : train)
    if (keep_low ? r.position[axis] <= split : r.position[axis] >= split) part.push_back(&r);
  const std::vector<double> common = addGridRobots(data, part, o, axis, rng);

  std::vector<VertexId> ids;
  std::vector<Eigen::Vector2d> positions;
  addCamera(data, test, o, ids, positions);
  data.truth = labelVertices(data, "cam", ids, positions, o.inside_radius);
  const auto grid_side = [&](const Eigen::Vector2d& p)
  { return keep_low ? p[axis] <= split : p[axis] >= split; };
  labelCovered(data, axis, grid_side, o.coverage_radius);
  if (o.grid_robots > 0) data.grid_overlaps = teamOverlaps(data, common, o.inside_radius);
  return data;
}

}  // namespace sim
}  // namespace wifi_map_merge
