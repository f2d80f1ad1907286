// The Merger and the access points a grid map never heard: those installed since its survey,
// those of parts of the building it never reached (the unheard rule), and what the overlap
// summary says of an overlap the rule makes.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <tuple>

#include "merger_test_options.h"
#include "synthetic_radio.h"
#include "wifi_map_merge/core/merger.h"

using namespace wifi_map_merge;
using test::fastOptions;
using test::segment;

// Access points installed after the grid robot's survey: the camera robot hears four of them
// everywhere, loud. They are ignored (most vertices the map's own access points call inside
// hear them); those far beyond the map's end, which it never heard either but only the
// vertices near them hear, still count against those vertices.
TEST(Merger, AccessPointsNewSinceTheSurveyAreIgnoredAndThoseOfUnmappedAreasAreNot)
{
  test::SyntheticRadio radio(-5, 100, -5, 8, 5.0, 11);
  const GridWifiMap grid = radio.gridMap("a", 0, 20, 0, 3);
  auto points = segment({2, 1.5}, {18, 1.5}, 30);  // inside
  const auto far = segment({75, 1.5}, {95, 1.5}, 20);
  points.insert(points.end(), far.begin(), far.end());
  AppearanceMap camera = radio.chain("cam", points);
  std::set<std::string> surveyed, unmapped;
  for (const GridScan& scan : grid.scans)
    for (const WifiReading& r : scan.readings) surveyed.insert(r.bssid);
  for (const AppearanceVertex& v : camera.vertices)
    for (const WifiReading& r : v.readings)
      if (!surveyed.count(r.bssid)) unmapped.insert(r.bssid);
  ASSERT_FALSE(unmapped.empty()) << "the far vertices must hear access points the map never heard";
  for (AppearanceVertex& v : camera.vertices)
    for (int i = 0; i < 4; ++i)
      v.readings.push_back({"0a:00:00:00:00:0" + std::to_string(i), -55.0});
  // And one of an unmapped area just past the map's end, faintly heard by its last vertices.
  for (VertexId id = 25; id < 30; ++id)
    camera.vertices[id].readings.push_back({"0b:00:00:00:00:00", -85.0});

  auto run = [&](bool ignore_new)
  {
    EngineOptions options = fastOptions();
    options.overlap.ignore_new_access_points = ignore_new;
    Merger merger(options);
    merger.setGridMap(grid);
    merger.addAppearanceMap(camera);
    merger.merge();
    int inside_right = 0, outside_right = 0;
    for (const VertexPlacement& p : merger.placements())
      (p.id < 30 ? inside_right : outside_right) += p.placed() == (p.id < 30);
    return std::make_tuple(merger.overlapSummaries()[0].new_access_points.at("a"), inside_right,
                           outside_right);
  };
  const auto [ignored, inside_right, outside_right] = run(true);
  EXPECT_EQ(ignored, 4u);
  EXPECT_GE(inside_right, 27) << "of 30";
  EXPECT_GE(outside_right, 19) << "of 20";
  const auto [kept, inside_kept, outside_kept] = run(false);
  EXPECT_EQ(kept, 0u);
  EXPECT_LT(inside_kept, 15) << "the new access points were no obstacle";
  EXPECT_GE(outside_kept, 19);
}

// The unheard rule's gate (OverlapOptions::unheard_rule): a walk that leaves the map for a part
// of the building whose access points no grid map heard opens it, and then those far vertices
// are vetoed and the others judged heard_shift lower; a second grid map that heard those access
// points explains them, and the first map's rule stays closed.
TEST(Merger, UnheardRuleOpensOnlyForAccessPointsNoGridMapHeard)
{
  test::SyntheticRadio radio(-5, 100, -5, 8, 5.0, 13);
  const GridWifiMap a = radio.gridMap("a", 0, 20, 0, 3);
  auto points = segment({2, 1.5}, {18, 1.5}, 30);  // inside a
  const auto far = segment({75, 1.5}, {95, 1.5}, 20);
  points.insert(points.end(), far.begin(), far.end());
  const AppearanceMap camera = radio.chain("cam", points);
  auto run = [&](bool rule, bool with_b)
  {
    EngineOptions options = fastOptions();
    options.overlap.unheard_rule = rule;
    Merger merger(options);
    merger.setGridMap(a);
    if (with_b) merger.setGridMap(radio.gridMap("b", 70, 100, 0, 3));
    merger.addAppearanceMap(camera);
    merger.merge();
    std::map<VertexId, EvidenceRow> in_a;
    for (const EvidenceRow& row : merger.evidenceRows())
      if (row.grid_map == "a") in_a[row.id] = row;
    return std::make_pair(merger.overlapSummaries()[0].unheard_rule.at("a"), in_a);
  };
  const auto [open, shifted] = run(true, false);
  const auto [off, unshifted] = run(false, false);
  EXPECT_TRUE(open) << "20 of 50 vertices hear access points no grid map heard";
  EXPECT_FALSE(off);
  int vetoed = 0;
  for (VertexId id = 0; id < 50; ++id)
  {
    const EvidenceRow& with = shifted.at(id);
    const EvidenceRow& without = unshifted.at(id);
    if (with.parts.known_share >= 0.95)
      EXPECT_NEAR(with.margin, without.margin + 2.0, 1e-9) << "vertex " << id;
    else
    {
      EXPECT_LE(with.margin, -2.0) << "vertex " << id;
      vetoed += id >= 30;
    }
  }
  EXPECT_EQ(vetoed, 20) << "every far vertex hears a part of the building a never reached";
  const auto [open_with_b, rows_with_b] = run(true, true);
  EXPECT_FALSE(open_with_b) << "b heard the far access points";
  for (VertexId id = 0; id < 50; ++id)
    EXPECT_NEAR(rows_with_b.at(id).margin, unshifted.at(id).margin, 1e-9) << "vertex " << id;
}

// An overlap that the unheard rule's shift alone makes (more than half of a map's inside
// vertices would be outside without it) is reported as uncertain, whatever its confidence.
TEST(OverlapSummary, AnOverlapMostlyMadeByTheShiftIsUncertain)
{
  OverlapSummary s;
  s.appearance_map = "cam";
  s.vertices = 40;
  s.vertices_in = {{"a", 10}, {"b", 0}};
  s.inside_by_shift = {{"a", 5}};
  s.mean_confidence = 0.9;
  EXPECT_FALSE(s.uncertain()) << s.verdict();
  EXPECT_EQ(s.verdict(), "expected accuracy 0.90");
  s.inside_by_shift["a"] = 6;
  EXPECT_TRUE(s.uncertain());
  EXPECT_EQ(s.restingOnTheShift(), std::vector<std::string>{"a"});
  EXPECT_EQ(s.verdict(),
            "uncertain (expected accuracy 0.90; the unheard rule alone puts 6 of 10 inside 'a')");
}

// The rule's gate is one of the robot's estimates: a walk that reaches the unmapped part only
// late, vertex by vertex, and a grid map that arrives after the camera robot's vertices end
// with the batch merge's decisions.
TEST(Merger, UnheardRuleDecidesLiveAsInTheBatchMerge)
{
  test::SyntheticRadio radio(-5, 100, -5, 8, 5.0, 17);
  const GridWifiMap a = radio.gridMap("a", 0, 20, 0, 3);
  auto points = segment({2, 1.5}, {18, 1.5}, 30);
  const auto far = segment({75, 1.5}, {95, 1.5}, 20);
  points.insert(points.end(), far.begin(), far.end());
  const AppearanceMap camera = radio.chain("cam", points);
  Merger batch(fastOptions());
  batch.setGridMap(a);
  batch.addAppearanceMap(camera);
  batch.merge();
  ASSERT_TRUE(batch.overlapSummaries()[0].unheard_rule.at("a"));

  Merger live(fastOptions());
  AppearanceMap first = camera;
  first.vertices.resize(10);
  first.edges.resize(9);
  live.addAppearanceMap(first);
  live.merge();  // no grid map yet
  live.setGridMap(a);
  live.merge();
  EXPECT_FALSE(live.overlapSummaries()[0].unheard_rule.at("a")) << "10 vertices inside so far";
  for (std::size_t i = 10; i < camera.vertices.size(); ++i)
  {
    live.addVertices("cam", {camera.vertices[i]}, {camera.edges[i - 1]});
    live.merge();
  }
  EXPECT_TRUE(live.overlapSummaries()[0].unheard_rule.at("a"));
  std::map<VertexId, std::string> expected;
  for (const VertexPlacement& p : batch.placements()) expected[p.id] = p.grid_map;
  std::size_t same = 0;
  for (const VertexPlacement& p : live.placements()) same += expected.at(p.id) == p.grid_map;
  EXPECT_GE(same, camera.vertices.size() - 1) << "of " << camera.vertices.size();
}

// The gate follows the grid maps: a map that heard the far access points closes it for the
// other map when it arrives, and opens it again when it leaves.
TEST(Merger, UnheardRuleFollowsTheGridMapsThatComeAndGo)
{
  test::SyntheticRadio radio(-5, 100, -5, 8, 5.0, 19);
  auto points = segment({2, 1.5}, {18, 1.5}, 30);
  const auto far = segment({75, 1.5}, {95, 1.5}, 20);
  points.insert(points.end(), far.begin(), far.end());
  Merger merger(fastOptions());
  merger.setGridMap(radio.gridMap("a", 0, 20, 0, 3));
  merger.addAppearanceMap(radio.chain("cam", points));
  merger.merge();
  EXPECT_TRUE(merger.overlapSummaries()[0].unheard_rule.at("a"));
  merger.setGridMap(radio.gridMap("b", 70, 100, 0, 3));
  merger.merge();
  EXPECT_FALSE(merger.overlapSummaries()[0].unheard_rule.at("a"));
  merger.removeGridMap("b");
  merger.merge();
  EXPECT_TRUE(merger.overlapSummaries()[0].unheard_rule.at("a"));
}
