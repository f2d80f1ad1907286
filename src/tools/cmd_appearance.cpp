// `wmm appearance`: builds a camera robot's appearance_<name>/ folder (vertices.csv, edges.csv,
// images/) from stamped images and a WiFi log, offline.
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <utility>

#include "wifi_map_merge/appearance/graph_builder.h"
#include "wifi_map_merge/appearance/offline_input.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/tools/command.h"

namespace
{
namespace app = wifi_map_merge::appearance;
namespace fs = std::filesystem;

const char* const kUsage =
    "usage: wmm appearance --images DIR --wifi WIFI.csv --out appearance_<name>/\n"
    "         [--threshold N] [--candidates K] [--max-candidates M] [--recent N]\n"
    "         [--max-gap SECONDS]\n"
    "         [--max-features N] [--model fundamental|homography]\n"
    "         [--selection vocabulary|brute_force] [--image-format png|jpg|none]\n"
    "  DIR holds <stamp>.png|jpg images, or any names listed in DIR/stamps.csv (file,stamp).\n"
    "  WIFI.csv has the columns stamp,bssid,rssi (one row per access point heard).\n";

/// The map's name from `appearance_<name>`, as the file contract spells the folder.
std::string mapNameOf(const std::string& out)
{
  const std::string folder =
      fs::path(out).lexically_normal().filename().empty()
          ? fs::path(out).lexically_normal().parent_path().filename().string()
          : fs::path(out).lexically_normal().filename().string();
  const std::string prefix = "appearance_";
  if (folder.rfind(prefix, 0) != 0 || !wifi_map_merge::isValidMapName(folder.substr(prefix.size())))
    throw std::invalid_argument(
        "--out must name a folder appearance_<name> with <name> in "
        "[a-z0-9_]+, got '" +
        out + "'");
  return folder.substr(prefix.size());
}

app::AppearanceParameters parametersFrom(const wifi_map_merge::tools::OptionParser& options)
{
  app::AppearanceParameters p;
  p.similarity_threshold = static_cast<int>(options.getInt("threshold", p.similarity_threshold));
  p.candidates = static_cast<int>(options.getInt("candidates", p.candidates));
  p.max_candidates = static_cast<int>(options.getInt("max-candidates", p.max_candidates));
  p.recent_candidates = static_cast<int>(options.getInt("recent", p.recent_candidates));
  p.max_wifi_gap = options.getDouble("max-gap", p.max_wifi_gap);
  p.features.max_features =
      static_cast<int>(options.getInt("max-features", p.features.max_features));
  p.features.model = app::parseGeometricModel(options.get("model", "fundamental"), "--model");
  p.selection = app::parseCandidateSelection(options.get("selection", "vocabulary"), "--selection");
  p.image_format = options.get("image-format", "png");
  try
  {
    app::validate(p, "--");
  }
  catch (const std::invalid_argument& error)
  {
    // validate() names the fields; say the option that sets each one instead.
    std::string text = error.what();
    for (const auto& [field, option] :
         {std::pair<std::string, std::string>{"--similarity_threshold", "--threshold"},
          {"--max_candidates", "--max-candidates"},
          {"--recent_candidates", "--recent"},
          {"--max_wifi_gap", "--max-gap"},
          {"--max_features", "--max-features"},
          {"--image_format", "--image-format"}})
    {
      const std::size_t at = text.find(field);
      if (at != std::string::npos) text.replace(at, field.size(), option);
    }
    throw std::invalid_argument(text);
  }
  return p;
}

int runAppearance(const wifi_map_merge::tools::CommandArgs& args)
{
  const wifi_map_merge::tools::OptionParser options(args);
  if (options.has("help"))
  {
    std::cout << kUsage;
    return 0;
  }
  if (options.has("bag"))
  {
    std::cerr << "wmm appearance: --bag is not supported yet; extract the images and the WiFi "
                 "log to files first\n";
    return 2;
  }
  for (const char* required : {"images", "wifi", "out"})
    if (options.get(required, "").empty())
    {
      std::cerr << "wmm appearance: missing --" << required << "\n" << kUsage;
      return 2;
    }
  const std::string out = options.get("out", "");
  const std::string name = mapNameOf(out);
  app::AppearanceGraphBuilder builder(parametersFrom(options));

  // Everything is read and built before anything is written: a bad input leaves no folder.
  const auto images = app::listStampedImages(options.get("images", ""));
  const auto scans = app::readWifiScanCsv(options.get("wifi", ""));
  app::buildFromFiles(images, scans, builder);
  const wifi_map_merge::AppearanceMap map = builder.map(name);
  app::saveAppearanceFolder(builder, map, out);

  const app::BuilderStatistics statistics = builder.statistics();
  std::cout << "appearance_" << name << ": " << map.vertices.size() << " vertices, "
            << map.edges.size() << " edges, " << statistics.stale_wifi
            << " vertices with WiFi beyond --max-gap, written to " << out << "\n";
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("appearance", "build an appearance graph from stamped images and WiFi",
                     runAppearance);
