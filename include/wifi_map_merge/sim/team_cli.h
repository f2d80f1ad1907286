// The command-line options of a simulated team, shared by `wmm gen` and `wmm simulate` so
// that both read them alike (inline: the option parser lives in the wmm executable).
#pragma once

#include <limits>
#include <stdexcept>
#include <string>

#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace sim
{
constexpr const char* kTeamOptionsUsage =
    "  --world office|two_wing|hall --seed N [--grid-scans N] [--vertices N] [--aps N]\n"
    "  [--card-offset-db X] [--missed P] [--aliasing-edges N] [--frames random|identity]\n"
    "  [--inside-radius M] [--truth-through-walls] [--grid-coverage F (wmm gen only)]\n"
    "  [--grid-robots 2..4 --grid-overlap F (wmm gen only; F in [0, 0.9], 0.15)]\n";

inline std::size_t nonNegativeOption(const tools::OptionParser& options, const std::string& name,
                                     long fallback)
{
  const long value = options.getInt(name, fallback);
  if (value < 0) throw std::invalid_argument("option --" + name + " must not be negative");
  return static_cast<std::size_t>(value);
}

/// Throws std::invalid_argument naming the option that is wrong.
inline TeamOptions teamOptionsFrom(const tools::OptionParser& options)
{
  TeamOptions team;
  team.world = options.get("world", team.world);
  team.seed = nonNegativeOption(options, "seed", 1);
  team.grid_scans = nonNegativeOption(options, "grid-scans", static_cast<long>(team.grid_scans));
  team.vertices = nonNegativeOption(options, "vertices", static_cast<long>(team.vertices));
  team.access_points = static_cast<int>(nonNegativeOption(options, "aps", team.access_points));
  team.camera_card_offset_db =
      options.getDouble("card-offset-db", std::numeric_limits<double>::quiet_NaN());
  team.missed_probability = options.getDouble("missed", team.missed_probability);
  team.aliasing_edges =
      nonNegativeOption(options, "aliasing-edges", static_cast<long>(team.aliasing_edges));
  team.inside_radius = options.getDouble("inside-radius", team.inside_radius);
  team.truth_sees_walls = !options.has("truth-through-walls");
  team.grid_coverage = options.getDouble("grid-coverage", team.grid_coverage);
  team.grid_robots = static_cast<int>(options.getInt("grid-robots", team.grid_robots));
  team.grid_overlap = options.getDouble("grid-overlap", team.grid_overlap);
  if (options.has("grid-overlap") && team.grid_robots == 0)
    throw std::invalid_argument("option --grid-overlap needs --grid-robots");
  const std::string frames = options.get("frames", "random");
  if (frames != "random" && frames != "identity")
    throw std::invalid_argument("option --frames must be random or identity, got '" + frames + "'");
  team.random_frames = frames == "random";
  return team;
}

}  // namespace sim
}  // namespace wifi_map_merge
