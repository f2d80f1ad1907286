// Correspondence between an observation and a grid map's clusters (Sec. IV-B): a random
// forest's vote distribution becomes a Gaussian mixture over the cluster centroids (Alg. 1).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <vector>

#include "wifi_map_merge/core/features.h"
#include "wifi_map_merge/core/progress.h"

namespace wifi_map_merge
{
class SignalIndex;

struct ForestOptions
{
  int trees = 250;  ///< the paper's 250
  int max_depth = 30;
  int min_sample_count = 1;
  int active_variables = 0;  ///< features tried per split; 0: sqrt of the non-constant ones
  int seed = 0;
  /// Training ranks are stored dense while that takes at most this many bytes (a core's cache
  /// holds them); above it, by blocks of rows where that halves the memory: a node then reads
  /// a feature only in the blocks where its access point was heard (forest_ranks.h).
  std::size_t dense_rank_bytes = std::size_t{1} << 20;
  /// With dense ranks, from this many rows each tree's bootstrap sample is sorted and each
  /// node's samples kept so: a node then reads its columns front to back, where in random order
  /// a building-sized map's columns (100 KB) made nearly every read a cache miss; below it,
  /// sorting costs more than it saves. Blocked ranks always sort. The trees are the same either
  /// way: no step of growing one depends on the order of a node's samples.
  int sorted_samples_from_rows = 1 << 15;
};

/// One mixture component: the cluster's centroid with weight phi.
struct GmmComponent
{
  int cluster = 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double weight = 0.0;
};

/// Isotropic mixture sum_j phi_j N(mean_j, sigma^2 I). Components of zero weight are left out.
struct Gmm
{
  std::vector<GmmComponent> components;
  double sigma = 1.0;

  double pdf(const Eigen::Vector2d& point) const;
  double totalWeight() const;
  /// Scales the weights to sum to one (no-op for an empty mixture).
  void normalise();
  Eigen::Vector2d weightedMean() const;
};

/// Random forest over WiFi features with cluster labels (grown here on ranked features; see
/// wifi_forest.cpp for why not OpenCV's RTrees).
class WifiForest
{
 public:
  WifiForest();
  ~WifiForest();
  WifiForest(WifiForest&&) noexcept;
  WifiForest& operator=(WifiForest&&) noexcept;

  /// `progress` (may be null) is advanced by one for each tree grown.
  void train(const FeatureMatrix& features, const std::vector<int>& labels, int label_count,
             const ForestOptions& options, ProgressStage* progress = nullptr);
  /// The same forest from the sparse rows of an index: no dense copy of the features.
  /// `row_order` (optional, every row once): the rows in an order in which each access point
  /// is heard in few runs of rows, such as spatialOrder() of the scans' positions; the training
  /// rows are renumbered into it. The trees are the same; growing them then costs the parts of
  /// the building a node covers.
  void train(const SignalIndex& features, const std::vector<int>& labels, int label_count,
             const ForestOptions& options, ProgressStage* progress = nullptr,
             const std::vector<int>& row_order = {});
  bool trained() const;
  int labelCount() const { return label_count_; }
  /// For each query row, the fraction of trees voting for each label (rows sum to 1).
  Eigen::MatrixXf voteDistribution(const FeatureMatrix& queries) const;

 private:
  struct Model;
  std::unique_ptr<Model> model_;
  int label_count_ = 0;
};

/// Algorithm 1: a mixture with a component per cluster, weights = votes.
Gmm buildGmm(const Eigen::Ref<const Eigen::VectorXf>& votes,
             const std::vector<Eigen::Vector2d>& centroids, double sigma);

/// The paper's choice of sigma, "approximately the distance between the clusters' centres":
/// the median distance from each centroid to its nearest other centroid.
double defaultGmmSigma(const std::vector<Eigen::Vector2d>& centroids);

}  // namespace wifi_map_merge
