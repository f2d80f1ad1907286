// Clustering of a grid map's scan positions by the paper's modified binary split
// (Erinc et al., Sec. III): bisect with k-means (k = 2); keep a split only when the
// cluster's diameter exceeds max_diameter and both halves have at least min_size points.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace wifi_map_merge
{
struct ClusteringOptions
{
  double max_diameter = 1.0;  ///< d_max, metres
  std::size_t min_size = 3;   ///< s_min, scans
  unsigned seed = 0;          ///< k-means initialisation
};

struct PositionCluster
{
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  std::vector<std::size_t> members;  ///< indices into the clustered points
};

/// Throws std::invalid_argument when params are out of range (max_diameter <= 0, min_size 0).
std::vector<PositionCluster> binarySplitClustering(const std::vector<Eigen::Vector2d>& points,
                                                   const ClusteringOptions& params = {});

/// The points' indices in an order that keeps near points near: halves split at the median of
/// their wider side, recursively (a k-d tree's leaves, left to right). Deterministic.
std::vector<int> spatialOrder(const std::vector<Eigen::Vector2d>& points);

/// Diameter (largest pairwise distance) of the given members.
double clusterDiameter(const std::vector<Eigen::Vector2d>& points,
                       const std::vector<std::size_t>& members);

}  // namespace wifi_map_merge
