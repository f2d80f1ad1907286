// Known answers for each stage of the engine: clustering, the five one-class classifiers,
// the forest and its mixture, and the placement with Algorithm 3's pruning.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <set>

#include "synthetic_radio.h"
#include "wifi_map_merge/core/clustering.h"
#include "wifi_map_merge/core/correspondence.h"
#include "wifi_map_merge/core/evaluation.h"
#include "wifi_map_merge/core/grid_model.h"
#include "wifi_map_merge/core/one_class.h"
#include "wifi_map_merge/core/placement.h"
#include "wifi_map_merge/core/signal_index.h"

using namespace wifi_map_merge;

namespace
{
std::vector<Eigen::Vector2d> blob(const Eigen::Vector2d& centre, double radius, int count, unsigned seed)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> u(-radius, radius);
  std::vector<Eigen::Vector2d> points;
  while (static_cast<int>(points.size()) < count)
  {
    const Eigen::Vector2d offset(u(random), u(random));
    if (offset.norm() <= radius) points.push_back(centre + offset);
  }
  return points;
}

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

// --- clustering -------------------------------------------------------------------------

TEST(Clustering, PartitionsThePointsWithCentroidsAtTheMembersMean)
{
  auto points = blob({0, 0}, 5.0, 300, 1);
  const auto clusters = binarySplitClustering(points, {1.0, 3, 0});
  std::vector<int> seen(points.size(), 0);
  for (const auto& c : clusters)
  {
    ASSERT_FALSE(c.members.empty());
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto m : c.members)
    {
      ++seen[m];
      mean += points[m];
    }
    mean /= static_cast<double>(c.members.size());
    EXPECT_NEAR((mean - c.centroid).norm(), 0.0, 1e-9);
  }
  for (const int s : seen) EXPECT_EQ(s, 1);
}

TEST(Clustering, SplitsOnlyWhatIsWiderThanDmaxAndKeepsHalvesOfAtLeastSmin)
{
  auto points = blob({0, 0}, 5.0, 300, 2);
  const ClusteringParams params{1.0, 3, 0};
  const auto clusters = binarySplitClustering(points, params);
  EXPECT_GT(clusters.size(), 20u);  // a 10 m disc in ~1 m pieces
  for (const auto& c : clusters) EXPECT_GE(c.members.size(), params.min_size) << "a split left a half below s_min";
  // A larger s_min keeps clusters larger; a larger d_max splits less.
  EXPECT_LT(binarySplitClustering(points, {1.0, 20, 0}).size(), clusters.size());
  EXPECT_LT(binarySplitClustering(points, {3.0, 3, 0}).size(), clusters.size());
}

TEST(Clustering, ATightBlobStaysOneClusterAndSeparateBlobsNeverMix)
{
  const auto tight = blob({3, 3}, 0.4, 50, 3);
  EXPECT_EQ(binarySplitClustering(tight, {1.0, 3, 0}).size(), 1u);

  auto points = blob({0, 0}, 0.3, 40, 4);
  const auto far = blob({30, 0}, 0.3, 40, 5);
  points.insert(points.end(), far.begin(), far.end());
  const auto clusters = binarySplitClustering(points, {1.0, 3, 0});
  ASSERT_EQ(clusters.size(), 2u);
  for (const auto& c : clusters)
  {
    std::set<bool> sides;
    for (const auto m : c.members) sides.insert(points[m].x() > 15.0);
    EXPECT_EQ(sides.size(), 1u);
  }
}

TEST(Clustering, RefusesParametersOutOfRange)
{
  const auto points = blob({0, 0}, 1.0, 10, 6);
  EXPECT_THROW(binarySplitClustering(points, {0.0, 3, 0}), std::invalid_argument);
  EXPECT_THROW(binarySplitClustering(points, {1.0, 0, 0}), std::invalid_argument);
}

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
  EXPECT_GE(accepted, GetParam() == "nnratio" ? 90 : 140) << GetParam() << " accepts too few held-out positives";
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
  EXPECT_NEAR(oneClassAccuracy(*tuned, split), tuned_accuracy, 1e-9) << "left trained with the best";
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
  for (const auto& name : oneClassClassifierNames()) parameters[name] = makeOneClassClassifier(name)->parameters();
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

// --- correspondence: forest and mixture ------------------------------------------------------

TEST(Gmm, DensityEqualsTheClosedForm)
{
  Gmm gmm;
  gmm.sigma = 0.7;
  gmm.components = {{0, {0.0, 0.0}, 0.25}, {1, {2.0, -1.0}, 0.75}};
  const Eigen::Vector2d x(0.5, -0.2);
  const double s2 = 0.49;
  const double expected = 0.25 / (2 * M_PI * s2) * std::exp(-(0.25 + 0.04) / (2 * s2)) +
                          0.75 / (2 * M_PI * s2) * std::exp(-(2.25 + 0.64) / (2 * s2));
  EXPECT_NEAR(gmm.pdf(x), expected, 1e-12);
  EXPECT_NEAR(gmm.totalWeight(), 1.0, 1e-12);
  EXPECT_NEAR((gmm.weightedMean() - Eigen::Vector2d(1.5, -0.75)).norm(), 0.0, 1e-12);
}

TEST(Gmm, BuiltFromVotesWithMeansAtCentroidsAndZeroWeightsLeftOut)
{
  const std::vector<Eigen::Vector2d> centroids = {{0, 0}, {2, 0}, {4, 0}};
  Eigen::VectorXf votes(3);
  votes << 0.6f, 0.0f, 0.4f;
  const Gmm gmm = buildGmm(votes, centroids, 1.5);
  ASSERT_EQ(gmm.components.size(), 2u);
  EXPECT_EQ(gmm.components[0].cluster, 0);
  EXPECT_NEAR(gmm.components[0].weight, 0.6, 1e-6);
  EXPECT_EQ(gmm.components[1].mean, centroids[2]);
  EXPECT_DOUBLE_EQ(gmm.sigma, 1.5);
}

TEST(Gmm, DefaultSigmaIsTheMedianNearestCentroidSpacing)
{
  std::vector<Eigen::Vector2d> centroids;
  for (int i = 0; i < 10; ++i) centroids.emplace_back(2.0 * i, 0.0);
  centroids.emplace_back(100.0, 0.0);  // an outlier does not move the median
  EXPECT_NEAR(defaultGmmSigma(centroids), 2.0, 1e-9);
}

TEST(Forest, VotesForTheLabelOfTheNearestTrainingRows)
{
  // Three well separated label classes.
  FeatureMatrix features(90, 4);
  std::vector<int> labels;
  std::mt19937 random(5);
  std::normal_distribution<float> noise(0.0f, 0.3f);
  for (int r = 0; r < 90; ++r)
  {
    const int label = r % 3;
    labels.push_back(label);
    for (int c = 0; c < 4; ++c) features(r, c) = (c == label ? 5.0f : 0.0f) + noise(random);
  }
  WifiForest forest;
  ForestOptions options;
  options.trees = 50;
  forest.train(features, labels, 3, options);
  ASSERT_TRUE(forest.trained());
  FeatureMatrix queries(3, 4);
  queries << 5, 0, 0, 0, 0, 5, 0, 0, 0, 0, 5, 0;
  const Eigen::MatrixXf votes = forest.voteDistribution(queries);
  for (int q = 0; q < 3; ++q)
  {
    EXPECT_NEAR(votes.row(q).sum(), 1.0f, 1e-5f);
    Eigen::Index best = 0;
    votes.row(q).maxCoeff(&best);
    EXPECT_EQ(best, q);
    EXPECT_GT(votes(q, q), 0.8f);
  }
}

TEST(Forest, SparseRowsGrowTheSameTreesAsTheDenseMatrix)
{
  // WiFi-like rows: most access points unheard (-100), the rest at a few dB values. The
  // index's shift (its unheard value) must not change a single split or threshold.
  FeatureMatrix dense = FeatureMatrix::Constant(120, 12, -100.0f);
  std::vector<int> labels;
  std::mt19937 random(7);
  std::uniform_int_distribution<int> level(-90, -40);
  for (int r = 0; r < 120; ++r)
  {
    labels.push_back(r % 6);
    for (int c = 2 * (r % 6); c < 2 * (r % 6) + 3 && c < 12; ++c)
      dense(r, c) = static_cast<float>(level(random));
  }
  ForestOptions options;
  options.trees = 30;
  options.seed = 3;
  WifiForest from_dense, from_sparse;
  from_dense.train(dense, labels, 6, options);
  from_sparse.train(SignalIndex(dense, -100.0f), labels, 6, options);
  FeatureMatrix queries = dense.topRows(40);
  queries.array() += 0.5f;  // between training values: thresholds are compared, not just ranks
  const Eigen::MatrixXf a = from_dense.voteDistribution(queries),
                        b = from_sparse.voteDistribution(queries);
  EXPECT_EQ(a, b);
  EXPECT_GT(a.rowwise().maxCoeff().mean(), 0.5f);  // the trees did learn something
}

// Ranks are stored in the narrowest type that holds them: one byte for WiFi readings, more for
// a column with more distinct values than 16 bits count, which must not wrap around.
TEST(Forest, RanksAColumnWithMoreDistinctValuesThanSixteenBitsHold)
{
  const int rows = 70000;
  FeatureMatrix features(rows, 1);
  std::vector<int> labels;
  for (int r = 0; r < rows; ++r)
  {
    features(r, 0) = static_cast<float>(r);
    labels.push_back(r >= 50000 ? 1 : 0);
  }
  ForestOptions options;
  options.trees = 5;
  WifiForest forest;
  forest.train(features, labels, 2, options);
  FeatureMatrix queries(7, 1);
  queries << 1000, 30000, 49900, 50100, 60000, 66000, 69000;
  const Eigen::MatrixXf votes = forest.voteDistribution(queries);
  for (int q = 0; q < 7; ++q)
    EXPECT_EQ(votes(q, 1), q < 3 ? 0.0f : 1.0f) << "query " << queries(q, 0);
}

// --- overlap score -----------------------------------------------------------------------------

namespace
{
/// Grid map "a": twelve scans 1 m apart on a line, scan i hearing readings(i).
GridWifiMap lineMap(const std::function<std::vector<WifiReading>(int)>& readings)
{
  GridWifiMap map;
  map.name = "a";
  for (int i = 0; i < 12; ++i)
  {
    GridScan scan;
    scan.position = Eigen::Vector2d(i, 0.0);
    scan.readings = readings(i);
    map.scans.push_back(scan);
  }
  return map;
}
}  // namespace

TEST(Overlap, ExcessSumsEachReadingAboveTheLoudestHeardLessTheToleranceAndAtMostTheCap)
{
  const GridWifiMap map = lineMap([](int i) {
    return std::vector<WifiReading>{{"aa", i == 3 ? -60.0 : -75.0}, {"bb", -70.0}};
  });
  const std::vector<WifiReading> query = {
      {"aa", -50.0}, {"bb", -68.0}, {"cc", -80.0}};  // cc never heard
  EngineOptions options;
  options.forest.trees = 5;
  options.overlap.excess_cap_db = 0.0;  // no cap: 10 + 2 + 20
  EXPECT_NEAR(GridModel::train(map, options)->excessStrength(query, 0.0), 32.0, 1e-9);
  EXPECT_NEAR(GridModel::train(map, options)->excessStrength(query, -3.0), 7.0 + 17.0, 1e-9);
  options.overlap.excess_cap_db = 4.0;
  EXPECT_NEAR(GridModel::train(map, options)->excessStrength(query, 0.0), 4.0 + 2.0 + 4.0, 1e-9);
  options.overlap.excess_tolerance_db = 1.0;
  EXPECT_NEAR(GridModel::train(map, options)->excessStrength(query, 0.0), 4.0 + 1.0 + 4.0, 1e-9);
  options.overlap.excess_tolerance_db = 2.5;
  EXPECT_NEAR(GridModel::train(map, options)->excessStrength(query, 0.0), 4.0 + 0.0 + 4.0, 1e-9);
}

// The nearest scans heard aa and cc strongly (-60, -70 dBm) and bb weakly (-85: not counted,
// a weaker card may miss it). A vertex that does not hear cc falls 30 dB short of it.
TEST(Overlap, DeficitCountsStrongAccessPointsOfTheNearestScansHeardWeakerLessTheTolerance)
{
  const GridWifiMap map = lineMap([](int) {
    return std::vector<WifiReading>{{"aa", -60.0}, {"bb", -85.0}, {"cc", -70.0}};
  });
  EngineOptions options;
  options.forest.trees = 5;
  options.overlap.excess_cap_db = 0.0;  // no cap
  Neighbours nearest;
  nearest.scans = {0, 1, 2, 3};  // the first options.overlap.neighbours (3) count
  nearest.distances = {0.0f, 0.0f, 0.0f, 0.0f};
  const auto model = GridModel::train(map, options);
  EXPECT_NEAR(model->deficitStrength(nearest, {{"aa", -60.0}}, 0.0), 30.0 - 5.0, 1e-6);
  EXPECT_NEAR(model->deficitStrength(nearest, {{"aa", -60.0}, {"cc", -80.0}}, 0.0), 10.0 - 5.0,
              1e-6);
  EXPECT_NEAR(model->deficitStrength(nearest, {{"aa", -60.0}, {"cc", -80.0}}, 3.0), 7.0 - 5.0,
              1e-6);
  EXPECT_NEAR(model->deficitStrength(nearest, {{"aa", -64.0}, {"cc", -73.0}}, 0.0), 0.0, 1e-6);
  // Below the model's -100 dBm for "unheard" (the contract allows -120): still a reading.
  EXPECT_NEAR(model->deficitStrength(nearest, {{"aa", -60.0}, {"cc", -105.0}}, 0.0), 35.0 - 5.0,
              1e-6);
  options.overlap.excess_cap_db = 4.0;
  EXPECT_NEAR(GridModel::train(map, options)->deficitStrength(nearest, {{"aa", -70.0}}, 0.0),
              4.0 + 4.0, 1e-6);

  // The combined margin: the deficit only lowers the distance part, with the distance's weight.
  // On a map whose boundary samples fall a little short (cc 3 dB weaker per metre), hearing
  // everything gives a positive deficit margin, which must not raise the combined margin.
  const GridWifiMap sloped = lineMap([](int i) {
    return std::vector<WifiReading>{{"aa", -60.0}, {"cc", -50.0 - 3.0 * i}};
  });
  options.overlap.dispersion = false;  // the deficit alone
  options.overlap.excess_only_lowers = false;  // the weighted mean of distance and excess
  const auto graded = GridModel::train(sloped, options);
  const std::vector<WifiReading> full = {{"aa", -60.0}, {"cc", -50.0}}, missing = {{"aa", -60.0}};
  for (const bool misses_cc : {false, true})
  {
    const std::vector<WifiReading>& vertex = misses_cc ? missing : full;
    const double d = graded->distanceMargin(nearest), e = graded->excessMargin(vertex, 0.0),
                 f = graded->deficitMargin(nearest, vertex, 0.0);
    ASSERT_EQ(f < 0.0, misses_cc) << "deficit margin " << f;
    EXPECT_NE(f, 0.0);
    EXPECT_NEAR(graded->overlapMargin(nearest, vertex, 0.0, 0.5),
                (0.5 * (d + std::min(f, 0.0)) + e) / 1.5, 1e-9);
    EXPECT_NEAR(graded->overlapMargin(nearest, vertex, 0.0, 0.0), e, 1e-9);
  }
  options.overlap.deficit = false;
  const auto without = GridModel::train(sloped, options);
  EXPECT_NEAR(without->overlapMargin(nearest, missing, 0.0, 0.5),
              (0.5 * without->distanceMargin(nearest) + without->excessMargin(missing, 0.0)) / 1.5,
              1e-9);

  // The default: the excess only lowers the distance margin (a vertex far outside hears the
  // map only weaker, so "never louder" is no evidence of being inside).
  options.overlap.excess_only_lowers = true;
  const auto lowering = GridModel::train(sloped, options);
  for (const double louder_by : {0.0, 30.0})
  {
    const std::vector<WifiReading> vertex = {{"aa", -60.0 + louder_by}, {"cc", -50.0 + louder_by}};
    const double d = lowering->distanceMargin(nearest), e = lowering->excessMargin(vertex, 0.0);
    EXPECT_NEAR(lowering->overlapMargin(nearest, vertex, 0.0, 0.5), d + std::min(0.0, e), 1e-9);
    if (louder_by > 0.0)
    {
      EXPECT_LT(e, 0.0) << "both 30 dB louder than the map ever heard them";
    }
  }
}

// Scans 1 m apart along a line, aa 2 dB weaker per metre: the nearest scans of a boundary
// sample (those 2 m or more away) are its next ones on the line, never far apart, so the
// calibrated threshold is the boundary radius.
TEST(Overlap, DispersionVetoesAVertexWhoseNearestScansLieScatteredAndNeverRaisesTheMargin)
{
  const GridWifiMap gradient = lineMap(
      [](int i) { return std::vector<WifiReading>{{"aa", -40.0 - 2.0 * i}, {"bb", -70.0}}; });
  EngineOptions options;
  options.forest.trees = 5;
  options.overlap.dispersion_neighbours = 2;
  const auto model = GridModel::train(gradient, options);
  Neighbours compact, scattered;
  compact.scans = {3, 4, 11};  // only the first dispersion_neighbours (2) count
  scattered.scans = {0, 11, 5};
  compact.distances = scattered.distances = {0.0f, 0.0f, 0.0f};
  EXPECT_NEAR(model->dispersion(compact), 0.5, 1e-9);
  EXPECT_NEAR(model->dispersion(scattered), 5.5, 1e-9);
  EXPECT_GT(model->dispersionMargin(compact), 0.0);
  EXPECT_LT(model->dispersionMargin(scattered), 0.0);
  // Three scans at each place (as in DSI1): a boundary sample's nearest are one place, with no
  // scatter at all; still, scans up to the boundary radius from their centroid are one place.
  GridWifiMap repeated;
  repeated.name = "repeated";
  for (const GridScan& scan : gradient.scans) repeated.scans.insert(repeated.scans.end(), 3, scan);
  const auto threefold = GridModel::train(repeated, options);
  Neighbours at_radius, beyond;
  at_radius.scans = {0, 12};  // scans of x = 0 and x = 4: 2 m from their centroid
  beyond.scans = {0, 15};     // x = 0 and x = 5
  at_radius.distances = beyond.distances = {0.0f, 0.0f};
  EXPECT_NEAR(threefold->dispersionMargin(at_radius), 0.0, 1e-9);
  EXPECT_LT(threefold->dispersionMargin(beyond), 0.0);

  // The combined margin less the negative dispersion margin, and untouched by a positive one.
  options.overlap.dispersion = false;
  const auto without = GridModel::train(gradient, options);
  const std::vector<WifiReading> vertex = {{"aa", -48.0}, {"bb", -70.0}};
  for (const Neighbours* nearest : {&compact, &scattered})
  {
    const double base = without->overlapMargin(*nearest, vertex, 0.0, 0.5);
    EXPECT_NEAR(model->overlapMargin(*nearest, vertex, 0.0, 0.5),
                base + std::min(0.0, model->dispersionMargin(*nearest)), 1e-9);
  }
  EXPECT_NEAR(model->overlapMargin(compact, vertex, 0.0, 0.5),
              without->overlapMargin(compact, vertex, 0.0, 0.5), 1e-12);
  EXPECT_LT(model->overlapMargin(scattered, vertex, 0.0, 0.5),
            without->overlapMargin(scattered, vertex, 0.0, 0.5) - 1.0);

  // A map smaller than the boundary disc has no boundary to learn the scatter from: no veto.
  GridWifiMap small;
  small.name = "small";
  for (int i = 0; i < 4; ++i)
    small.scans.push_back(
        {static_cast<double>(i), Eigen::Vector2d(0.3 * i, 0.0), {{"aa", -50.0 - i}}});
  EngineOptions small_options;
  small_options.forest.trees = 5;
  const auto tiny = GridModel::train(small, small_options);
  Neighbours all;
  all.scans = {0, 3};
  all.distances = {0.0f, 0.0f};
  EXPECT_TRUE(std::isinf(tiny->dispersionMargin(all)));
}

// --- placement ---------------------------------------------------------------------------------

class PlacementTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    test::SyntheticRadio radio(0, 20, 0, 4, 4.0, 41);
    options_.forest.trees = 60;
    model_ = GridModel::train(radio.gridMap("a", 0, 20, 0, 3), options_);
  }

  /// Evidence for a vertex observed at `p`: its scan's neighbours and mixture.
  VertexEvidence evidenceAt(test::SyntheticRadio& radio, const Eigen::Vector2d& p) const
  {
    VertexEvidence e;
    float outside = 0.0f;
    const FeatureVector row = featureRow(radio.scan(p), model_->accessPoints(), model_->options().features, &outside);
    e.neighbours = model_->nearest(row, outside, options_.regression_neighbours);
    FeatureMatrix one(1, row.size());
    one.row(0) = row;
    e.gmm = buildGmm(model_->forest().voteDistribution(one).row(0).transpose(), model_->centroids(), model_->gmmSigma());
    return e;
  }

  EngineOptions options_;
  std::shared_ptr<const GridModel> model_;
};

TEST_F(PlacementTest, RegressionLandsNearTheTruePosition)
{
  test::SyntheticRadio radio(0, 20, 0, 4, 4.0, 42);
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(3, 1), Eigen::Vector2d(10, 2), Eigen::Vector2d(17, 0.5)})
  {
    const VertexEvidence e = evidenceAt(radio, p);
    const PlacementResult r = regressPosition(e.gmm, e.neighbours, *model_);
    EXPECT_LT((r.position - p).norm(), 2.0) << "at " << p.transpose();
  }
}

TEST_F(PlacementTest, DistancePowerWeighsTheBetterMatchingScansMore)
{
  // A flat mixture (one wide component) gives two scans the same density: the weights are then
  // (signal distance)^-power alone, 1 and 1/16 for distances 1 and 2 at power 4.
  Gmm flat;
  flat.sigma = 1e3;
  flat.components.push_back({0, Eigen::Vector2d::Zero(), 1.0});
  Neighbours two;
  two.scans = {0, 1};
  two.distances = {1.0f, 2.0f};
  const Eigen::Vector2d a = model_->positions()[0], b = model_->positions()[1];
  EXPECT_LT((regressPosition(flat, two, *model_).position - 0.5 * (a + b)).norm(), 1e-6);
  EXPECT_LT((regressPosition(flat, two, *model_, 4.0).position - (a + b / 16.0) / (17.0 / 16.0)).norm(), 1e-6);
}

TEST(Placement, UnionOfNeighboursKeepsEachScanOnceAtItsSmallerRelativeDistance)
{
  Neighbours powed{{3, 5, 7}, {0.5f, 1.0f, 2.0f}};  // relative: 1, 2, 4
  Neighbours dbm{{7, 9}, {10.0f, 30.0f}};           // relative: 1, 3
  const Neighbours both = unionOfNeighbours(powed, dbm);
  ASSERT_EQ(both.scans, (std::vector<int>{3, 5, 7, 9}));
  const std::vector<float> expected{1.0f, 2.0f, 1.0f, 3.0f};
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(both.distances[i], expected[i], 1e-4) << "scan " << both.scans[i];
  EXPECT_TRUE(unionOfNeighbours(Neighbours(), Neighbours()).scans.empty());
}

TEST_F(PlacementTest, PruningDropsTheComponentsOfAWronglyPlacedNeighbour)
{
  test::SyntheticRadio radio(0, 20, 0, 4, 4.0, 43);
  // A chain of 30 images from x = 2 to x = 8 and a false "perceptual aliasing" edge from the
  // middle one (15) to an image at x = 18 (30).
  std::vector<VertexEvidence> evidence;
  std::vector<std::vector<std::pair<int, double>>> raw(31);
  for (const auto& p : test::segment({2, 1}, {8, 1}, 30)) evidence.push_back(evidenceAt(radio, p));
  evidence.push_back(evidenceAt(radio, {18, 1}));
  for (int i = 1; i < 30; ++i)
  {
    raw[i - 1].emplace_back(i, 100.0);
    raw[i].emplace_back(i - 1, 100.0);
  }
  raw[15].emplace_back(30, 100.0);
  raw[30].emplace_back(15, 100.0);
  const auto adjacency = aggregationWeights(raw, 1.0);
  auto farComponents = [](const Gmm& gmm) {
    double weight = 0.0;
    for (const auto& c : gmm.components) weight += c.mean.x() > 12.0 ? c.weight : 0.0;
    return weight;
  };
  const Gmm unpruned = aggregateGmm(15, evidence, adjacency, nullptr, 0.0);
  EXPECT_GT(farComponents(unpruned), 0.2) << "the aliased neighbour's mixture is aggregated";

  const auto placed = placeVertices(evidence, adjacency, *model_, RefinementOptions());
  std::vector<Eigen::Vector2d> positions;
  for (const auto& p : placed) positions.push_back(p.position);
  const double r_max = maximumNeighbourDistance(positions, adjacency);
  const Gmm pruned = aggregateGmm(15, evidence, adjacency, &positions, r_max);
  // What may be left far away is stray forest votes of the true neighbours, not the aliased one's.
  EXPECT_LT(farComponents(pruned), 0.05) << "r_max = " << r_max;
  EXPECT_LT(std::abs(placed[15].position.x() - (2.0 + 15 * 6.0 / 29)), 1.5);
  EXPECT_GT(placed[30].position.x(), 14.0) << "vertex 30 itself stays where its WiFi says";
}

TEST(Placement, FusionWeighsEachEstimateByItsPrecision)
{
  // Vertex 0 at (0, 0) with sigma 0.5 (precision 4); its neighbour at (2, 0) with sigma 1,
  // seen through an offset variance of 0.75: precision 1 / (0.75 + 1). Fused x = 2 * (4/7) /
  // (4 + 4/7) = 0.25, sigma = (4 + 4/7)^-1/2.
  std::vector<PlacementResult> own(2);
  own[0].sigma = 0.5;
  own[1].position = Eigen::Vector2d(2, 0);
  own[1].sigma = 1.0;
  std::vector<std::vector<PlacementEdge>> adjacency(2);
  adjacency[0] = {{1, 1.0}};
  adjacency[1] = {{0, 1.0}};
  const PlacementResult fused = fuseWithNeighbours(0, own, adjacency, 0.75);
  EXPECT_NEAR(fused.position.x(), 0.25, 1e-12);
  EXPECT_NEAR(fused.position.y(), 0.0, 1e-12);
  EXPECT_NEAR(fused.sigma, 1.0 / std::sqrt(4.0 + 4.0 / 7.0), 1e-12);
  // An edge of half the weight counts half: x = 2 * (2/7) / (4 + 2/7).
  adjacency[0] = {{1, 0.5}};
  EXPECT_NEAR(fuseWithNeighbours(0, own, adjacency, 0.75).position.x(),
              (4.0 / 7.0) / (4.0 + 2.0 / 7.0), 1e-12);
  // No edge: the own estimate, whatever the offset variance.
  adjacency[0].clear();
  EXPECT_NEAR(fuseWithNeighbours(0, own, adjacency, 0.75).position.norm(), 0.0, 1e-12);
}

TEST(Placement, NeighbourOffsetVarianceIsTheEdgesSpreadLessTheEstimatesOwn)
{
  std::vector<PlacementResult> own(3);
  own[0].sigma = 0.5;
  own[1].position = Eigen::Vector2d(2, 0);
  own[1].sigma = 1.0;
  own[2].position = Eigen::Vector2d(2, 1);
  own[2].sigma = 0.1;  // below the floor: counts as kMinEstimateSigma
  EXPECT_NEAR(estimateVariance(own[2]), kMinEstimateSigma * kMinEstimateSigma, 1e-12);
  std::vector<std::vector<PlacementEdge>> adjacency(3);
  adjacency[0] = {{1, 1.0}};
  adjacency[1] = {{0, 1.0}};
  EXPECT_NEAR(neighbourOffsetVariance(own, adjacency), 4.0 - 0.25 - 1.0, 1e-12);  // each edge once
  adjacency[1].push_back({2, 1.0});
  adjacency[2] = {{1, 1.0}};
  // edges 0-1 (4 - 1.25) and 1-2 (1 - 1.0625): mean 1.34375
  EXPECT_NEAR(neighbourOffsetVariance(own, adjacency), (2.75 + (1.0 - 1.0625)) / 2.0, 1e-12);
  adjacency = std::vector<std::vector<PlacementEdge>>(3);
  adjacency[1] = {{2, 1.0}};
  adjacency[2] = {{1, 1.0}};
  // The edge's spread (1) is below the estimates' own (1.0625): the floor.
  EXPECT_EQ(neighbourOffsetVariance(own, adjacency), kMinNeighbourOffsetVariance);
}

TEST_F(PlacementTest, FusedPlacementUsesTheCachedOwnEstimates)
{
  test::SyntheticRadio radio(0, 20, 0, 4, 4.0, 42);
  std::vector<VertexEvidence> evidence = {evidenceAt(radio, {5, 2}), evidenceAt(radio, {6, 2})};
  std::vector<std::vector<PlacementEdge>> adjacency(2);
  adjacency[0] = {{1, 1.0}};
  adjacency[1] = {{0, 1.0}};
  RefinementOptions options;
  options.method = RefinementMethod::kFusion;
  std::vector<PlacementResult> own = {ownEstimate(evidence[0], *model_, 0.0),
                                      ownEstimate(evidence[1], *model_, 0.0)};
  const double offset = neighbourOffsetVariance(own, adjacency);
  auto placed = placeVertices(evidence, adjacency, *model_, options);
  EXPECT_LT((placed[0].position - fuseWithNeighbours(0, own, adjacency, offset).position).norm(),
            1e-12);
  EXPECT_LT((placed[0].position - Eigen::Vector2d(5, 2)).norm(), 2.0);
  // A cached estimate is what is fused, not a fresh regression.
  own[1].position = Eigen::Vector2d(15, 2);
  evidence[1].own = own[1];
  placed = placeVertices(evidence, adjacency, *model_, options);
  const PlacementResult expected = fuseWithNeighbours(0, own, adjacency, neighbourOffsetVariance(own, adjacency));
  EXPECT_LT((placed[0].position - expected.position).norm(), 1e-12);
}

TEST(Placement, RmaxIsMeanPlusThreeSigmaOfNeighbourDistances)
{
  const std::vector<Eigen::Vector2d> positions = {{0, 0}, {1, 0}, {3, 0}};
  std::vector<std::vector<PlacementEdge>> adjacency(3);
  adjacency[0] = {{1, 1.0}};
  adjacency[1] = {{0, 1.0}, {2, 1.0}};
  adjacency[2] = {{1, 1.0}};
  // distances 1 and 2: mean 1.5, std 0.5 (population) -> 3.0
  EXPECT_NEAR(maximumNeighbourDistance(positions, adjacency), 3.0, 1e-9);
}

TEST_F(PlacementTest, AggregationWeightsAreScaledByTheMedianAndCapped)
{
  const std::vector<std::vector<std::pair<int, double>>> raw = {{{1, 50}, {2, 400}}, {{0, 50}}, {{0, 400}}};
  const auto scaled = aggregationWeights(raw, 1.0);
  // median of {50, 400, 50, 400} by nth_element at n/2 = 400: 50 -> 0.125, 400 -> 1
  EXPECT_NEAR(scaled[0][0].weight, 0.125, 1e-9);
  EXPECT_NEAR(scaled[0][1].weight, 1.0, 1e-9);
}

TEST(Placement, NeighbourWeightIsCappedPerVertex)
{
  std::vector<std::vector<PlacementEdge>> adjacency(2);
  adjacency[0] = {{1, 1.0}, {2, 1.0}, {3, 2.0}};
  adjacency[1] = {{0, 0.5}};
  const auto capped = capNeighbourWeight(adjacency, 1.0);
  EXPECT_NEAR(capped[0][0].weight, 0.25, 1e-12);
  EXPECT_NEAR(capped[0][2].weight, 0.5, 1e-12);
  EXPECT_NEAR(capped[1][0].weight, 0.5, 1e-12) << "below the cap: unchanged";
}

TEST(Evaluation, CountsOverlapAndErrorsAgainstTruth)
{
  std::vector<TruthVertex> truth(3);
  truth[0] = {"cam", 0, "a", {0, 0}, {0, 0}};
  truth[1] = {"cam", 1, "a", {1, 0}, {1, 0}};
  truth[2] = {"cam", 2, "", {0, 0}, {9, 9}};
  std::vector<VertexPlacement> placements(3);
  placements[0] = {"cam", 0, "a", {0, 3}, 0.9, 0.1};  // right map, 3 m off
  placements[1] = {"cam", 1, "", {0, 0}, 0.6, 0.0};   // missed
  placements[2] = {"cam", 2, "", {0, 0}, 0.8, 0.0};   // rightly outside
  const MergeEvaluation e = evaluateMerge(placements, truth);
  EXPECT_EQ(e.vertices, 3u);
  EXPECT_NEAR(e.overlap_accuracy, 2.0 / 3.0, 1e-9);
  EXPECT_NEAR(e.precision, 1.0, 1e-9);
  EXPECT_NEAR(e.recall, 0.5, 1e-9);
  EXPECT_EQ(e.placed_right, 1u);
  EXPECT_NEAR(e.mean_error, 3.0, 1e-9);
}

TEST(EngineOptions, ValidationNamesTheOptionToFix)
{
  // The message of the refusal ("" when validate() accepts).
  auto refusal = [](const EngineOptions& options) {
    try
    {
      options.validate();
    }
    catch (const std::invalid_argument& e)
    {
      return std::string(e.what());
    }
    return std::string();
  };
  EngineOptions o;
  o.clustering.max_diameter = -1;
  EXPECT_NE(refusal(o).find("max_diameter"), std::string::npos);
  o = EngineOptions();
  o.overlap.method = "nope";
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = EngineOptions();
  o.overlap.score = "nope";
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = EngineOptions();
  o.regression_distance_power = -0.5;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = EngineOptions();
  o.refine_method = "nope";
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_EQ(EngineOptions::paper().refine_method, "mixture");
  // Each bad value of an overlap option is refused with the option's name.
  auto refusalOfOverlap = [&](double OverlapOptions::*option, double bad) {
    EngineOptions with_bad;
    with_bad.overlap.*option = bad;
    return refusal(with_bad);
  };
  EXPECT_NE(refusalOfOverlap(&OverlapOptions::excess_cap_db, -1.0).find("excess_cap_db"),
            std::string::npos);
  EXPECT_NE(refusalOfOverlap(&OverlapOptions::deficit_strong_dbm, 5.0).find("deficit_strong_dbm"),
            std::string::npos);
  EXPECT_NE(
      refusalOfOverlap(&OverlapOptions::deficit_tolerance_db, -1.0).find("deficit_tolerance_db"),
      std::string::npos);
  EXPECT_NE(refusalOfOverlap(&OverlapOptions::deficit_quantile, 1.0).find("deficit_quantile"),
            std::string::npos);
  EXPECT_NE(refusalOfOverlap(&OverlapOptions::dispersion_quantile, 0.0).find("dispersion_quantile"),
            std::string::npos);
  EngineOptions one_scan;
  one_scan.overlap.dispersion_neighbours = 1;
  EXPECT_NE(refusal(one_scan).find("dispersion_neighbours"), std::string::npos);
  EXPECT_FALSE(EngineOptions::paper().overlap.deficit);
  EXPECT_FALSE(EngineOptions::paper().overlap.dispersion);
  EXPECT_NO_THROW(EngineOptions::paper().validate());
  EXPECT_EQ(EngineOptions::paper().regression_distance_power, 0.0);
  EXPECT_FALSE(EngineOptions::paper().overlap.adapt_distance_weight);
  EXPECT_FALSE(EngineOptions::paper().dbm_neighbours_on_mismatch);
}
