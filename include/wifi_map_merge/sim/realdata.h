// Two-robot datasets from real WiFi fingerprints (the Torres-Sospedra collection in
// shared/data): the grid robot is the training records in part of one floor, the camera robot
// the test records in walking order. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"
#include "wifi_map_merge/sim/team.h"

namespace wifi_map_merge
{
namespace sim
{
class Rng;

struct FingerprintRecord
{
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  ///< X_m, Y_m
  double height = 0.0;                                 ///< Z_m
  int floor = 0;
  int building = 0;
  std::vector<WifiReading> readings;  ///< the column name (AP001..) is the BSSID
};

/// Reads one gzipped CSV database (header AP001..APnnn,X_m,Y_m,Z_m,FLOOR,BUILDING; 100 is "not
/// detected"). Throws InputError naming the file and line of a malformed row.
std::vector<FingerprintRecord> readFingerprintCsvGz(const std::string& path);

struct RealDataOptions
{
  std::string name;  ///< DSI1, TUT5, LIB1, ...
  std::string data_directory = "/work/shared/data/torres-sospedra-collection";
  std::uint64_t seed = 1;
  int floor = -1;               ///< -1: the floor with the most training records
  double grid_fraction = 0.65;  ///< share of the floor's extent the grid robot covers
  double inside_radius = 2.0;
  /// A test record on the grid robot's side of the split lies in its map when within this of a
  /// grid record: the robot covered that side, its records are only samples of it.
  double coverage_radius = 5.0;
  double edge_max_distance = 3.0;  ///< consecutive test records closer than this are joined
  bool random_frames = false;      ///< true: the grid map gets a random rigid frame
  /// 0: one grid robot. 2..3: the grid part dealt between that many robots along the floor's
  /// longer axis, neighbours sharing a band that holds `common_area` of the smaller one's
  /// records (splitRecords); each robot in its own frame when random_frames.
  int grid_robots = 0;
  double common_area = 0.3;
};

/// Records along one axis (`coordinates`) dealt between `robots` robots: robot k the k-th
/// slab, the records of the band around each boundary dealt at random between its two robots.
/// The bands' half-width (in quantiles of the records) is searched so that the mean over the
/// boundaries of the common area, the larger of the two robots' shares of records in their
/// band, is nearest `common`.
struct RecordSplit
{
  std::vector<int> robot_of;        ///< per record
  std::vector<double> common_area;  ///< measured, per boundary
};
RecordSplit splitRecords(const std::vector<double>& coordinates, int robots, double common,
                         Rng& rng);

SimulatedDataset convertRealData(const RealDataOptions& options);

}  // namespace sim
}  // namespace wifi_map_merge
