// `wmm realdata`: a two-robot dataset from a real WiFi fingerprint database (docs/sim.md).
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "wifi_map_merge/sim/realdata.h"
#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/tools/command.h"

namespace
{
namespace sim = wifi_map_merge::sim;

int runRealData(const wifi_map_merge::tools::CommandArgs& args)
{
  wifi_map_merge::tools::CommandLine cli(
      "realdata", "A two-robot dataset from a real WiFi fingerprint database (docs/sim.md).");
  sim::RealDataOptions real;
  std::string out, frames = "identity";
  long seed = 1;
  cli.positional("NAME", real.name,
                 "DSI1, DSI2, LIB1, LIB2, TUT1..TUT7 (files NAME_train.csv.gz, NAME_test.csv.gz)");
  cli.option("--out", out, "the dataset to write", true);
  cli.option("--data", real.data_directory, "the folder of the databases");
  cli.option("--seed", seed, "seed (>= 0)");
  cli.option("--floor", real.floor, "the floor; -1: the one with the most training records");
  cli.option("--grid-fraction", real.grid_fraction, "share of the floor the grid robot covers");
  cli.option("--inside-radius", real.inside_radius, "metres: inside a grid map");
  cli.option("--coverage-radius", real.coverage_radius, "metres: the grid robot's coverage");
  cli.option("--frames", frames, "identity or random: the grid map's frame");
  cli.option("--grid-robots", real.grid_robots, "2 or 3 grid robots (0: one)");
  cli.option("--common-area", real.common_area, "with --grid-robots: their common share");
  if (!cli.parse(args)) return 0;
  if (seed < 0) throw std::invalid_argument("option --seed must not be negative");
  real.seed = static_cast<std::uint64_t>(seed);
  if (frames != "random" && frames != "identity")
    throw std::invalid_argument("option --frames must be random or identity, got '" + frames + "'");
  real.random_frames = frames == "random";
  if (real.grid_robots != 0 && real.grid_robots != 2 && real.grid_robots != 3)
    throw std::invalid_argument("option --grid-robots must be 2 or 3, got " +
                                std::to_string(real.grid_robots));
  if (cli.given("--common-area") && real.grid_robots == 0)
    throw std::invalid_argument("option --common-area needs --grid-robots");

  const sim::SimulatedDataset data = sim::convertRealData(real);
  sim::writeSimulatedDataset(data, out);
  std::size_t inside = 0;
  for (const auto& t : data.truth) inside += t.grid_map.empty() ? 0 : 1;
  std::cout << "wrote " << out << ": " << real.name << ", "
            << data.dataset.grid_maps.front().scans.size() << " grid records, " << data.truth.size()
            << " vertices (" << inside << " inside), "
            << data.dataset.appearance_maps.front().edges.size() << " edges\n";
  for (const sim::GridOverlapTruth& g : data.grid_overlaps)
    std::cout << "grid maps " << g.map << "-" << g.other << ": " << g.overlap
              << " of the records within " << real.inside_radius << " m of the other's"
              << (std::isnan(g.common_area) ? std::string()
                                            : ", common area " + std::to_string(g.common_area))
              << "\n";
  return 0;
}
}  // namespace

WMM_REGISTER_COMMAND("realdata", "a two-robot dataset from a real fingerprint database",
                     runRealData);
