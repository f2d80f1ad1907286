// The command-line options of a simulated team, shared by `wmm gen` and `wmm simulate` so
// that both declare and check them alike (a private header of the tools).
#pragma once

#include <limits>
#include <stdexcept>
#include <string>

#include "wifi_map_merge/sim/team.h"
#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace tools
{
class TeamArguments
{
 public:
  explicit TeamArguments(CommandLine& cli) : cli_(cli)
  {
    cli.option("--world", team_.world, "office, two_wing or hall");
    cli.option("--seed", seed_, "seed of the world's radio and routes (>= 0)");
    cli.option("--grid-scans", grid_scans_, "WiFi scans of the grid robot");
    cli.option("--vertices", vertices_, "vertices of the camera robot");
    cli.option("--aps", access_points_, "access points");
    cli.option("--card-offset-db", card_offset_db_,
               "the camera robot's card offset, dB (default: drawn)");
    cli.option("--missed", team_.missed_probability,
               "probability that a scan misses an access point");
    cli.option("--aliasing-edges", aliasing_edges_, "false loop-closure edges");
    cli.option("--frames", frames_, "random or identity: the maps' frames");
    cli.option("--inside-radius", team_.inside_radius,
               "metres: a vertex this close to a grid scan is inside");
    cli.flag("--truth-through-walls", truth_through_walls_,
             "inside by distance alone, walls ignored");
    cli.option("--grid-coverage", team_.grid_coverage,
               "share of the grid robot's log kept (wmm gen only)");
    cli.option("--grid-robots", grid_robots_, "2..4 grid robots along the whole building");
    cli.option("--grid-overlap", team_.grid_overlap,
               "shared share of the grid robots' routes, in [0, 0.9]");
  }

  /// After parsing; throws std::invalid_argument naming the option that is wrong.
  sim::TeamOptions options() const
  {
    sim::TeamOptions team = team_;
    team.seed = count("--seed", seed_);
    team.grid_scans = count("--grid-scans", grid_scans_);
    team.vertices = count("--vertices", vertices_);
    team.access_points = static_cast<int>(count("--aps", access_points_));
    team.aliasing_edges = count("--aliasing-edges", aliasing_edges_);
    team.camera_card_offset_db = card_offset_db_;
    team.truth_sees_walls = !truth_through_walls_;
    team.grid_robots = static_cast<int>(grid_robots_);
    if (cli_.given("--grid-overlap") && team.grid_robots == 0)
      throw std::invalid_argument("option --grid-overlap needs --grid-robots");
    if (frames_ != "random" && frames_ != "identity")
      throw std::invalid_argument("option --frames must be random or identity, got '" + frames_ +
                                  "'");
    team.random_frames = frames_ == "random";
    return team;
  }

 private:
  static std::size_t count(const std::string& name, long value)
  {
    if (value < 0) throw std::invalid_argument("option " + name + " must not be negative");
    return static_cast<std::size_t>(value);
  }

  CommandLine& cli_;
  sim::TeamOptions team_;
  long seed_ = 1;
  long grid_scans_ = static_cast<long>(team_.grid_scans);
  long vertices_ = static_cast<long>(team_.vertices);
  long access_points_ = team_.access_points;
  long aliasing_edges_ = static_cast<long>(team_.aliasing_edges);
  long grid_robots_ = team_.grid_robots;
  double card_offset_db_ = std::numeric_limits<double>::quiet_NaN();
  std::string frames_ = "random";
  bool truth_through_walls_ = false;
};

}  // namespace tools
}  // namespace wifi_map_merge
