// Benchmark helpers behind `make bench` (never used by tests):
//   wmm tile DATASET_DIR --times N --out DIR   a building N times the size: copies of the
//       dataset side by side, 200 m apart, each copy with its own access points (BSSIDs
//       suffixed) and vertex ids, so that every stage sees N times the data;
//   wmm incremental DATASET_DIR [--add N]      merges all but the last N vertices of the first
//       appearance map, then adds them one at a time (with their edges to earlier vertices),
//       timing each decideOverlap + place.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <set>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/merger.h"
#include "wifi_map_merge/tools/command.h"
#include "wifi_map_merge/tools/engine_options.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
std::vector<WifiReading> renamed(std::vector<WifiReading> readings, long copy)
{
  // Tile 0 keeps the original names; others get a distinct last octet pair.
  if (copy == 0) return readings;
  for (WifiReading& r : readings) r.bssid = "t" + std::to_string(copy) + "_" + r.bssid;
  for (WifiReading& r : readings) std::replace(r.bssid.begin(), r.bssid.end(), ':', '_');
  return readings;
}

int runTile(const CommandArgs& args)
{
  CommandLine cli("tile",
                  "Benchmark: a building N times the size, copies of the dataset side "
                  "by side, 200 m apart, each with its own access points and vertex ids.");
  std::string dataset, out;
  long times = 0;
  cli.positional("DATASET_DIR", dataset, "the dataset to copy");
  cli.option("--times", times, "copies (>= 1)");
  cli.option("--out", out, "the dataset to write", true);
  if (!cli.parse(args)) return 0;
  if (times < 1) throw UsageError("--times needs a count >= 1");
  const Dataset source = readDataset(dataset);
  Dataset tiled;
  VertexId id_stride = 1;
  for (const AppearanceMap& map : source.appearance_maps)
    for (const AppearanceVertex& v : map.vertices) id_stride = std::max(id_stride, v.id + 1);
  for (const GridWifiMap& map : source.grid_maps)
  {
    GridWifiMap big{map.name, {}};
    for (long copy = 0; copy < times; ++copy)
      for (GridScan scan : map.scans)
      {
        scan.position.x() += 200.0 * static_cast<double>(copy);
        scan.readings = renamed(scan.readings, copy);
        big.scans.push_back(scan);
      }
    tiled.grid_maps.push_back(big);
  }
  for (const AppearanceMap& map : source.appearance_maps)
  {
    AppearanceMap big{map.name, {}, {}};
    for (long copy = 0; copy < times; ++copy)
    {
      const VertexId offset = id_stride * static_cast<VertexId>(copy);
      for (AppearanceVertex v : map.vertices)
      {
        v.id += offset;
        v.readings = renamed(v.readings, copy);
        big.vertices.push_back(v);
      }
      for (AppearanceEdge e : map.edges)
      {
        e.source += offset;
        e.target += offset;
        big.edges.push_back(e);
      }
    }
    tiled.appearance_maps.push_back(big);
  }
  writeDataset(tiled, out);
  return 0;
}

double millisecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

int runIncremental(const CommandArgs& args)
{
  CommandLine cli("incremental",
                  "Benchmark: merges all but the last N vertices of the first "
                  "appearance map, then adds them one at a time, timing each.");
  std::string directory;
  long add = 20;
  cli.positional("DATASET_DIR", directory, "the dataset");
  cli.option("--add", add, "vertices added one at a time (>= 1)");
  const EngineArguments engine(cli);
  if (!cli.parse(args)) return 0;
  if (add < 1) throw UsageError("--add needs a count >= 1");
  const Dataset dataset = readDataset(directory);
  if (dataset.appearance_maps.empty() ||
      dataset.appearance_maps[0].vertices.size() <= static_cast<std::size_t>(add))
  {
    std::cerr << "wmm incremental: the first appearance map needs more than " << add
              << " vertices\n";
    return 1;
  }
  Merger merger(engine.options());
  for (const GridWifiMap& map : dataset.grid_maps) merger.setGridMap(map);
  const AppearanceMap& map = dataset.appearance_maps[0];
  const std::size_t first = map.vertices.size() - static_cast<std::size_t>(add);
  std::set<VertexId> known;
  AppearanceMap initial{
      map.name, {map.vertices.begin(), map.vertices.begin() + static_cast<long>(first)}, {}};
  for (const auto& v : initial.vertices) known.insert(v.id);
  for (const AppearanceEdge& e : map.edges)
    if (known.count(e.source) && known.count(e.target)) initial.edges.push_back(e);
  auto start = std::chrono::steady_clock::now();
  merger.addAppearanceMap(initial);
  merger.merge();
  std::cout << "initial_merge_ms " << millisecondsSince(start) << " (" << first << " vertices)\n";

  std::vector<double> times;
  for (std::size_t v = first; v < map.vertices.size(); ++v)
  {
    const AppearanceVertex& vertex = map.vertices[v];
    known.insert(vertex.id);
    std::vector<AppearanceEdge> edges;
    for (const AppearanceEdge& e : map.edges)
      if ((e.source == vertex.id || e.target == vertex.id) && known.count(e.source) &&
          known.count(e.target))
        edges.push_back(e);
    start = std::chrono::steady_clock::now();
    merger.addVertices(map.name, {vertex}, edges);
    merger.merge();
    times.push_back(millisecondsSince(start));
  }
  std::sort(times.begin(), times.end());
  std::cout << "add_one_vertex_ms median " << times[times.size() / 2] << " max " << times.back()
            << " over " << times.size() << " additions\n";
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("tile", "benchmark: a dataset N times the size, copies side by side", runTile);
WMM_REGISTER_COMMAND("incremental", "benchmark: time adding vertices one at a time to a merged map",
                     runIncremental);

}  // namespace tools
}  // namespace wifi_map_merge
