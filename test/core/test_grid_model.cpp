// Known answers for the calibrated overlap score and the engine options.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include "wifi_map_merge/core/grid_model.h"

using namespace wifi_map_merge;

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
  const GridWifiMap map = lineMap(
      [](int i) {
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

// heard_only: as if the readings of access points the map never heard (cc) were not there, to
// the bit (the new-access-point rule reads it so without copying the heard readings out).
TEST(Overlap, ExcessOfTheHeardReadingsOnlyLeavesOutThoseTheMapNeverHeard)
{
  const GridWifiMap map = lineMap(
      [](int i) {
        return std::vector<WifiReading>{{"aa", i == 3 ? -60.0 : -75.0}, {"bb", -70.0}};
      });
  EngineOptions options;
  options.forest.trees = 5;
  const auto model = GridModel::train(map, options);
  const std::vector<WifiReading> query = {
      {"cc", -40.0}, {"aa", -50.0}, {"dd", -30.0}, {"bb", -68.0}};
  const std::vector<WifiReading> heard = {query[1], query[3]};
  EXPECT_EQ(model->excessStrength(query, -1.5, true), model->excessStrength(heard, -1.5));
  EXPECT_EQ(model->excessMargin(query, -1.5, true), model->excessMargin(heard, -1.5));
  EXPECT_NE(model->excessMargin(query, -1.5), model->excessMargin(heard, -1.5));
}

// The nearest scans heard aa and cc strongly (-60, -70 dBm) and bb weakly (-85: not counted,
// a weaker card may miss it). A vertex that does not hear cc falls 30 dB short of it.
TEST(Overlap, DeficitCountsStrongAccessPointsOfTheNearestScansHeardWeakerLessTheTolerance)
{
  const GridWifiMap map = lineMap(
      [](int) {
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
  const GridWifiMap sloped = lineMap(
      [](int i) {
        return std::vector<WifiReading>{{"aa", -60.0}, {"cc", -50.0 - 3.0 * i}};
      });
  options.overlap.dispersion = false;          // the deficit alone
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
      [](int i) {
        return std::vector<WifiReading>{{"aa", -40.0 - 2.0 * i}, {"bb", -70.0}};
      });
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

// The unheard rule (OverlapOptions::unheard_rule): where the robot walks among access points no
// grid map heard, a vertex hearing more than unheard_share of them the map never heard is
// outside it, and one hearing fewer is inside from -heard_shift on; elsewhere nothing moves.
TEST(Overlap, UnheardRuleVetoesVerticesHearingUnheardAccessPointsAndLowersTheThresholdOfTheOthers)
{
  const GridWifiMap map = lineMap([](int) { return std::vector<WifiReading>{{"aa", -60.0}}; });
  EngineOptions options;
  options.forest.trees = 5;
  const auto model = GridModel::train(map, options);
  OverlapParts parts;
  parts.distance = -1.5;  // 1.5 spreads beyond the calibrated threshold
  parts.excess = 1.0;
  parts.deficit = 1.0;
  parts.dispersion = 1.0;
  parts.known_share = 1.0;
  const double unshifted = model->combinedMargin(parts);
  EXPECT_NEAR(unshifted, -1.5, 1e-12);
  EXPECT_NEAR(model->combinedMargin(parts, 1.0, true), unshifted + 2.0, 1e-12);
  parts.known_share = 0.95;  // exactly unheard_share of readings unheard: still "heard"
  EXPECT_NEAR(model->combinedMargin(parts, 1.0, true), unshifted + 2.0, 1e-12);
  parts.known_share = 0.9;
  parts.distance = 3.0;  // looks inside, but hears a part of the building the map never reached
  EXPECT_NEAR(model->combinedMargin(parts, 1.0, true), -2.0, 1e-12);
  EXPECT_NEAR(model->combinedMargin(parts, 1.0, false), 3.0, 1e-12);
  options.overlap.unheard_rule = false;
  EXPECT_NEAR(GridModel::train(map, options)->combinedMargin(parts, 1.0, true), 3.0, 1e-12);
  EXPECT_FALSE(EngineOptions::paper().overlap.unheard_rule);
}

TEST(EngineOptions, ValidationNamesTheOptionToFix)
{
  // The message of the refusal ("" when validate() accepts).
  auto refusal = [](const EngineOptions& options)
  {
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
  auto refusalOfOverlap = [&](double OverlapOptions::*option, double bad)
  {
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
