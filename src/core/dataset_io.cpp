#include "wifi_map_merge/core/dataset_io.h"

#include "csv_groups.h"
#include "wifi_map_merge/core/csv_reader.h"
#include "wifi_map_merge/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <tuple>

namespace fs = std::filesystem;

namespace wifi_map_merge
{
using csv_detail::RepeatedBssidCheck;
using csv_detail::RepeatedNumber;

namespace
{
std::string describe(const std::string& file, std::size_t line, const std::string& reason)
{
  std::ostringstream out;
  out << file;
  if (line > 0) out << ":" << line;
  out << ": " << reason;
  return out.str();
}

void appendReadings(std::ostringstream& out, const std::string& prefix,
                    const std::vector<WifiReading>& readings)
{
  for (const WifiReading& reading : readings)
    out << prefix << reading.bssid << "," << formatNumber(reading.rssi, 1) << "\n";
}
}  // namespace

std::string formatNumber(double value, int decimals)
{
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << value;
  return out.str();
}

void writeAtomically(const std::string& path, const std::string& content)
{
  const fs::path parent = fs::path(path).parent_path();
  std::error_code error;
  if (!parent.empty()) fs::create_directories(parent, error);
  if (error) throw std::runtime_error(parent.string() + ": cannot create: " + error.message());
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc | std::ios::binary);
    if (!out) throw std::runtime_error(path + ": cannot write");
    out << content;
    if (!out.flush()) throw std::runtime_error(path + ": write failed");
  }
  fs::rename(temporary, path, error);
  if (error) throw std::runtime_error(path + ": cannot write: " + error.message());
}

InputError::InputError(const std::string& file, std::size_t line, const std::string& reason)
    : std::runtime_error(describe(file, line, reason)), file_(file), line_(line)
{
}

bool isValidMapName(const std::string& name)
{
  return isPlainName(name, true);
}

AppearanceMap readAppearanceMap(const std::string& directory, const std::string& name)
{
  AppearanceMap map;
  map.name = name;
  const std::string vertices_path = directory + "/vertices.csv";
  CsvReader vertices(vertices_path, {"id", "stamp", "bssid", "rssi"});
  std::map<VertexId, std::size_t> index_of;
  RepeatedBssidCheck repeated;
  RepeatedNumber stamp_of("stamp");
  std::vector<std::string_view> f;
  while (vertices.next(f))
  {
    const VertexId id = vertices.vertexId(f[0], "id");
    const double stamp = stamp_of(vertices, f[1]);
    // The same vertex as the row before (most rows) needs no lookup.
    if (map.vertices.empty() || map.vertices.back().id != id)
    {
      if (index_of.count(id))
        vertices.fail("rows of vertex " + std::string(f[0]) + " are not contiguous");
      if (!map.vertices.empty()) repeated.check(map.vertices.back().readings, vertices_path);
      index_of.emplace(id, map.vertices.size());
      const std::size_t previous = map.vertices.empty() ? 0 : map.vertices.back().readings.size();
      map.vertices.push_back(AppearanceVertex{id, stamp, {}});
      // A robot's vertices hear about as many access points each: room for the last one's
      // count spares most of the growth (and check()'s trim) a reading at a time.
      map.vertices.back().readings.reserve(previous);
      repeated.open("vertex " + std::string(f[0]));
    }
    AppearanceVertex& vertex = map.vertices.back();
    if (f[2].empty() && f[3].empty()) continue;  // a vertex that heard no access point
    vertices.checkBssid(f[2]);
    vertex.readings.push_back(WifiReading{std::string(f[2]), vertices.rssi(f[3])});
    repeated.add(vertices.lineNumber());
  }
  if (map.vertices.empty()) throw InputError(vertices_path, 0, "no vertices");
  repeated.check(map.vertices.back().readings, vertices_path);

  const std::string edges_path = directory + "/edges.csv";
  if (!fs::exists(edges_path)) throw InputError(edges_path, 0, "missing file");
  CsvReader edges(edges_path, {"source", "target", "weight"});
  std::set<std::pair<VertexId, VertexId>> seen;
  while (edges.next(f))
  {
    const VertexId source = edges.vertexId(f[0], "source");
    const VertexId target = edges.vertexId(f[1], "target");
    const double weight = edges.number(f[2], "weight");
    if (!index_of.count(source))
      edges.fail("edge source " + std::string(f[0]) + " is not a vertex id");
    if (!index_of.count(target))
      edges.fail("edge target " + std::string(f[1]) + " is not a vertex id");
    if (source == target) edges.fail("edge joins vertex " + std::string(f[0]) + " to itself");
    if (weight <= 0.0) edges.fail("edge weight must be > 0, got " + std::string(f[2]));
    if (!seen.insert(std::minmax(source, target)).second)
      edges.fail("duplicated edge " + std::string(f[0]) + "-" + std::string(f[1]));
    map.edges.push_back(AppearanceEdge{source, target, weight});
  }
  return map;
}

namespace
{
/// The dataset's map folders; only grid_ ones when `grids_only`. The folders are read in
/// parallel (a building's WiFi log and a camera robot's vertices are tens of MB each); an
/// error is the first folder's in name order, as when they were read one after another.
PackedDataset readMapFolders(const std::string& directory, bool grids_only)
{
  if (!fs::is_directory(directory)) throw InputError(directory, 0, "not a dataset directory");
  std::vector<fs::path> entries;
  for (const auto& entry : fs::directory_iterator(directory)) entries.push_back(entry.path());
  std::sort(entries.begin(), entries.end());

  struct Folder
  {
    fs::path path;
    std::string name;
    bool grid = false;
  };
  std::vector<Folder> folders;
  for (const fs::path& path : entries)
  {
    const std::string folder = path.filename().string();
    if (!fs::is_directory(path)) continue;
    for (const std::string prefix : {"grid_", "appearance_"})
    {
      if (folder.rfind(prefix, 0) != 0 || (grids_only && prefix != std::string("grid_"))) continue;
      folders.push_back(Folder{path, folder.substr(prefix.size()), prefix == "grid_"});
    }
  }
  std::vector<PackedWifiMap> grids(folders.size());
  std::vector<AppearanceMap> appearances(folders.size());
  // The first folder's error, in folder order, is the one reported (parallelFor's rethrow).
  parallelFor(folders.size(),
              [&](std::size_t i)
              {
                const Folder& f = folders[i];
                if (!isValidMapName(f.name))
                  throw InputError(f.path.string(), 0,
                                   "map name '" + f.name + "' is not [a-z0-9_]+");
                if (f.grid)
                  grids[i] = readPackedGridWifiCsv((f.path / "wifi.csv").string(), f.name);
                else
                  appearances[i] = readAppearanceMap(f.path.string(), f.name);
              });
  PackedDataset dataset;
  for (std::size_t i = 0; i < folders.size(); ++i)
  {
    if (folders[i].grid)
      dataset.grid_maps.push_back(std::move(grids[i]));
    else
      dataset.appearance_maps.push_back(std::move(appearances[i]));
  }
  if (dataset.grid_maps.empty()) throw InputError(directory, 0, "no grid_<name>/ map");
  return dataset;
}

/// Each map unpacked, its packed form released as soon as it is.
std::vector<GridWifiMap> unpack(std::vector<PackedWifiMap>&& packed)
{
  std::vector<GridWifiMap> maps;
  for (PackedWifiMap& map : packed)
  {
    maps.push_back(map.unpack());
    map = PackedWifiMap();
  }
  return maps;
}
}  // namespace

PackedDataset readPackedDataset(const std::string& directory)
{
  PackedDataset dataset = readMapFolders(directory, false);
  if (dataset.appearance_maps.empty()) throw InputError(directory, 0, "no appearance_<name>/ map");
  return dataset;
}

Dataset readDataset(const std::string& directory)
{
  PackedDataset packed = readPackedDataset(directory);
  return Dataset{unpack(std::move(packed.grid_maps)), std::move(packed.appearance_maps)};
}

std::vector<GridWifiMap> readGridMaps(const std::string& directory)
{
  return unpack(readMapFolders(directory, true).grid_maps);
}

void writeGridWifiCsv(const GridWifiMap& map, const std::string& path)
{
  std::ostringstream out;
  out << "stamp,x,y,bssid,rssi\n";
  for (const GridScan& scan : map.scans)
    appendReadings(out,
                   formatNumber(scan.stamp, 3) + "," + formatNumber(scan.position.x(), 3) + "," +
                       formatNumber(scan.position.y(), 3) + ",",
                   scan.readings);
  writeAtomically(path, out.str());
}

void writeAppearanceMap(const AppearanceMap& map, const std::string& directory)
{
  fs::create_directories(directory);
  std::ostringstream vertices;
  vertices << "id,stamp,bssid,rssi\n";
  for (const AppearanceVertex& vertex : map.vertices)
  {
    const std::string prefix =
        std::to_string(vertex.id) + "," + formatNumber(vertex.stamp, 3) + ",";
    if (vertex.readings.empty()) vertices << prefix << ",\n";
    appendReadings(vertices, prefix, vertex.readings);
  }
  writeAtomically(directory + "/vertices.csv", vertices.str());
  std::ostringstream edges;
  edges << "source,target,weight\n";
  for (const AppearanceEdge& edge : map.edges)
    edges << edge.source << "," << edge.target << "," << formatNumber(edge.weight, 0) << "\n";
  writeAtomically(directory + "/edges.csv", edges.str());
}

void writeDataset(const Dataset& dataset, const std::string& directory)
{
  for (const GridWifiMap& map : dataset.grid_maps)
  {
    const std::string folder = directory + "/grid_" + map.name;
    fs::create_directories(folder);
    writeGridWifiCsv(map, folder + "/wifi.csv");
  }
  for (const AppearanceMap& map : dataset.appearance_maps)
    writeAppearanceMap(map, directory + "/appearance_" + map.name);
}

void writeMergedCsv(const std::vector<VertexPlacement>& placements, const std::string& path,
                    bool qualify_ids)
{
  std::ostringstream out;
  out << "id,map,x,y,confidence,sigma\n";
  for (const VertexPlacement& p : placements)
  {
    if (qualify_ids) out << p.appearance_map << "/";
    out << p.id << "," << p.grid_map << ",";
    if (p.placed())
      out << formatNumber(p.position.x(), 3) << "," << formatNumber(p.position.y(), 3) << ","
          << formatNumber(p.overlap_confidence, 3) << "," << formatNumber(p.position_sigma, 3);
    else
      out << ",," << formatNumber(p.overlap_confidence, 3) << ",";
    out << "\n";
  }
  writeAtomically(path, out.str());
}

namespace
{
/// Splits "<appearance>/<id>" (or a bare id) of merged.csv and truth files.
std::pair<std::string, std::string> splitQualifiedId(const std::string& text)
{
  const auto slash = text.find('/');
  if (slash == std::string::npos) return {"", text};
  return {text.substr(0, slash), text.substr(slash + 1)};
}
}  // namespace

std::vector<VertexPlacement> readMergedCsv(const std::string& path)
{
  CsvReader csv(path, {"id", "map", "x", "y"});
  std::vector<VertexPlacement> placements;
  std::vector<std::string> f;
  while (csv.next(f))
  {
    VertexPlacement p;
    const auto [appearance, id] = splitQualifiedId(f[0]);
    p.appearance_map = appearance;
    p.id = csv.vertexId(id, "id");
    p.grid_map = f[1];
    if (p.placed()) p.position = {csv.number(f[2], "x"), csv.number(f[3], "y")};
    if (f.size() > 4 && !f[4].empty()) p.overlap_confidence = csv.number(f[4], "confidence");
    if (f.size() > 5 && !f[5].empty()) p.position_sigma = csv.number(f[5], "sigma");
    placements.push_back(p);
  }
  return placements;
}

std::vector<TruthVertex> readTruth(const std::string& dataset_directory)
{
  std::vector<TruthVertex> truth;
  const fs::path folder = fs::path(dataset_directory) / "truth";
  if (!fs::is_directory(folder)) return truth;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
  {
    const std::string name = entry.path().filename().string();
    if (name.rfind("appearance_", 0) == 0 && entry.path().extension() == ".csv")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files)
  {
    const std::string map_name = file.stem().string().substr(std::string("appearance_").size());
    CsvReader csv(file.string(), {"id", "map", "x", "y", "world_x", "world_y"});
    std::vector<std::string> f;
    while (csv.next(f))
    {
      TruthVertex t;
      t.appearance_map = map_name;
      t.id = csv.vertexId(f[0], "id");
      t.grid_map = f[1];
      if (!t.grid_map.empty()) t.position = {csv.number(f[2], "x"), csv.number(f[3], "y")};
      t.world = {csv.number(f[4], "world_x"), csv.number(f[5], "world_y")};
      truth.push_back(t);
    }
  }
  return truth;
}

void writeTruth(const std::vector<TruthVertex>& truth, const std::string& dataset_directory)
{
  const fs::path folder = fs::path(dataset_directory) / "truth";
  fs::create_directories(folder);
  std::map<std::string, std::ostringstream> files;
  for (const TruthVertex& t : truth)
  {
    std::ostringstream& out = files[t.appearance_map];
    if (out.tellp() == 0) out << "id,map,x,y,world_x,world_y\n";
    out << t.id << "," << t.grid_map << ",";
    if (!t.grid_map.empty())
      out << formatNumber(t.position.x(), 3) << "," << formatNumber(t.position.y(), 3);
    else
      out << ",";
    out << "," << formatNumber(t.world.x(), 3) << "," << formatNumber(t.world.y(), 3) << "\n";
  }
  for (auto& [name, out] : files)
    writeAtomically((folder / ("appearance_" + name + ".csv")).string(), out.str());
}

}  // namespace wifi_map_merge
