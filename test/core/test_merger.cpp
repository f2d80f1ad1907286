// The Merger's verbs on synthetic radio: overlap, many maps, incremental additions, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>
#include <tuple>

#include "merger_test_options.h"
#include "synthetic_radio.h"
#include "wifi_map_merge/core/merger.h"

using namespace wifi_map_merge;
using test::fastOptions;
using test::segment;

namespace
{
/// The adaptive distance weight (off by default) with the averaged margin it was made for.
EngineOptions adaptiveOptions()
{
  EngineOptions options = fastOptions();
  options.overlap.adapt_distance_weight = true;
  options.overlap.excess_only_lowers = false;
  return options;
}

std::map<VertexId, VertexPlacement> byId(const std::vector<VertexPlacement>& placements)
{
  std::map<VertexId, VertexPlacement> result;
  for (const auto& p : placements) result[p.id] = p;
  return result;
}
}  // namespace

// The paper's Fig. 5: one appearance map crossing two grid maps that do not overlap each other,
// and leaving both. Each vertex gets one map or none.
TEST(Merger, OneAppearanceMapJoinsTwoGridMapsAndLeavesBoth)
{
  test::SyntheticRadio radio(-5, 75, -5, 8, 5.0, 7);
  Merger merger(fastOptions());
  merger.setGridMap(radio.gridMap("a", 0, 20, 0, 3));
  merger.setGridMap(radio.gridMap("b", 50, 70, 0, 3));
  // 0..39 in a, 40..59 between the maps (x 30..40), 60..99 in b; camera card 3 dB hotter.
  auto points = segment({2, 1.5}, {18, 1.5}, 40);
  const auto gap = segment({29, 1.5}, {41, 1.5}, 20);
  const auto in_b = segment({52, 1.5}, {68, 1.5}, 40);
  points.insert(points.end(), gap.begin(), gap.end());
  points.insert(points.end(), in_b.begin(), in_b.end());
  merger.addAppearanceMap(radio.chain("cam", points, 3.0));
  merger.merge();

  int right = 0;
  double error = 0.0;
  int placed_right = 0;
  for (const VertexPlacement& p : merger.placements())
  {
    const std::string truth = p.id < 40 ? "a" : p.id < 60 ? "" : "b";
    right += p.grid_map == truth;
    if (p.placed() && p.grid_map == truth)
    {
      error += (p.position - points[p.id]).norm();
      ++placed_right;
    }
    EXPECT_GE(p.overlap_confidence, 0.0);
    EXPECT_LE(p.overlap_confidence, 1.0);
  }
  EXPECT_GE(right, 90) << "of 100 vertices";
  ASSERT_GT(placed_right, 60);
  EXPECT_LT(error / placed_right, 1.5);

  const auto summaries = merger.overlapSummaries();
  ASSERT_EQ(summaries.size(), 1u);
  EXPECT_GT(summaries[0].vertices_in.at("a"), 30u);
  EXPECT_GT(summaries[0].vertices_in.at("b"), 30u);
  EXPECT_NEAR(summaries[0].card_offset_db.at("a"), -3.0, 1.5) << "the card estimate";
}

TEST(Merger, AnAppearanceMapThatNeverOverlapsIsLeftOutside)
{
  test::SyntheticRadio radio(-5, 75, -5, 8, 5.0, 8);
  Merger merger(fastOptions());
  merger.setGridMap(radio.gridMap("a", 0, 20, 0, 3));
  merger.addAppearanceMap(radio.chain("far", segment({45, 1}, {70, 1}, 40)));
  merger.merge();
  for (const auto& p : merger.placements()) EXPECT_FALSE(p.placed()) << "vertex " << p.id;
  EXPECT_EQ(merger.overlapSummaries()[0].vertices_outside, 40u);
}

// Another day: a third of the access points are gone. Signal distance calls the robot's
// vertices far, the excess score (never louder than the map) calls them inside; on a robot
// where the two disagree that often, distance loses its weight and the vertices stay inside.
TEST(Merger, DistanceLosesItsWeightOnARobotWhereItContradictsTheExcessScore)
{
  test::SyntheticRadio radio(-5, 45, -5, 8, 5.0, 9);
  Merger merger(adaptiveOptions());
  merger.setGridMap(radio.gridMap("a", 0, 20, 0, 3));
  const auto path = segment({2, 1.5}, {18, 1.5}, 30);
  AppearanceMap drifted = radio.chain("drifted", path);
  for (AppearanceVertex& v : drifted.vertices)
    v.readings.erase(std::remove_if(v.readings.begin(), v.readings.end(),
                                    [](const WifiReading& r)
                                    { return std::hash<std::string>()(r.bssid) % 3 == 0; }),
                     v.readings.end());
  merger.addAppearanceMap(radio.chain("clean", path));
  merger.addAppearanceMap(drifted);
  merger.merge();
  std::map<std::string, OverlapSummary> summary;
  for (const OverlapSummary& s : merger.overlapSummaries()) summary[s.appearance_map] = s;
  EXPECT_EQ(summary["clean"].distance_weight.at("a"), 1.0);
  EXPECT_EQ(summary["drifted"].distance_weight.at("a"), 0.0);
  EXPECT_GE(summary["clean"].vertices_in["a"], 28u);
  EXPECT_GE(summary["drifted"].vertices_in["a"], 25u);
  // Placed from the union of both feature spaces' nearest scans: still near the truth.
  double error = 0.0;
  std::size_t placed = 0;
  for (const VertexPlacement& p : merger.placements())
    if (p.appearance_map == "drifted" && p.placed())
    {
      error += (p.position - path[p.id]).norm();
      ++placed;
    }
  ASSERT_GT(placed, 0u);
  EXPECT_LT(error / static_cast<double>(placed), 2.0);

  EngineOptions fixed = adaptiveOptions();
  fixed.overlap.adapt_distance_weight = false;
  Merger without(fixed);
  without.setGridMap(radio.gridMap("a", 0, 20, 0, 3));
  without.addAppearanceMap(drifted);
  without.merge();
  EXPECT_EQ(without.overlapSummaries()[0].distance_weight.at("a"), 1.0);
  EXPECT_LT(without.overlapSummaries()[0].vertices_in["a"], 25u) << "the drifted robot was easy";
}

// Excess is blind where a robot hears only the map's access points, all weaker than the map
// did (behind walls, in rooms without access points of their own): there it says inside while
// the distance says outside. Where the graph joins such vertices to vertices both parts call
// outside, that is the excess's blind spot and no reason to distrust the distance.
TEST(Merger, DistanceKeepsItsWeightWhereTheGraphPutsTheExcessBlindSpotOutside)
{
  test::SyntheticRadio radio(-5, 45, -5, 8, 5.0, 12);
  const GridWifiMap grid = radio.gridMap("a", 0, 20, 0, 3);
  std::set<std::string> known;
  for (const GridScan& scan : grid.scans)
    for (const WifiReading& r : scan.readings) known.insert(r.bssid);
  const auto inside = segment({2, 1.5}, {18, 1.5}, 30);
  const auto outside = segment({30, 1.5}, {42, 1.5}, 40);
  // `blind(i)`: outside vertex i hears what x = 10 in the map hears, 20 dB weaker.
  auto cameraMap = [&](const std::function<bool(std::size_t)>& blind, bool skip_edges)
  {
    std::vector<Eigen::Vector2d> points = inside;
    points.insert(points.end(), outside.begin(), outside.end());
    AppearanceMap map = radio.chain("cam", points);
    for (std::size_t i = 0; i < outside.size(); ++i)
    {
      if (!blind(i)) continue;
      std::vector<WifiReading> weaker;
      for (WifiReading r : radio.scan({10.0, 1.5}))
        if (known.count(r.bssid) && (r.rssi -= 20.0) > -95.0) weaker.push_back(r);
      map.vertices[inside.size() + i].readings = weaker;
    }
    if (skip_edges)
      for (std::size_t i = inside.size(); i + 2 < points.size(); ++i)
        map.edges.push_back({i, i + 2, 100.0});
    return map;
  };
  auto run = [&](const AppearanceMap& camera, std::size_t* blind_outside,
                 const std::function<bool(std::size_t)>& blind)
  {
    Merger merger(adaptiveOptions());
    merger.setGridMap(grid);
    merger.addAppearanceMap(camera);
    merger.merge();
    std::size_t inside_right = 0;
    *blind_outside = 0;
    for (const VertexPlacement& p : merger.placements())
    {
      if (p.id < inside.size())
        inside_right += p.grid_map == "a";
      else if (blind(p.id - inside.size()))
        *blind_outside += p.grid_map.empty();
    }
    EXPECT_GE(inside_right, 27u) << "of 30 inside";
    return merger.overlapSummaries()[0].distance_weight.at("a");
  };

  // Every other outside vertex is blind; the graph joins each to its two clear neighbours.
  const auto alternate = [](std::size_t i) { return i % 2 == 1; };
  std::size_t blind_outside = 0;
  EXPECT_EQ(run(cameraMap(alternate, true), &blind_outside, alternate), 1.0);
  EXPECT_GE(blind_outside, 18u) << "of 20 blind vertices";
  // The same 20 blind vertices in one run of the chain: the graph cannot tell them from a
  // robot whose distance is broken, and the excess alone calls most of them inside.
  const auto first_half = [](std::size_t i) { return i < 20; };
  EXPECT_LT(run(cameraMap(first_half, false), &blind_outside, first_half), 0.5);
  EXPECT_LT(blind_outside, 10u) << "of 20 blind vertices";
}

TEST(GridModel, DistanceWeightFallsLinearlyBetweenTheRates)
{
  EXPECT_EQ(GridModel::distanceWeight(0.0), 1.0);
  EXPECT_EQ(GridModel::distanceWeight(GridModel::kAgreeingRate), 1.0);
  EXPECT_NEAR(
      GridModel::distanceWeight(0.5 * (GridModel::kAgreeingRate + GridModel::kDisagreeingRate)),
      0.5, 1e-12);
  EXPECT_EQ(GridModel::distanceWeight(GridModel::kDisagreeingRate), 0.0);
  EXPECT_EQ(GridModel::distanceWeight(1.0), 0.0);
}

TEST(Merger, AddingVerticesKeepsModelsAndMovesOnlyTheNeighbourhood)
{
  test::SyntheticRadio radio(-5, 25, -5, 8, 5.0, 9);
  Merger merger(fastOptions());
  merger.setGridMap(radio.gridMap("a", 0, 20, 0, 3));
  const auto points = segment({1, 1}, {19, 1}, 60);
  AppearanceMap map = radio.chain("cam", points);
  AppearanceMap first = map;
  first.vertices.resize(59);
  first.edges.resize(58);
  merger.addAppearanceMap(first);
  merger.merge();
  const auto model = merger.gridModel("a");
  const auto before = byId(merger.placements());

  merger.addVertices("cam", {map.vertices[59]}, {map.edges[58]});
  merger.merge();
  EXPECT_EQ(merger.gridModel("a"), model) << "a vertex retrained the grid model";
  const auto after = byId(merger.placements());
  ASSERT_EQ(after.size(), 60u);
  EXPECT_TRUE(after.at(59).placed());
  EXPECT_LT((after.at(59).position - points[59]).norm(), 2.0);
  for (VertexId id = 0; id < 40; ++id)
    EXPECT_EQ(after.at(id).position, before.at(id).position) << "far vertex " << id << " moved";
}

// Vertices added one at a time are smoothed from their neighbourhood outwards, not over the
// whole map: the decisions must still be those of the batch merge almost everywhere.
TEST(Merger, VerticesAddedOneByOneAreDecidedAsInTheBatchMerge)
{
  test::SyntheticRadio radio(-5, 45, -5, 8, 5.0, 11);
  const GridWifiMap grid = radio.gridMap("a", 0, 20, 0, 3);
  const AppearanceMap map = radio.chain("cam", segment({4, 1.5}, {36, 1.5}, 80));
  Merger batch(fastOptions());
  batch.setGridMap(grid);
  batch.addAppearanceMap(map);
  batch.merge();

  Merger live(fastOptions());
  live.setGridMap(grid);
  AppearanceMap first = map;
  first.vertices.resize(20);
  first.edges.resize(19);
  live.addAppearanceMap(first);
  live.merge();
  for (std::size_t i = 20; i < map.vertices.size(); ++i)
  {
    live.addVertices("cam", {map.vertices[i]}, {map.edges[i - 1]});
    live.merge();
  }
  const auto expected = byId(batch.placements());
  const auto got = byId(live.placements());
  ASSERT_EQ(got.size(), expected.size());
  std::size_t same = 0, inside = 0;
  for (const auto& [id, p] : expected)
  {
    same += got.at(id).grid_map == p.grid_map;
    inside += p.placed();
  }
  EXPECT_GE(same, expected.size() - 2);
  EXPECT_GT(inside, 20u);
  EXPECT_LT(inside, 70u);
}

TEST(Merger, ABadEdgeAddsNothingOfItsCall)
{
  test::SyntheticRadio radio(0, 20, 0, 4, 5.0, 10);
  Merger merger(fastOptions());
  AppearanceMap map = radio.chain("cam", segment({1, 1}, {5, 1}, 3));
  map.edges.push_back({2, 99, 10.0});
  EXPECT_THROW(merger.addAppearanceMap(map), std::invalid_argument);
  EXPECT_TRUE(merger.placements().empty());
  map.edges.back() = {0, 2, -1.0};
  EXPECT_THROW(merger.addAppearanceMap(map), std::invalid_argument);
  map.edges.back() = {1, 1, 3.0};
  EXPECT_THROW(merger.addAppearanceMap(map), std::invalid_argument);
  map.edges.pop_back();
  EXPECT_NO_THROW(merger.addAppearanceMap(map));
  EXPECT_EQ(merger.placements().size(), 3u);
}

TEST(Merger, RefusesEmptyAndBadlyNamedGridMaps)
{
  Merger merger(fastOptions());
  EXPECT_THROW(merger.setGridMap(GridWifiMap{"a", {}}), std::invalid_argument);
  test::SyntheticRadio radio(0, 20, 0, 4, 5.0, 11);
  EXPECT_THROW(merger.setGridMap(radio.gridMap("Bad Name", 0, 5, 0, 1)), std::invalid_argument);
  EXPECT_TRUE(merger.gridMapNames().empty());
}

TEST(Merger, RemovingAGridMapSendsItsVerticesToTheNullLabel)
{
  test::SyntheticRadio radio(0, 20, 0, 4, 5.0, 12);
  Merger merger(fastOptions());
  merger.setGridMap(radio.gridMap("a", 0, 20, 0, 3));
  merger.addAppearanceMap(radio.chain("cam", segment({2, 1}, {18, 1}, 20)));
  merger.merge();
  int placed = 0;
  for (const auto& p : merger.placements()) placed += p.placed();
  EXPECT_GT(placed, 15);
  merger.removeGridMap("a");
  merger.merge();
  for (const auto& p : merger.placements()) EXPECT_FALSE(p.placed());
}

TEST(Merger, PaperModeRunsTheOneClassSvm)
{
  test::SyntheticRadio radio(-5, 75, -5, 8, 5.0, 13);
  EngineOptions options = EngineOptions::paper();
  options.forest.trees = 60;
  Merger merger(options);
  merger.setGridMap(radio.gridMap("a", 0, 20, 0, 3));
  ASSERT_TRUE(merger.gridModel("a")->usesClassifier());
  auto points = segment({2, 1.5}, {18, 1.5}, 30);
  const auto far = segment({50, 1.5}, {70, 1.5}, 30);
  points.insert(points.end(), far.begin(), far.end());
  merger.addAppearanceMap(radio.chain("cam", points));
  merger.merge();
  int right = 0;
  for (const auto& p : merger.placements()) right += p.placed() == (p.id < 30);
  EXPECT_GE(right, 48) << "of 60 with the same card on both robots";
}

// The confidence is a probability of being right: it grows with the decision's cost gap and
// falls as the share of vertices put inside grows (a map put all inside is more often wrong).
TEST(Merger, ConfidenceGrowsWithTheGapAndWithTheVertexsOwnEvidence)
{
  const ConfidenceCalibration calibration;
  EXPECT_LT(calibration.probability(0.5, 1.0), calibration.probability(3.0, 1.0));
  EXPECT_LT(calibration.probability(3.0, 0.2), calibration.probability(3.0, 2.5))
      << "a label the neighbours carry against weak own evidence is less sure";
  for (const double gap : {-3.0, 0.0, 6.0})
    for (const double strength : {0.0, 3.0})
    {
      const double p = calibration.probability(gap, strength);
      EXPECT_GT(p, 0.0);
      EXPECT_LT(p, 1.0);
    }
}

// Where the evidence separates the sides cleanly (the Fig. 5 walk), the verdict is a clean
// one: the confidence must not call every merge uncertain, or the warning says nothing.
TEST(Merger, AClearlySeparatedMergeIsNotReportedUncertain)
{
  test::SyntheticRadio radio(-5, 75, -5, 8, 5.0, 7);
  Merger merger(fastOptions());
  merger.setGridMap(radio.gridMap("a", 0, 20, 0, 3));
  auto points = segment({2, 1.5}, {18, 1.5}, 40);
  const auto far = segment({45, 1.5}, {70, 1.5}, 40);
  points.insert(points.end(), far.begin(), far.end());
  merger.addAppearanceMap(radio.chain("cam", points, 3.0));
  merger.merge();
  int right = 0, sure_far = 0;
  for (const VertexPlacement& p : merger.placements())
  {
    right += p.placed() == (p.id < 40);
    sure_far += p.id >= 40 && !p.placed() && p.overlap_confidence >= 0.9;
  }
  ASSERT_GE(right, 76) << "of 80 vertices: the premise, a clean decision";
  // 25-50 m from the map, far beyond the decision's clipped margin: sure, not capped at 0.87.
  EXPECT_GE(sure_far, 30) << "of 40 vertices far outside";
  const OverlapSummary summary = merger.overlapSummaries().at(0);
  EXPECT_FALSE(summary.uncertain()) << summary.verdict();
  EXPECT_GE(summary.mean_confidence, 0.8);
}

// An appearance map of one vertex (or none) is no error: its verdict says so.
TEST(Merger, TooFewVerticesAreReportedNotRefused)
{
  test::SyntheticRadio radio(-5, 45, -5, 8, 5.0, 3);
  Merger merger(fastOptions());
  merger.setGridMap(radio.gridMap("a", 0, 20, 0, 3));
  merger.addAppearanceMap(radio.chain("single", segment({5, 1.5}, {5, 1.5}, 1)));
  merger.addVertices("empty", {}, {});
  ASSERT_NO_THROW(merger.merge());
  for (const OverlapSummary& s : merger.overlapSummaries())
  {
    EXPECT_TRUE(s.tooFewToDecide()) << s.appearance_map;
    EXPECT_TRUE(s.uncertain());
    EXPECT_EQ(s.verdict(), "too few vertices to decide");
  }
  EXPECT_EQ(merger.placements().size(), 1u);
}

// A whole-graph placement: all placed vertices at once against the edges, robust to one
// aliased edge between far places.
TEST(Merger, GraphRefinementPlacesAChainNoWorseThanItsOwnEstimates)
{
  test::SyntheticRadio radio(-5, 45, -5, 8, 5.0, 4);
  const auto path = segment({2, 1.5}, {18, 1.5}, 40);
  AppearanceMap chain = radio.chain("cam", path);
  chain.edges.push_back({0, 39, chain.edges.front().weight});  // look-alike ends, 16 m apart
  auto meanError = [&](const std::string& method, bool refine)
  {
    EngineOptions options = fastOptions();
    options.refine = refine;
    options.refine_method = method;
    Merger merger(options);
    merger.setGridMap(radio.gridMap("a", 0, 20, 0, 3));
    merger.addAppearanceMap(chain);
    merger.merge();
    double error = 0.0;
    std::size_t placed = 0;
    for (const VertexPlacement& p : merger.placements())
      if (p.placed())
      {
        error += (p.position - path[p.id]).norm();
        ++placed;
      }
    EXPECT_GT(placed, 30u) << method;
    return error / static_cast<double>(std::max<std::size_t>(placed, 1));
  };
  const double alone = meanError("graph", false), graph = meanError("graph", true);
  EXPECT_LT(graph, alone) << "the edges must help a chain";
  EXPECT_LT(graph, 1.5);
}
