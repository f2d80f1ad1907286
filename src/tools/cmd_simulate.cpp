// `wmm simulate`: a simulated team recorded as real robots record (one rosbag per robot), plus
// its contract dataset, truth and camera files (docs/sim.md).
#include <iostream>
#include <stdexcept>

#include "../sim_ros/team_bags.h"
#include "wifi_map_merge/sim/relabel.h"
#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/sim/team_cli.h"
#include "wifi_map_merge/sim/true_grid.h"
#include "wifi_map_merge/tools/command.h"

namespace
{
namespace sim = wifi_map_merge::sim;
namespace sim_ros = wifi_map_merge::sim_ros;

const char* const kUsage =
    "usage: wmm simulate --out DIR [--sensor-rate HZ] [--camera-rate HZ] [--no-images]\n"
    "                    [team options]\n"
    "  writes DIR/bags/<robot>.bag, the dataset of `wmm gen`, DIR/truth/poses_<robot>.csv and\n"
    "  (unless --no-images) DIR/camera/ and DIR/appearance_<name>/images/\n"
    "       wmm simulate --relabel DIR [--inside-radius M]\n"
    "  rewrites DIR/truth/appearance_<name>.csv for appearance maps built from DIR/camera/ by\n"
    "  the appearance mapper (vertex stamps -> DIR/truth/poses_camera_robot.csv)\n"
    "team options:\n";

int runSimulate(const wifi_map_merge::tools::CommandArgs& args)
{
  const wifi_map_merge::tools::OptionParser options(args);
  if (options.has("help"))
  {
    std::cout << kUsage << sim::kTeamOptionsUsage;
    return 0;
  }
  if (options.has("relabel"))
  {
    const std::string directory = options.get("relabel", "");
    if (directory.empty())
      throw std::invalid_argument("option --relabel needs a dataset directory");
    const auto truth = sim::relabelFromPoses(directory, options.getDouble("inside-radius", 2.0));
    std::size_t inside = 0;
    for (const auto& t : truth) inside += t.grid_map.empty() ? 0 : 1;
    std::cout << "relabelled " << truth.size() << " vertices of " << directory << " (" << inside
              << " inside a grid map)\n";
    return 0;
  }
  if (options.get("out", "").empty() || !options.positional().empty())
  {
    std::cerr << kUsage << sim::kTeamOptionsUsage;
    return 2;
  }
  const sim::TeamOptions team_options = sim::teamOptionsFrom(options);
  if (team_options.grid_coverage < 1.0)
    throw std::invalid_argument("option --grid-coverage is for wmm gen: the bags keep whole runs");
  if (team_options.grid_robots > 0)
    throw std::invalid_argument(
        "option --grid-robots is for wmm gen: the bags have one grid robot "
        "per world route");
  sim_ros::BagOptions bags;
  bags.sensor_rate_hz = options.getDouble("sensor-rate", bags.sensor_rate_hz);
  bags.camera_rate_hz = options.getDouble("camera-rate", bags.camera_rate_hz);
  bags.write_images = !options.has("no-images");
  bags.validate();

  const sim::SimulatedTeam team = sim::simulateTeam(team_options);
  const std::string out = options.get("out", "");
  sim::writeSimulatedDataset(team.data, out);
  sim::writeTrueGridMaps(team, out);
  for (const sim_ros::BagSummary& bag : sim_ros::writeTeamBags(team, bags, team_options.seed, out))
    std::cout << "wrote " << bag.path << ": " << bag.laser_scans << " scans, " << bag.odometry
              << " odometry, " << bag.wifi_scans << " WiFi scans, " << bag.images << " images\n";
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("simulate",
                     "record a simulated team as rosbags plus its dataset (docs/sim.md)",
                     runSimulate);
