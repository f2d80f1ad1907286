#include "wifi_map_merge/sim/radio.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "wifi_map_merge/sim/rng.h"

namespace wifi_map_merge
{
namespace sim
{
namespace
{
// Vendor prefixes of common enterprise access points, so BSSIDs look like the real thing.
const char* const kOuis[] = {"00:1a:1e", "00:24:6c", "f4:cf:e2", "00:0b:86", "18:64:72",
                             "ac:a3:1e", "70:3a:0e", "94:b4:0f", "d8:c7:c8", "6c:f3:7f"};
const char* const kSsids[] = {"eduroam", "campus-guest", "lab-net", "printers", "staff"};
const std::uint32_t kFrequencies[] = {2412, 2437, 2462, 5180, 5200, 5220, 5240, 5745, 5765, 5785};

std::string randomBssid(Rng& rng)
{
  char text[32];
  std::snprintf(text, sizeof text, "%s:%02x:%02x:%02x", kOuis[rng.index(std::size(kOuis))],
                static_cast<unsigned>(rng.index(256)), static_cast<unsigned>(rng.index(256)),
                static_cast<unsigned>(rng.index(256)));
  return text;
}

}  // namespace

RadioModel::RadioModel(const World& world, const RadioOptions& params, std::uint64_t seed)
    : world_(world), params_(params)
{
  if (params.access_points < 1) throw std::invalid_argument("radio: access_points must be >= 1");
  if (params.missed_probability < 0.0 || params.missed_probability >= 1.0)
    throw std::invalid_argument("radio: missed_probability must be in [0, 1)");
  Rng rng(seed);
  Rng wall_rng = rng.fork(1);
  for (std::size_t i = 0; i < world_.walls.size(); ++i)
    wall_loss_db_.push_back(wall_rng.uniform(params.wall_loss_min_db, params.wall_loss_max_db));
  Rng ap_rng = rng.fork(2);
  std::set<std::string> used;
  // Wave vectors drawn from N(0, I / l^2) give a field with a Gaussian correlation of length l.
  const double wave_sigma = 1.0 / params.shadow_length_m;
  for (int i = 0; i < params.access_points; ++i)
  {
    AccessPoint ap;
    do ap.bssid = randomBssid(ap_rng);
    while (!used.insert(ap.bssid).second);
    ap.ssid = kSsids[ap_rng.index(std::size(kSsids))];
    ap.frequency_mhz = kFrequencies[ap_rng.index(std::size(kFrequencies))];
    ap.position = world_.randomFreePoint(ap_rng, 0.3);
    ap.p0_dbm = ap_rng.uniform(params.p0_min_dbm, params.p0_max_dbm);
    ap.exponent = ap_rng.uniform(params.exponent_min, params.exponent_max);
    for (int k = 0; k < params.shadow_features; ++k)
      ap.shadow_features.emplace_back(ap_rng.normal(0.0, wave_sigma),
                                      ap_rng.normal(0.0, wave_sigma),
                                      ap_rng.uniform(0.0, 2.0 * M_PI));
    access_points_.push_back(std::move(ap));
  }
}

double RadioModel::shadowing(std::size_t access_point, const Eigen::Vector2d& position) const
{
  const AccessPoint& ap = access_points_.at(access_point);
  if (ap.shadow_features.empty()) return 0.0;
  double sum = 0.0;
  for (const Eigen::Vector3d& f : ap.shadow_features)
    sum += std::cos(f.x() * position.x() + f.y() * position.y() + f.z());
  return params_.shadow_sigma_db * std::sqrt(2.0 / ap.shadow_features.size()) * sum;
}

double RadioModel::wallLoss(std::size_t access_point, const Eigen::Vector2d& position) const
{
  double loss = 0.0;
  for (const int wall : world_.wallsCrossed(access_points_.at(access_point).position, position))
    loss += wall_loss_db_[wall];
  return loss;
}

double RadioModel::meanRssi(std::size_t access_point, const Eigen::Vector2d& position) const
{
  const AccessPoint& ap = access_points_.at(access_point);
  // Below 0.5 m the far-field model no longer holds; hold the power there.
  const double distance = std::max(0.5, (position - ap.position).norm());
  return ap.p0_dbm - 10.0 * ap.exponent * std::log10(distance) - wallLoss(access_point, position) +
         shadowing(access_point, position);
}

std::vector<ApReading> RadioModel::scanAccessPoints(const Eigen::Vector2d& position,
                                                    const Card& card, Rng& rng) const
{
  std::vector<ApReading> readings;
  for (std::size_t i = 0; i < access_points_.size(); ++i)
  {
    // Draw both numbers for every access point, so one AP's outcome does not shift the others'.
    const double noise = rng.normal(0.0, params_.noise_sigma_db);
    const bool missed = rng.bernoulli(params_.missed_probability);
    const double rssi = std::round(meanRssi(i, position) + card.offset_db + noise);
    if (missed || rssi < params_.detection_threshold_dbm) continue;
    readings.push_back({i, std::clamp(rssi, kMinRssi, kMaxRssi)});
  }
  return readings;
}

std::vector<WifiReading> RadioModel::toReadings(const std::vector<ApReading>& readings) const
{
  std::vector<WifiReading> out;
  out.reserve(readings.size());
  for (const ApReading& r : readings)
    out.push_back({access_points_.at(r.access_point).bssid, r.rssi});
  return out;
}

std::vector<WifiReading> RadioModel::scan(const Eigen::Vector2d& position, const Card& card,
                                          Rng& rng) const
{
  return toReadings(scanAccessPoints(position, card, rng));
}

}  // namespace sim
}  // namespace wifi_map_merge
