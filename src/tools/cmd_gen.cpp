// `wmm gen`: a simulated team's dataset (see docs/sim.md), or the built-in floor plans.
#include <iostream>
#include <stdexcept>

#include "team_cli.h"
#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/sim/true_grid.h"
#include "wifi_map_merge/sim/world.h"
#include "wifi_map_merge/tools/command.h"

namespace
{
namespace sim = wifi_map_merge::sim;

int runGen(const wifi_map_merge::tools::CommandArgs& args)
{
  wifi_map_merge::tools::CommandLine cli(
      "gen",
      "A simulated team's dataset (docs/sim.md), or with --write-maps the built-in floor "
      "plans (<world>.pgm/.yaml/_walls.csv of every world).");
  std::string out, maps_directory;
  cli.option("--out", out, "the dataset to write");
  cli.option("--write-maps", maps_directory, "write the floor plans of every world here instead");
  const wifi_map_merge::tools::TeamArguments team_arguments(cli);
  if (!cli.parse(args)) return 0;
  if (!maps_directory.empty())
  {
    for (const std::string& name : sim::worldNames())
      sim::writeMapFiles(sim::makeWorld(name), maps_directory);
    std::cout << "wrote the floor plans of " << sim::worldNames().size() << " worlds to "
              << maps_directory << "\n";
    return 0;
  }
  if (out.empty()) throw wifi_map_merge::tools::UsageError("--out (or --write-maps) is required");
  const sim::TeamOptions team = team_arguments.options();
  const sim::SimulatedTeam simulated = sim::simulateTeam(team);
  sim::writeSimulatedDataset(simulated.data, out);
  // The true grids are of the whole runs; a cut log has none to match it.
  if (team.grid_coverage >= 1.0) sim::writeTrueGridMaps(simulated, out);
  std::size_t inside = 0;
  for (const auto& t : simulated.data.truth) inside += t.grid_map.empty() ? 0 : 1;
  std::cout << "wrote " << out << ": world " << team.world << ", "
            << simulated.data.dataset.grid_maps.size() << " grid map(s), "
            << simulated.data.truth.size() << " vertices (" << inside << " inside a grid map), "
            << simulated.radio.accessPoints().size() << " access points\n";
  for (const sim::GridOverlapTruth& g : simulated.data.grid_overlaps)
    std::cout << "overlap " << g.map << "-" << g.other << ": " << g.overlap << "\n";
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("gen", "simulate a team and write its dataset (docs/sim.md)", runGen);
