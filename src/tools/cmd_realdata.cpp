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

const char* const kUsage =
    "usage: wmm realdata NAME --out DIR [--data DIR] [--seed N] [--floor F]\n"
    "                    [--grid-fraction F] [--inside-radius M] [--coverage-radius M] [--frames "
    "identity|random]\n"
    "                    [--grid-robots 2|3 [--common-area F (0.3)]]\n"
    "  NAME: DSI1, DSI2, LIB1, LIB2, TUT1..TUT7 (files NAME_train.csv.gz, NAME_test.csv.gz)\n";

int runRealData(const wifi_map_merge::tools::CommandArgs& args)
{
  const wifi_map_merge::tools::OptionParser options(args);
  if (options.has("help"))
  {
    std::cout << kUsage;
    return 0;
  }
  if (options.positional().size() != 1 || !options.has("out"))
  {
    std::cerr << kUsage;
    return 2;
  }
  sim::RealDataOptions real;
  real.name = options.positional()[0];
  real.data_directory = options.get("data", real.data_directory);
  const long seed = options.getInt("seed", 1);
  if (seed < 0) throw std::invalid_argument("option --seed must not be negative");
  real.seed = static_cast<std::uint64_t>(seed);
  real.floor = static_cast<int>(options.getInt("floor", -1));
  real.grid_fraction = options.getDouble("grid-fraction", real.grid_fraction);
  real.inside_radius = options.getDouble("inside-radius", real.inside_radius);
  real.coverage_radius = options.getDouble("coverage-radius", real.coverage_radius);
  const std::string frames = options.get("frames", "identity");
  if (frames != "random" && frames != "identity")
    throw std::invalid_argument("option --frames must be random or identity, got '" + frames + "'");
  real.random_frames = frames == "random";
  real.grid_robots = static_cast<int>(options.getInt("grid-robots", 0));
  if (real.grid_robots != 0 && real.grid_robots != 2 && real.grid_robots != 3)
    throw std::invalid_argument("option --grid-robots must be 2 or 3, got " +
                                std::to_string(real.grid_robots));
  if (options.has("common-area") && real.grid_robots == 0)
    throw std::invalid_argument("option --common-area needs --grid-robots");
  real.common_area = options.getDouble("common-area", real.common_area);

  const sim::SimulatedDataset data = sim::convertRealData(real);
  const std::string out = options.get("out", "");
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
