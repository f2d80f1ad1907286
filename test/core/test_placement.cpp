// Known answers for placement: Algorithm 2's regression, Algorithm 3's pruning, fusion.
#include <gtest/gtest.h>

#include <cmath>
#include "synthetic_radio.h"
#include "wifi_map_merge/core/merger.h"
#include "wifi_map_merge/core/placement.h"

using namespace wifi_map_merge;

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
    const FeatureVector row =
        featureRow(radio.scan(p), model_->accessPoints(), model_->options().features, &outside);
    e.neighbours = model_->nearest(row, outside, options_.regression_neighbours);
    FeatureMatrix one(1, row.size());
    one.row(0) = row;
    e.gmm = buildGmm(model_->forest().voteDistribution(one).row(0).transpose(), model_->centroids(),
                     model_->gmmSigma());
    return e;
  }

  EngineOptions options_;
  std::shared_ptr<const GridModel> model_;
};

TEST_F(PlacementTest, RegressionLandsNearTheTruePosition)
{
  test::SyntheticRadio radio(0, 20, 0, 4, 4.0, 42);
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(3, 1), Eigen::Vector2d(10, 2), Eigen::Vector2d(17, 0.5)})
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
  EXPECT_LT(
      (regressPosition(flat, two, *model_, 4.0).position - (a + b / 16.0) / (17.0 / 16.0)).norm(),
      1e-6);
}

TEST(Placement, UnionOfNeighboursKeepsEachScanOnceAtItsSmallerRelativeDistance)
{
  Neighbours powed{{3, 5, 7}, {0.5f, 1.0f, 2.0f}};  // relative: 1, 2, 4
  Neighbours dbm{{7, 9}, {10.0f, 30.0f}};           // relative: 1, 3
  const Neighbours both = unionOfNeighbours(powed, dbm);
  ASSERT_EQ(both.scans, (std::vector<int>{3, 5, 7, 9}));
  const std::vector<float> expected{1.0f, 2.0f, 1.0f, 3.0f};
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(both.distances[i], expected[i], 1e-4) << "scan " << both.scans[i];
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
  auto farComponents = [](const Gmm& gmm)
  {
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
  const PlacementResult expected =
      fuseWithNeighbours(0, own, adjacency, neighbourOffsetVariance(own, adjacency));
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
  const std::vector<std::vector<std::pair<int, double>>> raw = {
      {{1, 50}, {2, 400}}, {{0, 50}}, {{0, 400}}};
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

// The forest serves placement only: its size (250 trees in paper mode, fewer in the improved
// mode, which trains five times faster) never changes an overlap decision or its confidence.
// A grid map handed over (setGridMap(GridWifiMap&&)) has its readings released once indexed;
// the merge must be the one from a kept copy, in the improved mode and in the paper's (whose
// one-class classifier reads the readings too).
TEST(Merger, AGridMapHandedOverMergesAsAKeptOne)
{
  test::SyntheticRadio radio(-5, 75, -5, 8, 5.0, 7);
  auto points = test::segment({2, 1.5}, {18, 1.5}, 30);
  const auto outside = test::segment({29, 1.5}, {41, 1.5}, 20);
  points.insert(points.end(), outside.begin(), outside.end());
  const auto grid = radio.gridMap("a", 0, 20, 0, 3);
  const auto chain = radio.chain("cam", points, 3.0);
  for (const EngineOptions& options : {EngineOptions(), EngineOptions::paper()})
  {
    Merger kept(options), handed(options);
    kept.setGridMap(grid);
    GridWifiMap copy = grid;
    handed.setGridMap(std::move(copy));
    EXPECT_TRUE(copy.scans.empty()) << "the readings were released";
    for (Merger* merger : {&kept, &handed})
    {
      merger->addAppearanceMap(chain);
      merger->merge();
    }
    const auto a = kept.placements(), b = handed.placements();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
    {
      EXPECT_EQ(a[i].grid_map, b[i].grid_map) << "vertex " << a[i].id;
      EXPECT_EQ(a[i].position, b[i].position) << "vertex " << a[i].id;
      EXPECT_EQ(a[i].overlap_confidence, b[i].overlap_confidence) << "vertex " << a[i].id;
    }
  }
}

TEST(Merger, TheForestsSizeChangesPlacementsOnlyNeverDecisions)
{
  EXPECT_EQ(EngineOptions::paper().forest.trees, 250);
  EXPECT_LT(EngineOptions().forest.trees, EngineOptions::paper().forest.trees);
  test::SyntheticRadio radio(-5, 75, -5, 8, 5.0, 7);
  auto points = test::segment({2, 1.5}, {18, 1.5}, 30);
  const auto outside = test::segment({29, 1.5}, {41, 1.5}, 20);
  points.insert(points.end(), outside.begin(), outside.end());
  const auto grid = radio.gridMap("a", 0, 20, 0, 3);  // drawn once: each draw is new noise
  const auto chain = radio.chain("cam", points, 3.0);
  auto mergeWith = [&](int trees)
  {
    EngineOptions options;
    options.forest.trees = trees;
    Merger merger(options);
    merger.setGridMap(grid);
    merger.addAppearanceMap(chain);
    merger.merge();
    return merger.placements();
  };
  const auto few = mergeWith(EngineOptions().forest.trees);
  const auto many = mergeWith(250);
  ASSERT_EQ(few.size(), many.size());
  int placed = 0;
  for (std::size_t i = 0; i < few.size(); ++i)
  {
    ASSERT_EQ(few[i].id, many[i].id);
    EXPECT_EQ(few[i].grid_map, many[i].grid_map) << "vertex " << few[i].id;
    EXPECT_DOUBLE_EQ(few[i].overlap_confidence, many[i].overlap_confidence)
        << "vertex " << few[i].id;
    placed += few[i].placed();
  }
  EXPECT_GT(placed, 20);
}
