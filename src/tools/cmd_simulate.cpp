// `wmm simulate`: a simulated team recorded as real robots record (one rosbag per robot), plus
// its contract dataset, truth and camera files (docs/sim.md).
#include <iostream>
#include <stdexcept>

#include "../sim_ros/team_bags.h"
#include "team_cli.h"
#include "wifi_map_merge/sim/relabel.h"
#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/sim/true_grid.h"
#include "wifi_map_merge/tools/command.h"
#include "wifi_map_merge/tools/progress_bar.h"

namespace
{
namespace sim = wifi_map_merge::sim;
namespace sim_ros = wifi_map_merge::sim_ros;
namespace tools = wifi_map_merge::tools;

int runSimulate(const wifi_map_merge::tools::CommandArgs& args)
{
  wifi_map_merge::tools::CommandLine cli(
      "simulate",
      "A simulated team recorded as real robots record: DIR/bags/<robot>.bag (one per grid "
      "robot, also with --grid-robots, and the camera robot's), the dataset of "
      "`wmm gen`, DIR/truth/poses_<robot>.csv and (unless --no-images) DIR/camera/ and "
      "DIR/appearance_<name>/images/ (docs/sim.md). With --relabel DIR: rewrites "
      "DIR/truth/appearance_<name>.csv for appearance maps built from DIR/camera/ by the "
      "appearance mapper (vertex stamps -> DIR/truth/poses_camera_robot.csv).");
  std::string out, relabel;
  sim_ros::BagOptions bags;
  bool no_images = false;
  cli.option("--out", out, "the folder to write");
  cli.option("--relabel", relabel, "relabel this dataset's truth instead (see above)");
  cli.option("--sensor-rate", bags.sensor_rate_hz, "Hz of the laser scans and odometry");
  cli.option("--camera-rate", bags.camera_rate_hz, "Hz of the camera images");
  cli.flag("--no-images", no_images, "no camera images");
  const wifi_map_merge::tools::TeamArguments team_arguments(cli);
  const tools::ProgressArguments progress_arguments(cli);
  if (!cli.parse(args)) return 0;
  if (!relabel.empty())
  {
    const auto truth = sim::relabelFromPoses(relabel, team_arguments.options().inside_radius);
    std::size_t inside = 0;
    for (const auto& t : truth) inside += t.grid_map.empty() ? 0 : 1;
    std::cout << "relabelled " << truth.size() << " vertices of " << relabel << " (" << inside
              << " inside a grid map)\n";
    return 0;
  }
  if (out.empty()) throw wifi_map_merge::tools::UsageError("--out (or --relabel) is required");
  const sim::TeamOptions team_options = team_arguments.options();
  if (team_options.grid_coverage < 1.0)
    throw std::invalid_argument("option --grid-coverage is for wmm gen: the bags keep whole runs");
  bags.write_images = !no_images;
  bags.validate();

  tools::ProgressReporter progress(std::cerr, progress_arguments.mode());
  const sim::SimulatedTeam team = tools::asStage(progress, "simulate the team",
                                                 [&] { return sim::simulateTeam(team_options); });
  tools::asStage(progress, "write the dataset",
                 [&]
                 {
                   sim::writeSimulatedDataset(team.data, out);
                   sim::writeTrueGridMaps(team, out);
                 });
  const auto written =
      tools::asStage(progress, "write the bags",
                     [&] { return sim_ros::writeTeamBags(team, bags, team_options.seed, out); });
  for (const sim_ros::BagSummary& bag : written)
    std::cout << "wrote " << bag.path << ": " << bag.laser_scans << " scans, " << bag.odometry
              << " odometry, " << bag.wifi_scans << " WiFi scans, " << bag.images << " images\n";
  for (const sim::GridOverlapTruth& g : team.data.grid_overlaps)
    std::cout << "overlap " << g.map << "-" << g.other << ": " << g.overlap << "\n";
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("simulate",
                     "record a simulated team as rosbags plus its dataset (docs/sim.md)",
                     runSimulate);
