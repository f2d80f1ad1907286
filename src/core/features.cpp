#include "wifi_map_merge/core/features.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace wifi_map_merge
{
Representation parseRepresentation(const std::string& name)
{
  if (name == "dbm") return Representation::kDbm;
  if (name == "powed") return Representation::kPowed;
  throw std::invalid_argument("unknown representation '" + name + "' (use dbm or powed)");
}

float featureValue(double rssi, const FeatureOptions& options)
{
  const double corrected = std::clamp(rssi + options.rssi_offset_db, kUnheardRssi, kMaxRssi);
  if (options.representation == Representation::kDbm) return static_cast<float>(corrected);
  return static_cast<float>(
      std::pow((corrected - kUnheardRssi) / -kUnheardRssi, options.powed_beta));
}

float unheardFeatureValue(const FeatureOptions& options)
{
  return options.representation == Representation::kDbm ? static_cast<float>(kUnheardRssi) : 0.0f;
}

int AccessPointIndex::find(const std::string& bssid) const
{
  const auto it = columns_.find(bssid);
  return it == columns_.end() ? -1 : it->second;
}

int AccessPointIndex::insert(const std::string& bssid)
{
  const auto [it, added] = columns_.emplace(bssid, static_cast<int>(names_.size()));
  if (added) names_.push_back(bssid);
  return it->second;
}

AccessPointIndex indexAccessPoints(const std::vector<GridScan>& scans)
{
  AccessPointIndex index;
  for (const GridScan& scan : scans)
    for (const WifiReading& reading : scan.readings) index.insert(reading.bssid);
  return index;
}

FeatureVector featureRow(const std::vector<WifiReading>& readings, const AccessPointIndex& index,
                         const FeatureOptions& options, float* outside_energy)
{
  const float unheard = unheardFeatureValue(options);
  FeatureVector row = FeatureVector::Constant(static_cast<Eigen::Index>(index.size()), unheard);
  float outside = 0.0f;
  for (const WifiReading& reading : readings)
  {
    const float value = featureValue(reading.rssi, options);
    const int column = index.find(reading.bssid);
    if (column >= 0)
      row[column] = value;
    else
      outside += (value - unheard) * (value - unheard);
  }
  if (outside_energy) *outside_energy = outside;
  return row;
}

FeatureMatrix featureMatrix(const std::vector<GridScan>& scans, const AccessPointIndex& index,
                            const FeatureOptions& options)
{
  FeatureMatrix matrix(static_cast<Eigen::Index>(scans.size()),
                       static_cast<Eigen::Index>(index.size()));
  for (std::size_t i = 0; i < scans.size(); ++i)
    matrix.row(static_cast<Eigen::Index>(i)) = featureRow(scans[i].readings, index, options);
  return matrix;
}

}  // namespace wifi_map_merge
