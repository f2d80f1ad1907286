// `wmm gen`: a simulated team's dataset (see docs/sim.md), or the built-in floor plans.
#include <iostream>
#include <stdexcept>

#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/sim/team_cli.h"
#include "wifi_map_merge/sim/true_grid.h"
#include "wifi_map_merge/sim/world.h"
#include "wifi_map_merge/tools/command.h"

namespace
{
namespace sim = wifi_map_merge::sim;

const char* const kUsage =
    "usage: wmm gen --out DIR [team options]\n"
    "       wmm gen --write-maps DIR   (writes <world>.pgm/.yaml/_walls.csv of every world)\n"
    "team options:\n";

int runGen(const wifi_map_merge::tools::CommandArgs& args)
{
  const wifi_map_merge::tools::OptionParser options(args);
  if (options.has("help"))
  {
    std::cout << kUsage << sim::kTeamOptionsUsage;
    return 0;
  }
  if (options.has("write-maps"))
  {
    const std::string directory = options.get("write-maps", "");
    if (directory.empty()) throw std::invalid_argument("option --write-maps needs a directory");
    for (const std::string& name : sim::worldNames())
      sim::writeMapFiles(sim::makeWorld(name), directory);
    std::cout << "wrote the floor plans of " << sim::worldNames().size() << " worlds to "
              << directory << "\n";
    return 0;
  }
  if (!options.has("out") || !options.positional().empty())
  {
    std::cerr << kUsage << sim::kTeamOptionsUsage;
    return 2;
  }
  const sim::TeamOptions team = sim::teamOptionsFrom(options);
  const sim::SimulatedTeam simulated = sim::simulateTeam(team);
  const std::string out = options.get("out", "");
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
