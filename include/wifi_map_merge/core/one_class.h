// The paper's five one-class classifiers (Sec. IV-A) behind one interface, their
// brute-force parameter search by cross-validation, and the parameter file.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "wifi_map_merge/core/features.h"
#include "wifi_map_merge/core/progress.h"
#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
using ParameterSet = std::map<std::string, double>;

class OneClassClassifier
{
 public:
  virtual ~OneClassClassifier() = default;
  virtual std::string name() const = 0;
  /// Learns the one class from its examples (rows).
  virtual void train(const FeatureMatrix& positives) = 0;
  /// One value per row: > 0 means "belongs to the trained class".
  virtual std::vector<double> decision(const FeatureMatrix& queries) const = 0;
  virtual ParameterSet parameters() const = 0;
  /// Throws std::invalid_argument naming an unknown or out-of-range parameter.
  virtual void setParameters(const ParameterSet& parameters) = 0;
  /// Candidates sampled uniformly within each parameter's range, for the brute-force search;
  /// ranges that depend on the data's scale are taken from `positives`.
  virtual std::vector<ParameterSet> parameterGrid(const FeatureMatrix& positives) const = 0;
};

/// "svm" (default), "pca", "kmeans", "nnratio", "gaussian".
std::unique_ptr<OneClassClassifier> makeOneClassClassifier(const std::string& name);
const std::vector<std::string>& oneClassClassifierNames();

/// A cross-validation split: train on positives, classify held-out positives and negatives.
struct OneClassSplit
{
  FeatureMatrix train_positives;
  FeatureMatrix test_positives;
  FeatureMatrix test_negatives;
};

/// The paper's protocol (Sec. IV-A): the map divided in two along its longest axis, one half
/// positive and the other negative; half the positives train, the other half and as many
/// negatives are classified. Scans sharing a position (a "location") stay together.
OneClassSplit spatialSplit(const std::vector<GridScan>& scans, const FeatureOptions& features,
                           unsigned seed);

/// Fraction of test rows classified right (positives as in, negatives as out).
double oneClassAccuracy(const OneClassClassifier& classifier, const OneClassSplit& split);

/// The paper's brute force: every candidate of the grid, keep the most accurate.
/// Leaves the classifier trained with the best parameters; returns their accuracy.
/// `progress` (may be null) hears the stage "tune <classifier>", one item a candidate.
double tuneOneClass(OneClassClassifier& classifier, const OneClassSplit& split,
                    const ProgressSink* progress = nullptr);

/// The parameter file: one section per classifier (OpenCV FileStorage YAML).
void saveOneClassParameters(const std::map<std::string, ParameterSet>& parameters,
                            const std::string& path);
/// Throws std::runtime_error naming the file and the problem.
std::map<std::string, ParameterSet> loadOneClassParameters(const std::string& path);

}  // namespace wifi_map_merge
