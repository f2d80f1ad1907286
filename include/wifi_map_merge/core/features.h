// WiFi observations as feature vectors: one column per access point of a grid map, the
// unheard value for what a scan did not hear, in a chosen representation.
#pragma once

#include <Eigen/Core>
#include <string>
#include <unordered_map>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
/// Row-major so that rows can be handed to OpenCV without a copy.
using FeatureMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using FeatureVector = Eigen::Matrix<float, 1, Eigen::Dynamic, Eigen::RowMajor>;

/// How a reading becomes a feature value.
enum class Representation
{
  kDbm,    ///< the paper: dBm, -100 for an unheard access point
  kPowed,  ///< ((rssi + 100) / 100)^beta, 0 unheard: weak, unstable readings weigh less
};

Representation parseRepresentation(const std::string& name);  ///< "dbm" | "powed"

struct FeatureOptions
{
  Representation representation = Representation::kPowed;
  double powed_beta = 2.718281828;  ///< e, as in Torres-Sospedra et al.
  double rssi_offset_db = 0.0;      ///< added to every heard reading (card calibration)
};

float featureValue(double rssi, const FeatureOptions& options);
float unheardFeatureValue(const FeatureOptions& options);

/// BSSID -> column.
class AccessPointIndex
{
 public:
  /// Column of the BSSID, or -1 when unknown.
  int find(const std::string& bssid) const;
  /// Column of the BSSID, added when new.
  int insert(const std::string& bssid);
  std::size_t size() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::unordered_map<std::string, int> columns_;
  std::vector<std::string> names_;
};

/// Every access point heard in the scans.
AccessPointIndex indexAccessPoints(const std::vector<GridScan>& scans);

/// A feature row for the index's columns; `outside_energy` (optional) receives the sum of
/// squared (feature - unheard) of readings whose access point the index does not know, so
/// distances can count access points a grid map never heard.
FeatureVector featureRow(const std::vector<WifiReading>& readings, const AccessPointIndex& index,
                         const FeatureOptions& options, float* outside_energy = nullptr);

FeatureMatrix featureMatrix(const std::vector<GridScan>& scans, const AccessPointIndex& index,
                            const FeatureOptions& options);

}  // namespace wifi_map_merge
