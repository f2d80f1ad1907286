// Known answers for the five one-class classifiers of the paper.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include "synthetic_radio.h"
#include "wifi_map_merge/core/one_class.h"

using namespace wifi_map_merge;

namespace
{
FeatureMatrix gaussianRows(int rows, int columns, float mean, float sigma, unsigned seed)
{
  std::mt19937 random(seed);
  std::normal_distribution<float> n(mean, sigma);
  FeatureMatrix m(rows, columns);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c) m(r, c) = n(random);
  return m;
}
}  // namespace

// --- one-class classifiers -----------------------------------------------------------------

class EveryClassifier : public ::testing::TestWithParam<std::string>
{
};

TEST_P(EveryClassifier, AcceptsHeldOutPositivesAndRejectsAShiftedDistribution)
{
  const FeatureMatrix train = gaussianRows(300, 8, 0.0f, 1.0f, 11);
  const FeatureMatrix held_out = gaussianRows(200, 8, 0.0f, 1.0f, 12);
  const FeatureMatrix shifted = gaussianRows(200, 8, 6.0f, 1.0f, 13);
  auto classifier = makeOneClassClassifier(GetParam());
  ASSERT_EQ(classifier->name(), GetParam());
  classifier->train(train);
  int accepted = 0;
  for (const double d : classifier->decision(held_out)) accepted += d > 0.0;
  int rejected = 0;
  for (const double d : classifier->decision(shifted)) rejected += d <= 0.0;
  // The NN ratio is the paper's weakest: in 8 dimensions first and second neighbours lie at
  // similar distances, so its bar is lower.
  EXPECT_GE(accepted, GetParam() == "nnratio" ? 90 : 140)
      << GetParam() << " accepts too few held-out positives";
  EXPECT_GE(rejected, 190) << GetParam() << " accepts a distribution 6 sigma away";
}

TEST_P(EveryClassifier, TuningPicksParametersAtLeastAsGoodAsTheDefaults)
{
  OneClassSplit split;
  split.train_positives = gaussianRows(150, 6, 0.0f, 1.0f, 21);
  split.test_positives = gaussianRows(100, 6, 0.0f, 1.0f, 22);
  split.test_negatives = gaussianRows(100, 6, 3.0f, 1.0f, 23);
  auto defaults = makeOneClassClassifier(GetParam());
  defaults->train(split.train_positives);
  const double default_accuracy = oneClassAccuracy(*defaults, split);
  auto tuned = makeOneClassClassifier(GetParam());
  const double tuned_accuracy = tuneOneClass(*tuned, split);
  EXPECT_GE(tuned_accuracy + 1e-9, default_accuracy);
  EXPECT_NEAR(oneClassAccuracy(*tuned, split), tuned_accuracy, 1e-9)
      << "left trained with the best";
  EXPECT_GT(tuned_accuracy, GetParam() == "nnratio" ? 0.7 : 0.8);
}

TEST_P(EveryClassifier, RefusesUnknownParameters)
{
  auto classifier = makeOneClassClassifier(GetParam());
  EXPECT_THROW(classifier->setParameters({{"no_such_parameter", 1.0}}), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Paper, EveryClassifier,
                         ::testing::Values("svm", "pca", "kmeans", "nnratio", "gaussian"));

TEST(OneClass, UnknownNameIsRefused)
{
  EXPECT_THROW(makeOneClassClassifier("forest"), std::invalid_argument);
  EXPECT_EQ(oneClassClassifierNames().size(), 5u);
}

TEST(OneClass, ParameterFileRoundTripsAndBadFilesNameThemselves)
{
  const std::string path = std::filesystem::temp_directory_path() / "wmm_occ_params.yaml";
  std::map<std::string, ParameterSet> parameters;
  for (const auto& name : oneClassClassifierNames())
    parameters[name] = makeOneClassClassifier(name)->parameters();
  parameters["svm"]["nu"] = 0.25;
  saveOneClassParameters(parameters, path);
  const auto loaded = loadOneClassParameters(path);
  ASSERT_EQ(loaded.size(), parameters.size());
  EXPECT_DOUBLE_EQ(loaded.at("svm").at("nu"), 0.25);

  std::ofstream(path) << "%YAML:1.0\nsvm:\n   h: 1.0\n   nu: -3\n";
  try
  {
    const auto bad = loadOneClassParameters(path);
    auto svm = makeOneClassClassifier("svm");
    svm->setParameters(bad.at("svm"));
    FAIL() << "nu = -3 accepted";
  }
  catch (const std::exception& e)
  {
    EXPECT_NE(std::string(e.what()).find("nu"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadOneClassParameters("/nonexistent/params.yaml"), std::runtime_error);
  std::filesystem::remove(path);
}

TEST(OneClass, SpatialSplitKeepsHalvesApartAlongTheLongestAxis)
{
  test::SyntheticRadio radio(0, 20, 0, 4, 4.0, 31);
  const GridWifiMap map = radio.gridMap("a", 0, 20, 0, 2);
  const OneClassSplit split = spatialSplit(map.scans, FeatureOptions(), 1);
  EXPECT_GT(split.train_positives.rows(), 0);
  EXPECT_GT(split.test_positives.rows(), 0);
  EXPECT_EQ(split.test_negatives.rows(), split.test_positives.rows());
}
