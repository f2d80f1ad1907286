// The Merger when grid maps change under merged appearance maps: a grid map retrained, added
// or removed is evaluated again alone, and the result is the one a fresh Merger gives.
#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "synthetic_radio.h"
#include "wifi_map_merge/core/merger.h"

using namespace wifi_map_merge;
using test::segment;

namespace
{
EngineOptions fastOptions()
{
  EngineOptions options;
  options.forest.trees = 40;
  return options;
}

/// Three grid maps along a corridor, a partial first survey of the middle one, and a camera
/// robot (card 3 dB hotter) crossing all three and the gaps between them.
struct World
{
  std::shared_ptr<const GridModel> a, b_first, b, c;
  AppearanceMap camera;

  World()
  {
    test::SyntheticRadio radio(-5, 85, -5, 8, 5.0, 21);
    const EngineOptions options = fastOptions();
    a = GridModel::train(radio.gridMap("a", 0, 20, 0, 3), options);
    // The first survey of b: its western part, by a scanner that read 2 dB weaker, so that
    // the camera robot's card offset against b changes with the retraining.
    GridWifiMap first = radio.gridMap("b", 30, 42, 0, 3, 1.0);
    for (GridScan& scan : first.scans)
      for (WifiReading& reading : scan.readings) reading.rssi -= 2.0;
    b_first = GridModel::train(first, options);
    b = GridModel::train(radio.gridMap("b", 30, 50, 0, 3), options);
    c = GridModel::train(radio.gridMap("c", 60, 80, 0, 3), options);
    camera = radio.chain("cam", segment({2, 1.5}, {78, 1.5}, 120), 3.0);
  }

  /// Vertices [begin, end) and the chain edges that reach them from earlier vertices.
  void addBatch(Merger& merger, std::size_t begin, std::size_t end) const
  {
    const std::vector<AppearanceVertex> vertices(camera.vertices.begin() + begin,
                                                 camera.vertices.begin() + end);
    const std::vector<AppearanceEdge> edges(camera.edges.begin() + (begin ? begin - 1 : 0),
                                            camera.edges.begin() + (end - 1));
    merger.addVertices(camera.name, vertices, edges);
  }
  /// Every vertex in batches ending at each of `ends`, merged after each.
  void addInBatches(Merger& merger, const std::vector<std::size_t>& ends) const
  {
    std::size_t begin = 0;
    for (const std::size_t end : ends)
    {
      addBatch(merger, begin, end);
      merger.merge();
      begin = end;
    }
  }
};

const World& world()
{
  static const World w;
  return w;
}

std::unique_ptr<Merger> freshMerger(const std::vector<std::shared_ptr<const GridModel>>& models)
{
  auto merger = std::make_unique<Merger>(fastOptions());
  for (const auto& model : models) merger->setGridModel(model);
  merger->addAppearanceMap(world().camera);
  merger->merge();
  return merger;
}

void expectSameParts(const OverlapParts& got, const OverlapParts& expected, const std::string& at)
{
  EXPECT_EQ(got.distance, expected.distance) << at;
  EXPECT_EQ(got.excess, expected.excess) << at;
  EXPECT_EQ(got.deficit, expected.deficit) << at;
  EXPECT_EQ(got.dispersion, expected.dispersion) << at;
  EXPECT_EQ(got.known_share, expected.known_share) << at;
}

/// Exact equality of everything a Merger reports.
void expectSameResults(const Merger& got, const Merger& expected)
{
  ASSERT_EQ(got.gridMapNames(), expected.gridMapNames());
  const auto placements = got.placements(), expected_placements = expected.placements();
  ASSERT_EQ(placements.size(), expected_placements.size());
  std::size_t placed = 0;
  for (std::size_t i = 0; i < placements.size(); ++i)
  {
    const VertexPlacement &p = placements[i], &e = expected_placements[i];
    const std::string at = "vertex " + std::to_string(e.id);
    ASSERT_EQ(p.id, e.id);
    EXPECT_EQ(p.grid_map, e.grid_map) << at;
    EXPECT_EQ(p.overlap_confidence, e.overlap_confidence) << at;
    EXPECT_EQ(p.position, e.position) << at;
    EXPECT_EQ(p.position_sigma, e.position_sigma) << at;
    placed += e.placed();
  }
  EXPECT_GT(placed, placements.size() / 3) << "the world should put many vertices in maps";
  const auto summaries = got.overlapSummaries(), expected_summaries = expected.overlapSummaries();
  ASSERT_EQ(summaries.size(), expected_summaries.size());
  for (std::size_t i = 0; i < summaries.size(); ++i)
  {
    EXPECT_EQ(summaries[i].vertices_in, expected_summaries[i].vertices_in);
    EXPECT_EQ(summaries[i].vertices_outside, expected_summaries[i].vertices_outside);
    EXPECT_EQ(summaries[i].card_offset_db, expected_summaries[i].card_offset_db);
    EXPECT_EQ(summaries[i].distance_weight, expected_summaries[i].distance_weight);
    EXPECT_EQ(summaries[i].new_access_points, expected_summaries[i].new_access_points);
    EXPECT_EQ(summaries[i].mean_confidence, expected_summaries[i].mean_confidence);
  }
  const auto rows = got.evidenceRows(), expected_rows = expected.evidenceRows();
  ASSERT_EQ(rows.size(), expected_rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    const EvidenceRow &r = rows[i], &e = expected_rows[i];
    const std::string at = "vertex " + std::to_string(e.id) + " in " + e.grid_map;
    ASSERT_EQ(r.id, e.id);
    ASSERT_EQ(r.grid_map, e.grid_map);
    expectSameParts(r.parts, e.parts, at);
    EXPECT_EQ(r.margin, e.margin) << at;
    EXPECT_EQ(r.offset_db, e.offset_db) << at;
    EXPECT_EQ(r.label, e.label) << at;
    EXPECT_EQ(r.gap, e.gap) << at;
  }
}
}  // namespace

// The live merger's case: one of three grid maps retrained on a fuller survey. Its card offset,
// new access points and distance weight are read again and its column evaluated again; the
// other two columns stand. The answer is the fresh Merger's to the last bit.
TEST(MergerRetrain, ReplacingOneOfThreeGridMapsGivesTheFreshMerge)
{
  const World& w = world();
  Merger live(fastOptions());
  for (const auto& model : {w.a, w.b_first, w.c}) live.setGridModel(model);
  w.addInBatches(live, {60, 120});  // 120 >= 60 + 60 / 2: the estimates are read at 120
  const std::size_t before = live.stageTimes().evaluations;
  live.setGridModel(w.b);
  live.merge();
  EXPECT_EQ(live.stageTimes().evaluations - before, w.camera.vertices.size())
      << "one column, not every grid map, is evaluated again";
  EXPECT_EQ(live.gridModel("b"), w.b);
  expectSameResults(live, *freshMerger({w.a, w.b, w.c}));
  // The retrained survey must matter, or the comparison above proves nothing.
  EXPECT_NE(freshMerger({w.a, w.b_first, w.c})->overlapSummaries()[0].card_offset_db.at("b"),
            live.overlapSummaries()[0].card_offset_db.at("b"));
}

TEST(MergerRetrain, AGridMapAddedAfterTheVerticesGivesTheFreshMerge)
{
  const World& w = world();
  Merger live(fastOptions());
  live.setGridModel(w.a);
  live.setGridModel(w.b);
  w.addInBatches(live, {60, 120});
  const std::size_t before = live.stageTimes().evaluations;
  live.setGridModel(w.c);
  live.merge();
  EXPECT_EQ(live.stageTimes().evaluations - before, w.camera.vertices.size());
  expectSameResults(live, *freshMerger({w.a, w.b, w.c}));
}

// The maps after the removed one move down an index; the rest's evidence stands and the
// labels are decided again over everything.
TEST(MergerRetrain, RemovingAGridMapGivesTheFreshMerge)
{
  const World& w = world();
  Merger live(fastOptions());
  for (const auto& model : {w.a, w.b, w.c}) live.setGridModel(model);
  w.addInBatches(live, {60, 120});
  const std::size_t before = live.stageTimes().evaluations;
  live.removeGridMap("b");
  live.merge();
  EXPECT_EQ(live.stageTimes().evaluations, before) << "removing a map evaluates nothing";
  expectSameResults(live, *freshMerger({w.a, w.c}));
}

// Batches below the growth threshold (40 -> 55: estimates kept) and across it (55 -> 120:
// estimates read again; only the maps whose estimates changed are evaluated again), then a
// retrained grid map.
TEST(MergerRetrain, BatchesAcrossTheEstimateThresholdThenARetrainGiveTheFreshMerge)
{
  const World& w = world();
  Merger live(fastOptions());
  for (const auto& model : {w.a, w.b_first, w.c}) live.setGridModel(model);
  w.addInBatches(live, {40, 55});
  const std::size_t below = live.stageTimes().evaluations;
  EXPECT_EQ(below, 55u * 3) << "below the threshold every pair is evaluated once";
  w.addInBatches(live, {120});
  const std::size_t across = live.stageTimes().evaluations - below;
  EXPECT_GE(across, 65u * 3);
  EXPECT_LE(across, 65u * 3 + 55u * 3);
  EXPECT_EQ((across - 65u * 3) % 55u, 0u) << "old vertices are evaluated again by whole columns";
  live.setGridModel(w.b);
  live.merge();
  expectSameResults(live, *freshMerger({w.a, w.b, w.c}));
}

// The live merger's way: the retrained model evaluated against a snapshot away from the
// merger, then handed in with its column. Nothing is left to evaluate, and the answer is the
// fresh Merger's to the last bit.
TEST(MergerRetrain, AGridModelPreparedOnASnapshotGivesTheFreshMerge)
{
  const World& w = world();
  Merger live(fastOptions());
  for (const auto& model : {w.a, w.b_first, w.c}) live.setGridModel(model);
  w.addInBatches(live, {60, 120});
  PreparedGridModel prepared = Merger::prepareGridModel(w.b, live.snapshot(), fastOptions());
  live.setGridModel(std::move(prepared));
  const std::size_t before = live.stageTimes().evaluations;
  live.merge();
  EXPECT_EQ(live.stageTimes().evaluations, before) << "the column came evaluated";
  EXPECT_EQ(live.gridModel("b"), w.b);
  expectSameResults(live, *freshMerger({w.a, w.b, w.c}));
}

std::set<VertexId> placedIn(const Merger& merger, const std::string& grid_map)
{
  std::set<VertexId> ids;
  for (const VertexPlacement& p : merger.placements())
    if (p.grid_map == grid_map) ids.insert(p.id);
  return ids;
}

// The forest's mixture and the own estimate cost most of an evaluation and serve only
// placement: a vertex reads them in the grid map it is placed in, not in every one.
TEST(MergerRetrain, PlacementEvidenceIsReadOnlyWhereAVertexIsPlaced)
{
  const auto merger = freshMerger({world().a, world().b, world().c});
  std::size_t placed = 0;
  for (const VertexPlacement& p : merger->placements()) placed += !p.grid_map.empty();
  ASSERT_GT(placed, 0u);
  EXPECT_EQ(merger->stageTimes().placement_reads, placed);
  EXPECT_EQ(merger->stageTimes().evaluations, 3 * world().camera.vertices.size());
}

// A prepared model comes with the placement evidence of the vertices placed in its map
// before: the merger reads it only for those that move into the map with the new model.
TEST(MergerRetrain, APreparedModelBringsThePlacementEvidenceOfItsVertices)
{
  const World& w = world();
  Merger live(fastOptions());
  for (const auto& model : {w.a, w.b_first, w.c}) live.setGridModel(model);
  w.addInBatches(live, {60, 120});
  const std::set<VertexId> before = placedIn(live, "b");
  live.setGridModel(Merger::prepareGridModel(w.b, live.snapshot(), fastOptions()));
  const std::size_t reads = live.stageTimes().placement_reads;
  live.merge();
  const std::set<VertexId> after = placedIn(live, "b");
  std::size_t moved_in = 0;
  for (const VertexId id : after) moved_in += !before.count(id);
  ASSERT_GT(after.size(), moved_in) << "the retrained map keeps some of its vertices";
  EXPECT_EQ(live.stageTimes().placement_reads - reads, moved_in);
  expectSameResults(live, *freshMerger({w.a, w.b, w.c}));
}

// Vertices that arrive while the model is prepared, and one replaced meanwhile, are the only
// ones the merger evaluates against it when it comes in.
TEST(MergerRetrain, OnlyVerticesNewOrChangedSinceTheSnapshotAreEvaluated)
{
  const World& w = world();
  Merger live(fastOptions());
  for (const auto& model : {w.a, w.b_first, w.c}) live.setGridModel(model);
  w.addInBatches(live, {100});
  const std::vector<AppearanceSnapshot> snapshot = live.snapshot();
  w.addBatch(live, 100, 120);  // fewer than half again: no estimate is read again
  AppearanceVertex changed = w.camera.vertices[5];
  for (WifiReading& reading : changed.readings) reading.rssi -= 1.0;
  live.addVertices(w.camera.name, {changed}, {});
  live.merge();
  live.setGridModel(Merger::prepareGridModel(w.b, snapshot, fastOptions()));
  const std::size_t before = live.stageTimes().evaluations;
  live.merge();
  EXPECT_EQ(live.stageTimes().evaluations - before, 21u) << "20 new vertices and 1 changed";
  std::size_t in_b = 0;
  for (const EvidenceRow& row : live.evidenceRows()) in_b += row.grid_map == "b";
  EXPECT_EQ(in_b, w.camera.vertices.size());
}

// A live merger bounds the re-reads of grown estimates per merge: all three grid maps are due
// at 120 vertices, one is read, the others in the next merges, and the answer is then the
// unbounded merger's to the last bit.
TEST(MergerRetrain, GrowthRereadsBeyondTheBoundWaitForTheNextMergesAndGiveTheSameMerge)
{
  const World& w = world();
  Merger bounded(fastOptions()), unbounded(fastOptions());
  bounded.setGrowthRereadsPerMerge(1);
  for (const auto& model : {w.a, w.b_first, w.c})
  {
    bounded.setGridModel(model);
    unbounded.setGridModel(model);
  }
  w.addInBatches(bounded, {60, 120});  // 120 >= 60 + 60 / 2: every map's estimates are due
  w.addInBatches(unbounded, {60, 120});
  EXPECT_FALSE(unbounded.growthRereadsDue());
  EXPECT_TRUE(bounded.growthRereadsDue()) << "two of the three re-reads wait";
  bounded.merge();
  EXPECT_TRUE(bounded.growthRereadsDue()) << "one still waits";
  bounded.merge();
  EXPECT_FALSE(bounded.growthRereadsDue());
  expectSameResults(bounded, unbounded);
}

// A card-offset vote depends only on the vertex, the model and the pass's offset: the re-read
// of a grown map keeps the old vertices' votes (each estimate's first pass is at 0 dB) and
// reads fewer than a fresh Merger of the same vertices, with the same estimates to the bit.
TEST(MergerRetrain, AGrownMapsReReadKeepsTheOldVerticesCardOffsetVotes)
{
  const World& w = world();
  Merger live(fastOptions());
  for (const auto& model : {w.a, w.b_first, w.c}) live.setGridModel(model);
  w.addInBatches(live, {60});
  const std::size_t at_60 = live.stageTimes().offset_votes;
  w.addBatch(live, 60, 120);  // 120 >= 60 + 60 / 2: every map's estimates are read again
  live.merge();
  const auto fresh = freshMerger({w.a, w.b_first, w.c});
  EXPECT_LE(live.stageTimes().offset_votes - at_60, fresh->stageTimes().offset_votes - 3 * 60)
      << "the 60 old vertices' first-pass votes in each of the three maps are kept";
  expectSameResults(live, *fresh);
}

// A vertex replaced with other readings votes again: its kept votes go with its old readings.
TEST(MergerRetrain, AReplacedVertexReadsItsCardOffsetVotesAgain)
{
  const World& w = world();
  Merger live(fastOptions());
  for (const auto& model : {w.a, w.b_first, w.c}) live.setGridModel(model);
  w.addInBatches(live, {60});
  AppearanceMap louder = w.camera;
  std::vector<AppearanceVertex> replaced(louder.vertices.begin(), louder.vertices.begin() + 60);
  for (AppearanceVertex& vertex : replaced)
    for (WifiReading& reading : vertex.readings) reading.rssi += 4.0;
  std::copy(replaced.begin(), replaced.end(), louder.vertices.begin());
  live.addVertices(w.camera.name, replaced, {});
  w.addBatch(live, 60, 120);
  live.merge();
  Merger fresh(fastOptions());
  for (const auto& model : {w.a, w.b_first, w.c}) fresh.setGridModel(model);
  fresh.addAppearanceMap(louder);
  fresh.merge();
  expectSameResults(live, fresh);
}

// A snapshot shares the merger's vertices instead of copying their readings; a vertex replaced
// after it is a new one, and the snapshot's stays as it was.
TEST(MergerRetrain, ASnapshotSharesTheVerticesAndKeepsThoseReplacedSinceAsTheyWere)
{
  const World& w = world();
  Merger live(fastOptions());
  live.setGridModel(w.a);
  w.addInBatches(live, {60});
  const std::vector<AppearanceSnapshot> first = live.snapshot(), second = live.snapshot();
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(first[0].vertices.size(), 60u);
  for (std::size_t v = 0; v < 60; ++v)
    EXPECT_EQ(first[0].vertices[v], second[0].vertices[v]) << "vertex " << v << " copied";
  AppearanceVertex changed = w.camera.vertices[5];
  for (WifiReading& reading : changed.readings) reading.rssi -= 1.0;
  live.addVertices(w.camera.name, {changed}, {});
  const std::vector<AppearanceSnapshot> third = live.snapshot();
  EXPECT_EQ(third[0].vertices[4], first[0].vertices[4]);
  ASSERT_NE(third[0].vertices[5], first[0].vertices[5]);
  EXPECT_EQ(first[0].vertices[5]->readings[0].rssi, w.camera.vertices[5].readings[0].rssi);
  EXPECT_EQ(third[0].vertices[5]->readings[0].rssi, changed.readings[0].rssi);
}

// A prepared model brings the card-offset votes its snapshot's vertices cast against it: the
// next re-read of the grown map keeps them, as it keeps those of a model read on the merger.
TEST(MergerRetrain, APreparedModelBringsItsCardOffsetVotes)
{
  const World& w = world();
  Merger prepared(fastOptions()), plain(fastOptions());
  for (Merger* live : {&prepared, &plain})
  {
    for (const auto& model : {w.a, w.b_first, w.c}) live->setGridModel(model);
    w.addInBatches(*live, {60});
  }
  prepared.setGridModel(Merger::prepareGridModel(w.b, prepared.snapshot(), fastOptions()));
  plain.setGridModel(w.b);
  std::vector<std::size_t> reread;  // votes read by the re-read at 120 vertices
  for (Merger* live : {&prepared, &plain})
  {
    live->merge();
    const std::size_t at_60 = live->stageTimes().offset_votes;
    w.addBatch(*live, 60, 120);
    live->merge();
    reread.push_back(live->stageTimes().offset_votes - at_60);
  }
  EXPECT_EQ(reread[0], reread[1]);
  expectSameResults(prepared, *freshMerger({w.a, w.b, w.c}));
}
