// `wmm appearance`: builds a camera robot's appearance_<name>/ folder (vertices.csv, edges.csv,
// images/) offline, from stamped images and a WiFi log, or from a rosbag as the
// appearance_mapper node would (appearance/ros/appearance_bag.h).
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <utility>

#include "wifi_map_merge/appearance/graph_builder.h"
#include "wifi_map_merge/appearance/offline_input.h"
#include "wifi_map_merge/appearance/ros/appearance_bag.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/tools/command.h"

namespace
{
namespace app = wifi_map_merge::appearance;
namespace fs = std::filesystem;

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

/// The graph builder's options; `model` and `selection` are read by name after parsing.
struct AppearanceArguments
{
  app::AppearanceOptions p;
  std::string model = "fundamental", selection = "vocabulary";

  explicit AppearanceArguments(wifi_map_merge::tools::CommandLine& cli)
  {
    p.image_format = "png";
    cli.option("--threshold", p.similarity_threshold, "shared features for an edge (>= 1)");
    cli.option("--candidates", p.candidates, "top-K of the inverted index verified per image");
    cli.option("--max-candidates", p.max_candidates, "at most this many while candidates match");
    cli.option("--recent", p.recent_candidates, "last images always verified");
    cli.option("--max-gap", p.max_wifi_gap, "seconds between an image and its WiFi scan");
    cli.option("--max-features", p.features.max_features, "SIFT features per image");
    cli.option("--model", model, "fundamental or homography: the geometric check");
    cli.option("--selection", selection, "vocabulary or brute_force: the candidates");
    cli.option("--image-format", p.image_format, "png, jpg or none: the images kept");
  }

  app::AppearanceOptions parameters() const;
};

app::AppearanceOptions AppearanceArguments::parameters() const
{
  app::AppearanceOptions p = this->p;
  p.features.model = app::parseGeometricModel(model, "--model");
  p.selection = app::parseCandidateSelection(selection, "--selection");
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

/// The node's topics, frames and keyframe options for --bag, with the node's defaults.
struct BagArguments
{
  app::AppearanceMapperOptions node;

  explicit BagArguments(wifi_map_merge::tools::CommandLine& cli)
  {
    cli.option("--image-topic", node.image_topic, "--bag: the camera's topic (as ~image_topic)");
    cli.option("--image-transport", node.image_transport,
               "--bag: raw (IMAGE_TOPIC) or compressed (IMAGE_TOPIC/compressed)");
    cli.option("--wifi-topic", node.wifi_topic, "--bag: the WifiScan topic (as ~wifi_topic)");
    cli.option("--odom-frame", node.odom_frame,
               "--bag: odometry frame in the bag's /tf (none there: by interval only)");
    cli.option("--base-frame", node.base_frame, "--bag: the robot's frame in the bag's /tf");
    cli.option("--keyframe-distance", node.keyframes.distance,
               "--bag: metres moved for a keyframe");
    cli.option("--keyframe-angle", node.keyframes.angle, "--bag: radians turned for a keyframe");
    cli.option("--keyframe-interval", node.keyframes.interval,
               "--bag: seconds for a keyframe (0 and no odometry: every image)");
  }

  /// The node's parameters for buildFromBag; throws UsageError naming a wrong option.
  app::AppearanceMapperOptions parameters(const app::AppearanceOptions& builder) const
  {
    app::AppearanceMapperOptions p = node;
    p.builder = builder;
    if (p.image_topic.empty() || p.wifi_topic.empty())
      throw wifi_map_merge::tools::UsageError("--image-topic and --wifi-topic must not be empty");
    if (p.image_transport != "raw" && p.image_transport != "compressed")
      throw wifi_map_merge::tools::UsageError("--image-transport must be raw or compressed, got '" +
                                              p.image_transport + "'");
    try
    {
      app::validate(p.keyframes, "--keyframe-");
    }
    catch (const std::invalid_argument& error)
    {
      throw wifi_map_merge::tools::UsageError(error.what());
    }
    return p;
  }
};

/// Reads the bag into `builder`, warning on stderr about each message rejected.
app::BagCounters buildFromBag(const std::string& bag, const BagArguments& arguments,
                              app::AppearanceGraphBuilder& builder)
{
  return app::buildFromBag(bag, arguments.parameters(builder.parameters()), builder,
                           [](const std::string& warning) { std::cerr << warning << "\n"; });
}

int runAppearance(const wifi_map_merge::tools::CommandArgs& args)
{
  wifi_map_merge::tools::CommandLine cli(
      "appearance",
      "A camera robot's appearance_<name>/ folder (vertices.csv, edges.csv, "
      "images/) from stamped images and a WiFi log, or from a rosbag, offline.");
  std::string images_directory, wifi, out, bag;
  cli.option("--images", images_directory,
             "<stamp>.png|jpg images, or any names listed in DIR/stamps.csv (file,stamp)");
  cli.option("--wifi", wifi, "WIFI.csv: stamp,bssid,rssi (one row per access point heard)");
  cli.option("--bag", bag, "a rosbag with images and WiFi scans (instead of --images and --wifi)");
  cli.option("--out", out, "the folder appearance_<name>/ to write", true);
  const AppearanceArguments parameters(cli);
  const BagArguments bag_arguments(cli);
  if (!cli.parse(args)) return 0;
  const bool any_file = !images_directory.empty() || !wifi.empty();
  if (bag.empty() ? images_directory.empty() || wifi.empty() : any_file)
    throw wifi_map_merge::tools::UsageError("give either --images and --wifi, or --bag");
  const std::string name = mapNameOf(out);
  app::AppearanceGraphBuilder builder(parameters.parameters());

  // Everything is read and built before anything is written: a bad input leaves no folder.
  std::string rejected;
  if (bag.empty())
    app::buildFromFiles(app::listStampedImages(images_directory), app::readWifiScanCsv(wifi),
                        builder);
  else
  {
    const app::BagCounters counters = buildFromBag(bag, bag_arguments, builder);
    rejected = ", " + std::to_string(counters.keyframes) + " keyframes of " +
               std::to_string(counters.images) + " images, " + std::to_string(counters.rejected) +
               " messages rejected";
  }
  const wifi_map_merge::AppearanceMap map = builder.map(name);
  app::saveAppearanceFolder(builder, map, out);

  const app::BuilderStatistics statistics = builder.statistics();
  std::cout << "appearance_" << name << ": " << map.vertices.size() << " vertices, "
            << map.edges.size() << " edges, " << statistics.stale_wifi
            << " vertices with WiFi beyond --max-gap" << rejected << ", written to " << out << "\n";
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("appearance", "build an appearance graph from stamped images and WiFi",
                     runAppearance);
