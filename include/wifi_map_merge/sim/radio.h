// The simulated WiFi radio: access points with log-distance path loss, a loss per wall crossed,
// spatially correlated shadowing, per-reading noise, a detection threshold, missed detections
// and a per-robot card offset. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"
#include "wifi_map_merge/sim/world.h"

namespace wifi_map_merge
{
namespace sim
{
class Rng;

struct RadioOptions
{
  int access_points = 75;
  double p0_min_dbm = -45.0;  ///< received power at 1 m, drawn per access point
  double p0_max_dbm = -35.0;
  double exponent_min = 2.0;  ///< path-loss exponent, drawn per access point
  double exponent_max = 3.0;
  double wall_loss_min_db = 3.0;  ///< drawn per wall
  double wall_loss_max_db = 5.0;
  double shadow_sigma_db = 4.0;
  double shadow_length_m = 2.5;  ///< correlation length of the shadowing field
  int shadow_features = 32;      ///< random Fourier features per access point
  double noise_sigma_db = 2.0;
  double detection_threshold_dbm = -90.0;
  double missed_probability = 0.05;
};

/// How one robot's WiFi card reads: a constant offset added to every reading.
struct Card
{
  std::string name;
  double offset_db = 0.0;
};

struct AccessPoint
{
  std::string bssid;  ///< looks like a real MAC: a vendor prefix and three random bytes
  std::string ssid;
  std::uint32_t frequency_mhz = 2412;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double p0_dbm = -40.0;
  double exponent = 2.5;
  /// Shadowing field: sum of cos(k . p + phase), one row (kx, ky, phase) per feature.
  std::vector<Eigen::Vector3d> shadow_features;
};

/// One access point heard in a scan.
struct ApReading
{
  std::size_t access_point = 0;  ///< index into RadioModel::accessPoints()
  double rssi = kUnheardRssi;    ///< dBm, whole numbers as real cards report them
};

class RadioModel
{
 public:
  /// Places params.access_points access points in the world's rooms and open areas.
  RadioModel(const World& world, const RadioOptions& params, std::uint64_t seed);

  const std::vector<AccessPoint>& accessPoints() const { return access_points_; }
  const RadioOptions& params() const { return params_; }
  const World& world() const { return world_; }

  /// Received power without noise, card offset, threshold or misses.
  double meanRssi(std::size_t access_point, const Eigen::Vector2d& position) const;
  double shadowing(std::size_t access_point, const Eigen::Vector2d& position) const;
  double wallLoss(std::size_t access_point, const Eigen::Vector2d& position) const;

  /// One scan: every access point heard at `position` by `card`.
  std::vector<ApReading> scanAccessPoints(const Eigen::Vector2d& position, const Card& card,
                                          Rng& rng) const;
  std::vector<WifiReading> scan(const Eigen::Vector2d& position, const Card& card, Rng& rng) const;
  std::vector<WifiReading> toReadings(const std::vector<ApReading>& readings) const;

 private:
  World world_;
  RadioOptions params_;
  std::vector<AccessPoint> access_points_;
  std::vector<double> wall_loss_db_;  ///< per wall of world_
};

}  // namespace sim
}  // namespace wifi_map_merge
