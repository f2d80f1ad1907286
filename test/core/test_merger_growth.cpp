// A grid map that grows by a few scans: GridModel::extend() and the Merger's re-read of only
// the vertices those scans can change.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "synthetic_radio.h"
#include "wifi_map_merge/core/merger.h"

using namespace wifi_map_merge;
using test::segment;

namespace
{
EngineOptions growthOptions(bool estimates)
{
  EngineOptions options;
  options.forest.trees = 40;
  // Without estimates a fresh merger reads the same ones (none) as the extended merge keeps.
  options.overlap.estimate_card_offset = estimates;
  options.overlap.ignore_new_access_points = estimates;
  return options;
}

/// Two grid maps; b's robot first surveyed x 30-44, then went on to x 44.5-52 (100 scans,
/// past access points the first survey never heard). A camera robot crosses both and beyond.
struct GrowingWorld
{
  GridWifiMap a, b_first, b_added;
  AppearanceMap camera;

  GrowingWorld()
  {
    // Access points up to x 150: the first survey hears those within 46 m, to x 90; the new
    // scans some beyond.
    test::SyntheticRadio radio(-5, 150, -5, 8, 5.0, 33);
    a = radio.gridMap("a", 0, 20, 0, 3);
    b_first = radio.gridMap("b", 30, 44, 0, 3);
    // 4 rows x 25 columns
    b_added = radio.gridMap("b", 44.5, 56.5, 0, 3);
    camera = radio.chain("cam", segment({2, 1.5}, {78, 1.5}, 160), 3.0);
  }
  GridWifiMap bWhole() const
  {
    GridWifiMap whole = b_first;
    whole.scans.insert(whole.scans.end(), b_added.scans.begin(), b_added.scans.end());
    return whole;
  }
};

const GrowingWorld& world()
{
  static const GrowingWorld w;
  return w;
}

std::unique_ptr<Merger> mergeOf(const std::vector<std::shared_ptr<const GridModel>>& models,
                                const EngineOptions& options)
{
  auto merger = std::make_unique<Merger>(options);
  for (const auto& model : models) merger->setGridModel(model);
  merger->addAppearanceMap(world().camera);
  merger->merge();
  return merger;
}
}  // namespace

// The extended model's signal indexes, access points and loudest readings are a full train's:
// the same neighbours and excess for any query; only the forest and calibration are the base's.
TEST(GridModelGrowth, ExtendedIndexesAnswerAsAFullTrainsDo)
{
  const GrowingWorld& w = world();
  const EngineOptions options = growthOptions(true);
  const auto base = GridModel::train(w.b_first, options);
  const auto grown = GridModel::extend(base, w.b_added.scans);
  const auto full = GridModel::train(w.bWhole(), options);
  ASSERT_TRUE(grown && grown->growth());
  EXPECT_EQ(grown->growth()->base.lock(), base);
  EXPECT_EQ(grown->growth()->base_scans, w.b_first.scans.size());
  EXPECT_EQ(grown->scans(), full->scans());
  EXPECT_EQ(grown->scansInForest(), w.b_first.scans.size());
  EXPECT_EQ(grown->accessPoints().names(), full->accessPoints().names());
  EXPECT_GT(grown->accessPoints().size(), base->accessPoints().size())
      << "the world must add access points, or their columns go untested";
  std::size_t louder = 0;
  for (const float loudest : grown->growth()->louder_than) louder += !std::isinf(loudest);
  EXPECT_GT(louder, 0u);
  FeatureOptions dbm;
  dbm.representation = Representation::kDbm;
  for (const AppearanceVertex& v : w.camera.vertices)
  {
    float outside = 0.0f, outside_full = 0.0f;
    const FeatureVector row =
        featureRow(v.readings, grown->accessPoints(), options.features, &outside);
    const FeatureVector row_full =
        featureRow(v.readings, full->accessPoints(), options.features, &outside_full);
    const Neighbours got = grown->nearest(row, outside, 8);
    const Neighbours expected = full->nearest(row_full, outside_full, 8);
    EXPECT_EQ(got.scans, expected.scans) << "vertex " << v.id;
    EXPECT_EQ(got.distances, expected.distances) << "vertex " << v.id;
    EXPECT_EQ(grown->nearestInDbm(featureRow(v.readings, grown->accessPoints(), dbm), 3).scans,
              full->nearestInDbm(featureRow(v.readings, full->accessPoints(), dbm), 3).scans);
    EXPECT_EQ(grown->excessStrength(v.readings, 0.0), full->excessStrength(v.readings, 0.0));
  }
  EXPECT_EQ(GridModel::extend(base, {}), nullptr);
  EXPECT_EQ(GridModel::extend(nullptr, w.b_added.scans), nullptr);
  EXPECT_EQ(GridModel::extend(GridModel::train(w.b_first, EngineOptions::paper()), w.b_added.scans),
            nullptr)
      << "the paper's one-class classifier must be trained again";
}

// Handing a merger the extended model re-reads only the vertices the new scans can change, and
// the merge is then the one a fresh merger gives with that model, to the last bit.
TEST(GridModelGrowth, AMergerReReadsOnlyWhatTheNewScansChange)
{
  const GrowingWorld& w = world();
  const EngineOptions options = growthOptions(false);
  const auto a = GridModel::train(w.a, options);
  const auto base = GridModel::train(w.b_first, options);
  const auto grown = GridModel::extend(base, w.b_added.scans);
  auto live = mergeOf({a, base}, options);
  const std::size_t before = live->stageTimes().evaluations;
  live->setGridModel(grown);
  live->merge();
  const std::size_t reread = live->stageTimes().evaluations - before;
  EXPECT_EQ(reread, live->stageTimes().grown_rereads);
  EXPECT_GT(reread, 0u);
  // Here every vertex within 46 m of an access point hears it: all but the western third
  // hear one the new scans brought or heard louder.
  EXPECT_LT(reread, w.camera.vertices.size() * 3 / 4) << "the west is far from the new scans";
  const auto fresh = mergeOf({a, grown}, options);
  const auto got = live->placements(), expected = fresh->placements();
  ASSERT_EQ(got.size(), expected.size());
  std::size_t in_added_area = 0;
  for (std::size_t i = 0; i < got.size(); ++i)
  {
    const std::string at = "vertex " + std::to_string(expected[i].id);
    EXPECT_EQ(got[i].grid_map, expected[i].grid_map) << at;
    EXPECT_EQ(got[i].overlap_confidence, expected[i].overlap_confidence) << at;
    EXPECT_EQ(got[i].position, expected[i].position) << at;
    in_added_area += got[i].grid_map == "b" && got[i].position.x() > 45.0;
  }
  EXPECT_GT(in_added_area, 5u) << "the new scans must bring vertices into the map";
  const auto rows = live->evidenceRows(), expected_rows = fresh->evidenceRows();
  ASSERT_EQ(rows.size(), expected_rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
  {
    EXPECT_EQ(rows[i].margin, expected_rows[i].margin)
        << "vertex " << rows[i].id << " in " << rows[i].grid_map;
    EXPECT_EQ(rows[i].parts.known_share, expected_rows[i].parts.known_share);
  }
}

// Against a full retrain on the whole log (new clusters, forest and calibration): the same
// decisions on at least 99 % of the vertices, the placements within 0.1 m on average (0.05 m
// here; two full trains whose forests differ only by their seed differ by 0.03 m).
TEST(GridModelGrowth, AnExtendedMergeAgreesWithAFullRetrain)
{
  const GrowingWorld& w = world();
  const EngineOptions options = growthOptions(true);
  const auto a = GridModel::train(w.a, options);
  auto live = mergeOf({a, GridModel::train(w.b_first, options)}, options);
  live->setGridModel(GridModel::extend(live->gridModel("b"), w.b_added.scans));
  live->merge();
  const auto retrained = mergeOf({a, GridModel::train(w.bWhole(), options)}, options);
  const auto got = live->placements(), expected = retrained->placements();
  ASSERT_EQ(got.size(), expected.size());
  std::size_t same = 0, both_placed = 0, in_added_area = 0;
  double moved = 0.0;
  for (std::size_t i = 0; i < got.size(); ++i)
  {
    same += got[i].grid_map == expected[i].grid_map;
    if (!got[i].placed() || got[i].grid_map != expected[i].grid_map) continue;
    ++both_placed;
    moved += (got[i].position - expected[i].position).norm();
    in_added_area += expected[i].grid_map == "b" && expected[i].position.x() > 45.0;
  }
  EXPECT_GE(static_cast<double>(same), 0.99 * static_cast<double>(got.size()));
  ASSERT_GT(both_placed, got.size() / 3);
  EXPECT_GT(in_added_area, 5u);
  // Without a density for the scans the forest never saw, the regression drew the vertices of
  // the new area back towards the old one: 0.35 m on average, 1.5 m at worst.
  EXPECT_LT(moved / static_cast<double>(both_placed), 0.1);
}
