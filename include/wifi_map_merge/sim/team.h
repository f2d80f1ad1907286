// The built-in simulated team: grid robots and a camera robot driving a world, their WiFi
// scans, the dataset of docs/formats.md they give and its ground truth. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/wifi_types.h"
#include "wifi_map_merge/sim/radio.h"
#include "wifi_map_merge/sim/trajectory.h"
#include "wifi_map_merge/sim/world.h"

namespace wifi_map_merge
{
namespace sim
{
struct TeamOptions
{
  std::string world = "office";
  std::uint64_t seed = 1;
  std::size_t grid_scans = 1000;  ///< per grid robot
  std::size_t vertices = 250;
  int access_points = 75;
  /// The camera card's offset; NaN draws 2..4 dB with a random sign. Grid cards read 0 dB.
  double camera_card_offset_db = std::numeric_limits<double>::quiet_NaN();
  double missed_probability = 0.05;
  std::size_t aliasing_edges = 6;
  bool random_frames = true;   ///< false: every grid map's frame is the world frame
  double inside_radius = 2.0;  ///< a vertex within this of a grid robot's scan lies in its map
  bool truth_sees_walls =
      true;                     ///< false: the truth ignores walls (within inside_radius is inside)
  double speed = 0.5;           ///< m/s
  double scan_rate_hz = 1.5;    ///< grid robots' WiFi scans
  double vertex_spacing = 1.0;  ///< metres between camera vertices
  double edge_radius = 2.0;     ///< appearance edges join vertices this close and in sight
  double lap_jitter = 0.25;     ///< metres, waypoint moves between laps
  double start_stamp = 10.0;
  /// Share (0, 1] of the camera robot's route, cut across the world's longer side, that the
  /// grid robots' logs keep: their scans beyond the cut are dropped from the dataset (not from
  /// the bags: `wmm gen` only). 1 keeps everything; the seed picks the side.
  double grid_coverage = 1.0;
  /// 0: the world's own grid routes. 2..4: that many grid robots along the survey tour (the
  /// whole building), neighbours overlapping by `grid_overlap` (sim/grid_team.h: the share of
  /// one robot's scans within `grid_overlap_radius` of the other's, the larger of the two).
  int grid_robots = 0;
  double grid_overlap = 0.15;
  double grid_overlap_radius = 2.0;
};

/// The rigid transform from the world frame to a grid map's frame: p_map = R(theta) p + t.
struct MapFrame
{
  std::string map;
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  double theta = 0.0;
  Eigen::Vector2d toMap(const Eigen::Vector2d& world) const;
  Eigen::Vector2d toWorld(const Eigen::Vector2d& map_point) const;
};

/// One robot of the team; its WiFi scans were taken at `samples` (world frame).
struct RobotRun
{
  RobotRun(std::string name_, bool camera_, Card card_, Path path_)
      : name(std::move(name_)), camera(camera_), card(std::move(card_)), path(std::move(path_))
  {
  }
  std::string name;  ///< the grid map's or the appearance map's name
  bool camera = false;
  Card card;
  Path path;
  double speed = 0.5;
  double start_stamp = 0.0;  ///< time at distance 0 along path
  std::vector<double> stamps;
  std::vector<Pose2> samples;
  std::vector<std::vector<ApReading>> scans;
  MapFrame frame;  ///< grid robots only
  Pose2 poseAt(double stamp) const { return path.at((stamp - start_stamp) * speed); }
  double endStamp() const { return start_stamp + path.length() / speed; }
};

/// Truth of one grid scan: where it was taken in the map's frame and in the world.
struct GridPoseTruth
{
  double stamp = 0.0;
  Eigen::Vector2d map_position = Eigen::Vector2d::Zero();
  Eigen::Vector2d world = Eigen::Vector2d::Zero();
};

/// The measured overlap of two grid maps (sim/grid_team.h, scanOverlap).
struct GridOverlapTruth
{
  std::string map;
  std::string other;
  double overlap = 0.0;
  double common_area = std::numeric_limits<double>::quiet_NaN();  ///< real data's dealt band
};

/// A dataset with its ground truth, as `wmm gen` and `wmm realdata` write it.
struct SimulatedDataset
{
  Dataset dataset;
  std::vector<TruthVertex> truth;
  std::vector<MapFrame> frames;
  std::map<std::string, std::vector<GridPoseTruth>> grid_truth;
  /// The world's walls (empty for real data): a vertex behind a wall from every scan position
  /// near it lies in a room the grid robot never entered, so not in its map.
  std::vector<Wall> walls;
  /// Every pair of grid maps of a team with chosen overlap (else empty, and no file).
  std::vector<GridOverlapTruth> grid_overlaps;
};

struct SimulatedTeam
{
  World world;
  RadioModel radio;
  std::vector<RobotRun> robots;  ///< grid robots first, then the camera robot
  SimulatedDataset data;
};

SimulatedTeam simulateTeam(const TeamOptions& options);

/// Writes the dataset (writeDataset), truth/appearance_<name>.csv (writeTruth),
/// truth/grid_<name>.csv (stamp,x,y,world_x,world_y), truth/frames.csv (map,tx,ty,theta) and,
/// for a simulated world, truth/walls.csv (x0,y0,x1,y1); truth/grid_overlap.csv
/// (map,other,overlap,common_area) when data.grid_overlaps is not empty.
void writeSimulatedDataset(const SimulatedDataset& data, const std::string& directory);

/// A vertex lies in grid map M when within `radius` of a position where M's robot logged WiFi
/// and in sight of it (no wall of data.walls between them); the truth of the vertices given by
/// their world positions.
std::vector<TruthVertex> labelVertices(const SimulatedDataset& data, const std::string& appearance,
                                       const std::vector<VertexId>& ids,
                                       const std::vector<Eigen::Vector2d>& world_positions,
                                       double radius);

/// One stop-and-scan survey location: the robot stood at `position` for several scans.
struct SurveyLocation
{
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< world frame
  std::vector<std::vector<WifiReading>> observations;
};

/// `count` locations evenly spread over the world's survey routes (the whole building), each
/// with `observations_per_location` scans (the paper's Fig. 3 experiment: 1..20).
std::vector<SurveyLocation> surveyLocations(const RadioModel& radio, const Card& card,
                                            std::size_t count,
                                            std::size_t observations_per_location, Rng& rng);
/// The same with the default radio of a built-in world drawn from `seed`.
std::vector<SurveyLocation> surveyLocations(const std::string& world, std::size_t count,
                                            std::size_t observations_per_location,
                                            std::uint64_t seed);

}  // namespace sim
}  // namespace wifi_map_merge
