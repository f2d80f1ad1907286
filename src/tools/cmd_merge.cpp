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

namespace wifi_map_merge
{
namespace tools
{
namespace
{
/// Each vertex's overlap evidence per grid map (the parts of the calibrated score).
void writeEvidenceCsv(const std::vector<EvidenceRow>& rows, const std::string& path)
{
  if (path.empty()) throw std::invalid_argument("option --evidence needs a file");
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

int runMerge(const CommandArgs& args)
{
  const OptionParser options(args);
  if (options.positional().size() != 1 || !options.has("out"))
  {
    std::cerr << "usage: wmm merge DATASET_DIR --out merged.csv " << engineOptionsUsage()
              << " [--times] [--evidence FILE] [--transforms FILE " << alignmentOptionsUsage()
              << "]\n";
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  const EngineOptions engine = engineOptionsFrom(options);
  Dataset dataset;
  try
  {
    dataset = readDataset(options.positional()[0]);
  }
  catch (const InputError& error)
  {
    std::cerr << "wmm merge: " << error.what() << "\n";
    return 1;
  }
  const auto read = std::chrono::steady_clock::now();
  Merger merger(engine);
  for (const GridWifiMap& map : dataset.grid_maps) merger.setGridMap(map);
  for (const AppearanceMap& map : dataset.appearance_maps) merger.addAppearanceMap(map);
  merger.merge();
  writeMergedCsv(merger.placements(), options.get("out", ""), dataset.appearance_maps.size() > 1);
  if (options.has("evidence")) writeEvidenceCsv(merger.evidenceRows(), options.get("evidence", ""));
  if (options.has("transforms"))
  {
    if (options.get("transforms", "").empty())
      throw std::invalid_argument("option --transforms needs a file");
    writeTransformsCsv(alignDatasetGrids(dataset.grid_maps, options.positional()[0], options),
                       options.get("transforms", ""));
  }

  for (const OverlapSummary& s : merger.overlapSummaries())
  {
    std::cerr << "appearance map '" << s.appearance_map << "': " << s.vertices << " vertices";
    for (const auto& [grid, count] : s.vertices_in)
    {
      std::cerr << ", " << count << " in '" << grid << "'";
      const auto offset = s.card_offset_db.find(grid);
      if (offset != s.card_offset_db.end()) std::cerr << " (card offset " << offset->second << " dB)";
      const auto added = s.new_access_points.find(grid);
      if (added != s.new_access_points.end() && added->second > 0)
        std::cerr << " (" << added->second << " access points new to it ignored)";
    }
    std::cerr << ", " << s.vertices_outside << " outside every grid map; " << s.verdict() << "\n";
    for (const auto& [grid, count] : s.vertices_in)
      if (count == 0) std::cerr << "  note: appearance map '" << s.appearance_map << "' does not overlap grid map '" << grid << "'\n";
  }
  if (options.has("times"))
  {
    const StageTimes& t = merger.stageTimes();
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << "times_s: read " << std::chrono::duration<double>(read - start).count() << " train " << t.train
              << " (features " << t.training.features << " clustering " << t.training.clustering << " forest "
              << t.training.forest << " calibration " << t.training.calibration << ")"
              << " evaluate " << t.evaluate << " overlap " << t.overlap << " place " << t.place << " total "
              << total << "\n";
  }
  return 0;
}

/// Each transform against truth/frames.csv: printed, and written with --transforms-csv OUT.
int evaluateTransformsFile(const OptionParser& options)
{
  const std::string dataset = options.positional()[0];
  const auto frames = readTrueFrames(dataset);
  if (frames.empty())
  {
    std::cerr << "wmm eval: " << dataset << "/truth has no frames.csv\n";
    return 1;
  }
  const auto rows = evaluateTransforms(readTransformsCsv(options.get("transforms", "")), frames,
                                       readGridMaps(dataset));
  for (const TransformError& r : rows)
  {
    std::cout << "transform " << r.map << " in " << (r.parent.empty() ? "-" : r.parent) << ": ";
    if (r.estimated)
      std::cout << "translation_error " << r.translation_error << " rotation_error_deg "
                << r.rotation_error_deg << "\n";
    else
      std::cout << "not aligned\n";
  }
  if (options.has("transforms-csv"))
    writeTransformErrorsCsv(rows, options.get("transforms-csv", ""));
  return 0;
}

int runEval(const CommandArgs& args)
{
  const OptionParser options(args);
  const bool transforms = options.has("transforms");
  if (options.positional().size() != 2 && !(transforms && options.positional().size() == 1))
  {
    std::cerr << "usage: wmm eval DATASET_DIR [merged.csv] [--transforms transforms.csv "
                 "[--transforms-csv OUT]]\n";
    return 2;
  }
  try
  {
    if (transforms && evaluateTransformsFile(options) != 0) return 1;
  }
  catch (const InputError& error)
  {
    std::cerr << "wmm eval: " << error.what() << "\n";
    return 1;
  }
  if (options.positional().size() == 1) return 0;
  const auto truth = readTruth(options.positional()[0]);
  if (truth.empty())
  {
    std::cerr << "wmm eval: " << options.positional()[0] << "/truth has no appearance_<name>.csv\n";
    return 1;
  }
  std::cout << formatEvaluation(evaluateMerge(readMergedCsv(options.positional()[1]), truth));
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("merge", "merge a dataset directory: grid maps + appearance maps -> merged.csv", runMerge);
WMM_REGISTER_COMMAND("eval", "compare merged.csv and/or transforms.csv with the dataset's truth/",
                     runEval);

}  // namespace tools
}  // namespace wifi_map_merge
