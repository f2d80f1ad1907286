// `wmm merge DATASET_DIR --out merged.csv`: the whole engine on a dataset of the contract.
#include <chrono>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "wifi_map_merge/core/alignment_evaluation.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/evaluation.h"
#include "wifi_map_merge/core/merger.h"
#include "wifi_map_merge/tools/command.h"
#include "wifi_map_merge/tools/engine_options.h"
#include "wifi_map_merge/tools/grid_alignment_tool.h"
#include "wifi_map_merge/tools/progress_bar.h"

namespace wifi_map_merge
{
namespace tools
{
namespace
{
/// Each vertex's overlap evidence per grid map (the parts of the calibrated score).
void writeEvidenceCsv(const std::vector<EvidenceRow>& rows, const std::string& path)
{
  std::ofstream out(path, std::ios::trunc);
  out << "appearance,id,map,distance,excess,deficit,dispersion,known_share,margin,offset_db,label,"
         "gap\n";
  for (const EvidenceRow& r : rows)
    out << r.appearance_map << "," << r.id << "," << r.grid_map << "," << r.parts.distance << ","
        << r.parts.excess << "," << r.parts.deficit << "," << r.parts.dispersion << ","
        << r.parts.known_share << "," << r.margin << "," << r.offset_db << "," << r.label << ","
        << r.gap << "\n";
  if (!out.flush()) throw std::runtime_error(path + ": cannot write");
}

/// What the merge decided for each appearance map, on stderr.
void printOverlapSummaries(const Merger& merger)
{
  for (const OverlapSummary& s : merger.overlapSummaries())
  {
    std::cerr << "appearance map '" << s.appearance_map << "': " << s.vertices << " vertices";
    for (const auto& [grid, count] : s.vertices_in)
    {
      std::cerr << ", " << count << " in '" << grid << "'";
      const auto offset = s.card_offset_db.find(grid);
      if (offset != s.card_offset_db.end())
        std::cerr << " (card offset " << offset->second << " dB)";
      const auto added = s.new_access_points.find(grid);
      if (added != s.new_access_points.end() && added->second > 0)
        std::cerr << " (" << added->second << " access points new to it ignored)";
      const auto unheard = s.unheard_rule.find(grid);
      if (unheard != s.unheard_rule.end() && unheard->second) std::cerr << " (unheard rule)";
    }
    std::cerr << ", " << s.vertices_outside << " outside every grid map; " << s.verdict() << "\n";
    for (const auto& [grid, count] : s.vertices_in)
      if (count == 0)
        std::cerr << "  note: appearance map '" << s.appearance_map
                  << "' does not overlap grid map '" << grid << "'\n";
  }
}

/// --times: the seconds of each stage, on stderr.
void printTimes(const StageTimes& t, double read, double total)
{
  std::cerr << "times_s: read " << read << " train " << t.train << " (features "
            << t.training.features << " clustering " << t.training.clustering << " forest "
            << t.training.forest << " calibration " << t.training.calibration << ")"
            << " evaluate " << t.evaluate << " overlap " << t.overlap << " place " << t.place
            << " total " << total << "\n";
}

int runMerge(const CommandArgs& args)
{
  CommandLine cli("merge",
                  "The whole engine on a dataset: grid maps + appearance maps -> "
                  "merged.csv (docs/formats.md). Engine options: docs/merger.md.");
  std::string dataset, out, evidence, transforms;
  bool times = false;
  cli.positional("DATASET_DIR", dataset, "the dataset (docs/formats.md)");
  cli.option("--out", out, "merged.csv to write", true);
  cli.flag("--times", times, "print the time of each stage");
  cli.option("--evidence", evidence, "also write each vertex's overlap evidence per grid map");
  cli.option("--transforms", transforms,
             "also align the grid maps (options --align-*, --root, --no-grid-refine) and write "
             "transforms.csv");
  const ProgressArguments progress_arguments(cli);
  const EngineArguments engine_arguments(cli);
  AlignmentArguments alignment(cli);
  if (!cli.parse(args)) return 0;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const EngineOptions engine = engine_arguments.options();
  if (cli.given("--seed")) alignment.useSeed(engine.forest.seed);
  ProgressReporter progress(std::cerr, progress_arguments.mode());
  PackedDataset loaded;
  try
  {
    loaded = asStage(progress, "read " + dataset, [&] { return readPackedDataset(dataset); });
  }
  catch (const InputError& error)
  {
    std::cerr << "wmm merge: " << error.what() << "\n";
    return 1;
  }
  const auto read = Clock::now();
  Merger merger(engine);
  merger.setProgress(progress.sink());
  // Without --transforms nothing reads the grid maps' readings again: each is released once
  // trained (a building's WiFi log is most of a large merge's memory).
  const bool align = cli.given("--transforms");
  std::vector<GridWifiMap> grid_maps;
  for (PackedWifiMap& map : loaded.grid_maps)
  {
    merger.setGridMap(map);
    if (align) grid_maps.push_back(map.unpack());
    map = PackedWifiMap();
  }
  for (const AppearanceMap& map : loaded.appearance_maps) merger.addAppearanceMap(map);
  merger.merge();
  asStage(progress, "write " + out,
          [&] { writeMergedCsv(merger.placements(), out, loaded.appearance_maps.size() > 1); });
  if (cli.given("--evidence")) writeEvidenceCsv(merger.evidenceRows(), evidence);
  if (cli.given("--transforms"))
    asStage(progress, "align the grid maps",
            [&]
            { writeTransformsCsv(alignDatasetGrids(grid_maps, dataset, alignment), transforms); });
  printOverlapSummaries(merger);
  if (times)
    printTimes(merger.stageTimes(), std::chrono::duration<double>(read - start).count(),
               std::chrono::duration<double>(Clock::now() - start).count());
  return 0;
}

/// Each transform against truth/frames.csv: printed, and written to `errors_csv` if not empty.
int evaluateTransformsFile(const std::string& dataset, const std::string& transforms,
                           const std::string& errors_csv)
{
  const auto frames = readTrueFrames(dataset);
  if (frames.empty())
  {
    std::cerr << "wmm eval: " << dataset << "/truth has no frames.csv\n";
    return 1;
  }
  const auto rows =
      evaluateTransforms(readTransformsCsv(transforms), frames, readGridMaps(dataset));
  for (const TransformError& r : rows)
  {
    std::cout << "transform " << r.map << " in " << (r.parent.empty() ? "-" : r.parent) << ": ";
    if (r.estimated)
      std::cout << "translation_error " << r.translation_error << " rotation_error_deg "
                << r.rotation_error_deg << "\n";
    else
      std::cout << "not aligned\n";
  }
  if (!errors_csv.empty()) writeTransformErrorsCsv(rows, errors_csv);
  return 0;
}

int runEval(const CommandArgs& args)
{
  CommandLine cli("eval", "Compares merged.csv and/or transforms.csv with the dataset's truth/.");
  std::string dataset, merged, transforms, transforms_csv;
  cli.positional("DATASET_DIR", dataset, "the dataset, with truth/");
  cli.positional("MERGED_CSV", merged, "the merge to score (optional with --transforms)", false);
  cli.option("--transforms", transforms, "transforms.csv to score against truth/frames.csv");
  cli.option("--transforms-csv", transforms_csv, "write the transforms' errors here");
  if (!cli.parse(args)) return 0;
  if (merged.empty() && transforms.empty())
    throw UsageError("MERGED_CSV is required without --transforms");
  try
  {
    if (!transforms.empty() && evaluateTransformsFile(dataset, transforms, transforms_csv) != 0)
      return 1;
  }
  catch (const InputError& error)
  {
    std::cerr << "wmm eval: " << error.what() << "\n";
    return 1;
  }
  if (merged.empty()) return 0;
  const auto truth = readTruth(dataset);
  if (truth.empty())
  {
    std::cerr << "wmm eval: " << dataset << "/truth has no appearance_<name>.csv\n";
    return 1;
  }
  std::cout << formatEvaluation(evaluateMerge(readMergedCsv(merged), truth));
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("merge",
                     "merge a dataset directory: grid maps + appearance maps -> merged.csv",
                     runMerge);
WMM_REGISTER_COMMAND("eval", "compare merged.csv and/or transforms.csv with the dataset's truth/",
                     runEval);

}  // namespace tools
}  // namespace wifi_map_merge
