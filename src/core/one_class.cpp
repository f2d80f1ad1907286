// The paper's protocol around the one-class classifiers (Sec. IV-A): the spatial split of a map,
// the brute-force parameter search and the parameter file. The classifiers: one_class_models.cpp.
#include "wifi_map_merge/core/one_class.h"

#include <Eigen/Core>
#include <algorithm>
#include <map>
#include <opencv2/core.hpp>
#include <random>
#include <stdexcept>

namespace wifi_map_merge
{

OneClassSplit spatialSplit(const std::vector<GridScan>& scans, const FeatureOptions& features,
                           unsigned seed)
{
  if (scans.size() < 8) throw std::invalid_argument("spatialSplit: needs at least 8 scans");
  // Locations: scans at the same position.
  std::map<std::pair<double, double>, std::vector<std::size_t>> locations;
  for (std::size_t i = 0; i < scans.size(); ++i)
    locations[{scans[i].position.x(), scans[i].position.y()}].push_back(i);
  Eigen::Vector2d low = scans[0].position, high = scans[0].position;
  for (const GridScan& scan : scans)
  {
    low = low.cwiseMin(scan.position);
    high = high.cwiseMax(scan.position);
  }
  const int axis = (high - low).x() >= (high - low).y() ? 0 : 1;
  std::vector<std::vector<std::size_t>> groups;
  for (auto& [position, members] : locations) groups.push_back(members);
  std::sort(groups.begin(), groups.end(),
            [&](const auto& a, const auto& b)
            { return scans[a[0]].position[axis] < scans[b[0]].position[axis]; });
  const std::size_t half = groups.size() / 2;
  std::vector<std::vector<std::size_t>> positives(groups.begin(),
                                                  groups.begin() + static_cast<long>(half));
  std::vector<std::vector<std::size_t>> negatives(groups.begin() + static_cast<long>(half),
                                                  groups.end());
  std::mt19937 rng(seed);
  std::shuffle(positives.begin(), positives.end(), rng);
  std::shuffle(negatives.begin(), negatives.end(), rng);

  const AccessPointIndex index = indexAccessPoints(scans);
  auto rowsOf =
      [&](const std::vector<std::vector<std::size_t>>& chosen, std::size_t begin, std::size_t end)
  {
    std::vector<GridScan> picked;
    for (std::size_t g = begin; g < end && g < chosen.size(); ++g)
      for (const std::size_t i : chosen[g]) picked.push_back(scans[i]);
    return featureMatrix(picked, index, features);
  };
  OneClassSplit split;
  const std::size_t train = positives.size() / 2;
  split.train_positives = rowsOf(positives, 0, train);
  split.test_positives = rowsOf(positives, train, positives.size());
  split.test_negatives = rowsOf(negatives, 0, positives.size() - train);
  return split;
}

double oneClassAccuracy(const OneClassClassifier& classifier, const OneClassSplit& split)
{
  std::size_t right = 0;
  for (const double v : classifier.decision(split.test_positives)) right += v > 0.0;
  for (const double v : classifier.decision(split.test_negatives)) right += v <= 0.0;
  const double total =
      static_cast<double>(split.test_positives.rows() + split.test_negatives.rows());
  return total > 0 ? right / total : 0.0;
}

double tuneOneClass(OneClassClassifier& classifier, const OneClassSplit& split,
                    const ProgressSink* progress)
{
  double best_accuracy = -1.0;
  ParameterSet best;
  const std::vector<ParameterSet> candidates = classifier.parameterGrid(split.train_positives);
  ProgressStage stage(progress, "tune " + classifier.name(), candidates.size() + 1);
  for (const ParameterSet& candidate : candidates)
  {
    classifier.setParameters(candidate);
    classifier.train(split.train_positives);
    const double accuracy = oneClassAccuracy(classifier, split);
    stage.advance();
    if (accuracy > best_accuracy)
    {
      best_accuracy = accuracy;
      best = candidate;
    }
  }
  classifier.setParameters(best);
  classifier.train(split.train_positives);
  stage.finish();
  return best_accuracy;
}

void saveOneClassParameters(const std::map<std::string, ParameterSet>& parameters,
                            const std::string& path)
{
  cv::FileStorage file(path, cv::FileStorage::WRITE);
  if (!file.isOpened()) throw std::runtime_error(path + ": cannot write the parameter file");
  for (const auto& [classifier, set] : parameters)
  {
    file << classifier << "{";
    for (const auto& [key, value] : set) file << key << value;
    file << "}";
  }
}

std::map<std::string, ParameterSet> loadOneClassParameters(const std::string& path)
{
  cv::FileStorage file;
  try
  {
    file.open(path, cv::FileStorage::READ);
  }
  catch (const cv::Exception& error)
  {
    throw std::runtime_error(path + ": not a valid parameter file (" + error.msg + ")");
  }
  if (!file.isOpened()) throw std::runtime_error(path + ": cannot open the parameter file");
  std::map<std::string, ParameterSet> parameters;
  const cv::FileNode root = file.root();
  for (const cv::FileNode& section : root)
  {
    const std::string classifier = section.name();
    makeOneClassClassifier(classifier);  // throws for an unknown section
    if (!section.isMap())
      throw std::runtime_error(path + ": section '" + classifier + "' is not a map");
    for (const cv::FileNode& entry : section)
    {
      if (!entry.isReal() && !entry.isInt())
        throw std::runtime_error(path + ": " + classifier + "." + entry.name() +
                                 " is not a number");
      parameters[classifier][entry.name()] = static_cast<double>(entry);
    }
    makeOneClassClassifier(classifier)->setParameters(parameters[classifier]);  // validates
  }
  return parameters;
}

}  // namespace wifi_map_merge
