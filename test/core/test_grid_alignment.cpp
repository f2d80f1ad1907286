// Grid-to-grid alignment through WiFi (core/grid_alignment.h), on the synthetic radio, whose
// true frames are known: overlapping maps recover the transform, disjoint ones get none.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>

#include "../test_support.h"
#include "synthetic_radio.h"
#include "wifi_map_merge/core/alignment_evaluation.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/grid_alignment.h"

namespace wifi_map_merge
{
namespace
{
/// The radio's world frame is the parent's; `pose` is the true pose of the map's frame in it.
GridWifiMap inFrame(GridWifiMap map, const Pose2D& pose)
{
  const Pose2D to_map = inverse(pose);
  for (GridScan& scan : map.scans) scan.position = to_map.apply(scan.position);
  return map;
}

void expectNear(const Pose2D& estimate, const Pose2D& truth, double metres, double radians)
{
  EXPECT_NEAR(estimate.x, truth.x, metres);
  EXPECT_NEAR(estimate.y, truth.y, metres);
  EXPECT_NEAR(wrapAngle(estimate.yaw - truth.yaw), 0.0, radians);
}

TEST(Pose2D, ComposeInverseAndRelativeAreConsistent)
{
  const Pose2D a{1.0, 2.0, 0.5}, b{-3.0, 0.5, -2.0};
  expectNear(compose(a, inverse(a)), Pose2D{}, 1e-12, 1e-12);
  expectNear(compose(a, relative(a, b)), b, 1e-12, 1e-12);
  const Eigen::Vector2d p(0.3, -0.7);
  EXPECT_TRUE(compose(a, b).apply(p).isApprox(a.apply(b.apply(p))));
}

TEST(GridAlignment, OverlappingMapsRecoverTheTrueTransform)
{
  test::SyntheticRadio radio(0.0, 40.0, 0.0, 16.0, 8.0, 7);
  const Pose2D truth{12.0, -5.0, 2.1};
  const GridWifiMap a = radio.gridMap("a", 0.0, 26.0, 0.0, 16.0);
  const GridWifiMap b = inFrame(radio.gridMap("b", 14.0, 40.0, 0.0, 16.0), truth);
  for (const bool engine : {true, false})
  {
    GridAlignmentOptions options;
    options.engine_correspondences = engine;
    const PairAlignment pair = alignPair(a, b, options);
    ASSERT_TRUE(pair.aligned) << (engine ? "engine: " : "signal: ") << pair.reason;
    // WiFi alone locates a scan to about a metre; the fit over many scans does better.
    expectNear(pair.pose, truth, 1.0, 0.05);
    EXPECT_GT(pair.confidence, 0.5);
    EXPECT_GT(pair.covariance(0, 0), 0.0);
  }
}

TEST(GridAlignment, DisjointMapsHaveNoCommonGround)
{
  test::SyntheticRadio radio(0.0, 60.0, 0.0, 16.0, 8.0, 11);
  const GridWifiMap a = radio.gridMap("a", 0.0, 16.0, 0.0, 16.0);
  const GridWifiMap b = inFrame(radio.gridMap("b", 44.0, 60.0, 0.0, 16.0), {3.0, 4.0, 1.0});
  const PairAlignment pair = alignPair(a, b, GridAlignmentOptions{});
  EXPECT_FALSE(pair.aligned);
  EXPECT_EQ(pair.reason.rfind("no common ground", 0), 0u) << pair.reason;
  const std::vector<MapTransform> rows = alignGridMaps({a, b}, GridAlignmentOptions{});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].map, "b");
  EXPECT_FALSE(rows[0].aligned());
}

/// A survey as the real databases hold one: reference points `spacing` metres apart, three
/// records at each.
GridWifiMap survey(test::SyntheticRadio& radio, const std::string& name, double x0, double x1,
                   double y0, double y1, double spacing)
{
  GridWifiMap map;
  map.name = name;
  for (double y = y0; y <= y1 + 1e-9; y += spacing)
    for (double x = x0; x <= x1 + 1e-9; x += spacing)
      for (int record = 0; record < 3; ++record)
        map.scans.push_back({static_cast<double>(map.scans.size()), Eigen::Vector2d(x, y),
                             radio.scan(Eigen::Vector2d(x, y))});
  return map;
}

TEST(GridAlignment, ASurveyOfPointsFiveMetresApartStillPutsScansTogether)
{
  // Nothing of either survey lies within consistency_distance (1.5 m) of the other's points:
  // the signal check compares scans one spacing apart instead of finding none to compare.
  test::SyntheticRadio radio(0.0, 60.0, 0.0, 30.0, 10.0, 3);
  const Pose2D truth{-6.0, 4.0, 0.4};
  const GridWifiMap a = survey(radio, "a", 0.0, 40.0, 0.0, 30.0, 5.0);
  const GridWifiMap b = inFrame(survey(radio, "b", 17.5, 57.5, 2.5, 27.5, 5.0), truth);
  const PairAlignment pair = alignPair(a, b, GridAlignmentOptions{});
  ASSERT_GT(pair.predicted_overlap, 0u) << pair.reason;
  EXPECT_GT(pair.signal_agreement, 0.5);
  ASSERT_TRUE(pair.aligned) << pair.reason;
  expectNear(pair.pose, truth, 2.5, 0.1);
}

// Two surveys of the same reference points in a band, on a radio whose access points lie far
// apart (WiFi positions off by metres, so the data's inlier distance is wide): the scans beyond
// the band match the other survey's edge and, counted at the wide distance, pull the fit;
// the consensus at min_inlier_distance and the narrowed fit keep the exact matches.
TEST(GridAlignment, SharedReferencePointsOutvoteTheMatchesOfScansBeyondTheCommonGround)
{
  test::SyntheticRadio radio(0.0, 70.0, 0.0, 24.0, 24.0, 5);
  const Pose2D truth{8.0, -3.0, 0.7};
  const GridWifiMap a = survey(radio, "a", 0.0, 40.0, 0.0, 20.0, 2.0);
  const GridWifiMap b = inFrame(survey(radio, "b", 26.0, 66.0, 0.0, 20.0, 2.0), truth);
  const PairAlignment pair = alignPair(a, b, GridAlignmentOptions{});
  ASSERT_TRUE(pair.aligned) << pair.reason;
  EXPECT_GT(pair.inlier_distance, 3.0);  // the case this is about
  GridAlignmentOptions coarse;           // the inlier distance of the data throughout
  coarse.fine_inlier_distance = 0.0;
  coarse.min_inlier_distance = coarse.max_inlier_distance;
  coarse.inlier_distance = pair.inlier_distance;
  const PairAlignment wide = alignPair(a, b, coarse);
  const Eigen::Vector2d corner = b.scans.front().position;
  const auto error = [&](const Pose2D& pose)
  { return (pose.apply(corner) - truth.apply(corner)).norm(); };
  EXPECT_LT(error(pair.pose), 0.5);                     // 0.11 m here
  EXPECT_LT(error(pair.pose), 0.5 * error(wide.pose));  // 0.32 m
}

// A map of more than max_scans scans is aligned on every k-th of them, from its first, k the
// least that keeps at most max_scans; smaller maps and max_scans 0 keep all of them.
TEST(GridAlignment, AMapOfMoreThanMaxScansIsAlignedOnEveryKthScan)
{
  GridWifiMap map;
  map.name = "m";
  for (int i = 0; i < 10; ++i)
    map.scans.push_back({static_cast<double>(i), Eigen::Vector2d(i, 0.0), {}});
  const auto stamps = [](const GridWifiMap& m)
  {
    std::vector<double> out;
    for (const GridScan& s : m.scans) out.push_back(s.stamp);
    return out;
  };
  EXPECT_EQ(alignmentStride(10, 4), 3u);
  EXPECT_EQ(stamps(alignmentSample(map, 4)), (std::vector<double>{0, 3, 6, 9}));
  EXPECT_EQ(stamps(alignmentSample(map, 5)), (std::vector<double>{0, 2, 4, 6, 8}));
  EXPECT_EQ(alignmentSample(map, 5).name, "m");
  EXPECT_EQ(alignmentSample(map, 10).scans.size(), 10u);
  EXPECT_EQ(alignmentSample(map, 0).scans.size(), 10u);
}

// Two overlapping maps aligned on samples of a third of their scans still find the transform.
TEST(GridAlignment, MapsAlignedOnTheirSamplesRecoverTheTrueTransform)
{
  test::SyntheticRadio radio(0.0, 40.0, 0.0, 16.0, 8.0, 7);
  const Pose2D truth{12.0, -5.0, 2.1};
  const GridWifiMap a = radio.gridMap("a", 0.0, 26.0, 0.0, 16.0);
  const GridWifiMap b = inFrame(radio.gridMap("b", 14.0, 40.0, 0.0, 16.0), truth);
  GridAlignmentOptions options;
  options.max_scans = a.scans.size() / 3;
  std::vector<PairAlignment> pairs;
  const std::vector<MapTransform> rows = alignGridMaps({a, b}, options, "a", nullptr, &pairs);
  ASSERT_EQ(pairs.size(), 1u);
  const std::size_t whole = alignPair(a, b, GridAlignmentOptions{}).correspondences;
  EXPECT_LT(pairs[0].correspondences, whole / 2) << "aligned on the whole maps";
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_TRUE(rows[0].aligned()) << pairs[0].reason;
  expectNear(rows[0].pose, truth, 1.0, 0.05);
}

TEST(GridAlignment, ChainOfThreeMapsReachesTheRootThroughTheMiddleOne)
{
  test::SyntheticRadio radio(0.0, 48.0, 0.0, 16.0, 8.0, 5);
  const Pose2D pose_b{5.0, 1.0, 0.7}, pose_c{-4.0, 9.0, -2.5};
  const GridWifiMap a = radio.gridMap("a", 0.0, 20.0, 0.0, 16.0);
  const GridWifiMap b = inFrame(radio.gridMap("b", 12.0, 36.0, 0.0, 16.0), pose_b);
  const GridWifiMap c = inFrame(radio.gridMap("c", 28.0, 48.0, 0.0, 16.0), pose_c);
  std::vector<PairAlignment> pairs;
  const std::vector<MapTransform> rows =
      alignGridMaps({c, a, b}, GridAlignmentOptions{}, "", nullptr, &pairs);
  ASSERT_EQ(pairs.size(), 3u);
  ASSERT_EQ(rows.size(), 2u);
  for (const MapTransform& row : rows) EXPECT_TRUE(row.aligned()) << row.map;
  const auto poses = posesInRoot(rows, "a");
  ASSERT_EQ(poses.count("c"), 1u);
  expectNear(poses.at("b"), pose_b, 1.0, 0.05);
  expectNear(poses.at("c"), pose_c, 1.5, 0.08);
}

TEST(GridAlignment, RefinementIsAppliedAlongTheTree)
{
  test::SyntheticRadio radio(0.0, 40.0, 0.0, 16.0, 8.0, 7);
  const Pose2D truth{2.0, 3.0, 0.3};
  const GridWifiMap a = radio.gridMap("a", 0.0, 26.0, 0.0, 16.0);
  const GridWifiMap b = inFrame(radio.gridMap("b", 14.0, 40.0, 0.0, 16.0), truth);
  std::atomic<int> calls{0};
  const GridRefinement exact = [&](const std::string& parent, const std::string& map, const Pose2D&)
  {
    ++calls;
    EXPECT_EQ(parent, "a");
    EXPECT_EQ(map, "b");
    return std::optional<GridMatch>(GridMatch{truth, 0.9});
  };
  const std::vector<MapTransform> rows = alignGridMaps({a, b}, GridAlignmentOptions{}, "a", exact);
  EXPECT_EQ(calls, 1);
  ASSERT_TRUE(rows.at(0).aligned());
  expectNear(rows[0].pose, truth, 1e-12, 1e-12);
}

TEST(GridAlignment, SharedPlaceTooSmallForAHeadingTakesTheGridsBestHeading)
{
  // The maps share one spot, about (20, 7): b's three rows of scans start where a's end.
  test::SyntheticRadio radio(0.0, 40.0, 0.0, 16.0, 8.0, 3);
  const Pose2D truth{4.0, -6.0, 1.2};
  const GridWifiMap a = radio.gridMap("a", 0.0, 20.0, 0.0, 16.0);
  const GridWifiMap b = inFrame(radio.gridMap("b", 20.0, 40.0, 6.0, 8.0), truth);
  GridAlignmentOptions options;
  options.min_inliers = 4;
  options.min_place_matches = 4;  // the 10 matches at the spot are enough
  // A grid score that peaks at the true heading and is flat elsewhere: the search must pick it
  // from the candidates, and the refusal must follow when the peak is not clear.
  for (const double peak : {0.8, 0.25})
  {
    const GridRefinement grids = [&](const std::string&, const std::string&, const Pose2D& start)
    {
      const bool near_truth = std::abs(wrapAngle(start.yaw - truth.yaw)) < M_PI / 12.0;
      return std::optional<GridMatch>(
          GridMatch{near_truth ? truth : start, near_truth ? peak : 0.2});
    };
    const PairAlignment pair = alignPair(a, b, options, grids);
    EXPECT_LT(pair.inliers, options.min_inliers) << "RANSAC found a heading: not the case tested";
    if (peak > 0.5)
    {
      ASSERT_TRUE(pair.aligned) << pair.reason;
      expectNear(pair.pose, truth, 1e-9, 1e-9);
    }
    else
      EXPECT_FALSE(pair.aligned) << "a flat grid score must not give a heading";
  }
}

// The same spot: RANSAC's min_inliers (12) is not what decides whether the headings are tried
// there, min_place_matches is (here 3, fewer matches than there are).
TEST(GridAlignment, AFewMatchesAtTheSharedPlaceAreEnoughToTryTheHeadingsWhenAllowed)
{
  test::SyntheticRadio radio(0.0, 40.0, 0.0, 16.0, 8.0, 3);
  const Pose2D truth{4.0, -6.0, 1.2};
  const GridWifiMap a = radio.gridMap("a", 0.0, 20.0, 0.0, 16.0);
  const GridWifiMap b = inFrame(radio.gridMap("b", 20.0, 40.0, 6.0, 8.0), truth);
  const GridRefinement grids = [&](const std::string&, const std::string&, const Pose2D& start)
  {
    const bool near_truth = std::abs(wrapAngle(start.yaw - truth.yaw)) < M_PI / 12.0;
    return std::optional<GridMatch>(GridMatch{near_truth ? truth : start, near_truth ? 0.8 : 0.2});
  };
  GridAlignmentOptions options;
  options.min_place_matches = 3;
  const PairAlignment pair = alignPair(a, b, options, grids);
  ASSERT_LT(pair.inliers, options.min_inliers) << "RANSAC found a heading: not the case tested";
  ASSERT_GE(pair.correspondences, options.min_place_matches);
  ASSERT_TRUE(pair.aligned) << pair.reason;
  expectNear(pair.pose, truth, 1e-9, 1e-9);
  options.min_place_matches = pair.correspondences + 1;  // more than there are
  const PairAlignment refused = alignPair(a, b, options, grids);
  EXPECT_FALSE(refused.aligned);
  EXPECT_EQ(refused.reason.rfind("no common ground", 0), 0u) << refused.reason;
}

// Maps that share one corridor: the WiFi fit finds the pose and the grids confirm it, but the
// matches lie along one line, so headings are tried on the grids too. One that slides 2 m
// down the corridor to a pose the grids match less well must not replace the confirmed one.
TEST(GridAlignment, AConfirmedEstimateAlongACorridorStandsAgainstAWorseMatchElsewhere)
{
  test::SyntheticRadio radio(0.0, 40.0, 0.0, 16.0, 8.0, 5);
  const Pose2D truth{3.0, 1.0, 0.4};
  const GridWifiMap a = radio.gridMap("a", 0.0, 24.0, 7.0, 7.0, 0.25);
  const GridWifiMap b = inFrame(radio.gridMap("b", 8.0, 40.0, 7.0, 7.0, 0.25), truth);
  const Pose2D slid = compose(Pose2D{2.0, 0.0, 0.0}, truth);  // 2 m down the corridor (x)
  for (const bool confirmed_first : {true, false})
  {
    std::atomic<int> calls{0};  // the headings are tried on several threads at once
    const GridRefinement grids = [&](const std::string&, const std::string&, const Pose2D& start)
    {
      if (calls++ == 0)  // the WiFi estimate, tried first and alone
        return std::optional<GridMatch>(GridMatch{truth, confirmed_first ? 1.0 : 0.3});
      const bool near_truth = std::abs(wrapAngle(start.yaw - truth.yaw)) < M_PI / 12.0;
      return std::optional<GridMatch>(
          GridMatch{near_truth ? slid : start, near_truth ? 0.95 : 0.1});
    };
    const PairAlignment pair = alignPair(a, b, GridAlignmentOptions{}, grids);
    EXPECT_GT(calls, 1) << "no heading was tried on the grids: not the case tested";
    ASSERT_TRUE(pair.aligned) << pair.reason;
    // Grids that contradict the WiFi estimate (0.3) leave the heading search's pose standing.
    expectNear(pair.pose, confirmed_first ? truth : slid, 1e-9, 1e-9);
  }
}

TEST(TransformsCsv, RoundTripAndBadInputNamesTheLine)
{
  test::TempDir dir("transforms");
  const std::string path = dir.str() + "/transforms.csv";
  MapTransform b{"b", "a", {3.2, -1.05, 1.5708}, 0.97, Eigen::Matrix3d::Identity() * 0.01};
  MapTransform c{"c", "", {}, 0.0, Eigen::Matrix3d::Zero()};
  writeTransformsCsv({b, c}, path);
  const auto back = readTransformsCsv(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].parent, "a");
  expectNear(back[0].pose, b.pose, 1e-4, 1e-6);
  EXPECT_NEAR(back[0].covariance(1, 1), 0.01, 1e-9);
  EXPECT_FALSE(back[1].aligned());

  std::ofstream(path) << "map,parent,x,y,yaw,confidence\nb,a,1,2,0.5,0.9\nb,a,1,2,0.5,0.9\n";
  try
  {
    readTransformsCsv(path);
    FAIL() << "a map listed twice was accepted";
  }
  catch (const InputError& error)
  {
    EXPECT_EQ(error.line(), 3u);
    EXPECT_NE(std::string(error.what()).find("listed twice"), std::string::npos);
  }
  std::ofstream(path) << "map,parent,x,y,yaw,confidence\nb,a,1,2,north,0.9\n";
  EXPECT_THROW(readTransformsCsv(path), InputError);
}

TEST(AlignmentEvaluation, ErrorIsTheDisplacementOfTheMapsOwnScans)
{
  // World -> map transforms: a is the world frame, b's frame is the world turned by 90 degrees.
  const std::map<std::string, Pose2D> world_to_map = {{"a", {}},
                                                      {"b", inverse(Pose2D{10.0, 0.0, M_PI / 2})}};
  expectNear(trueRelativePose(world_to_map, "a", "b"), Pose2D{10.0, 0.0, M_PI / 2}, 1e-12, 1e-12);
  GridWifiMap b;
  b.name = "b";
  for (const double x : {-1.0, 1.0}) b.scans.push_back({0.0, Eigen::Vector2d(x + 5.0, 0.0), {}});
  // Shifted by one metre and turned by one degree about the origin of b's frame.
  const MapTransform estimate{
      "b", "a", {11.0, 0.0, M_PI / 2 + M_PI / 180.0}, 0.9, Eigen::Matrix3d::Zero()};
  const auto rows = evaluateTransforms({estimate}, world_to_map, {b});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0].rotation_error_deg, 1.0, 1e-9);
  // The scans' centroid (5, 0) moves by the shift plus 5 m x 1 degree sideways.
  EXPECT_NEAR(rows[0].translation_error,
              std::hypot(1.0 - 5.0 * std::sin(M_PI / 180.0), 5.0 * (1.0 - std::cos(M_PI / 180.0))),
              1e-9);
}

}  // namespace
}  // namespace wifi_map_merge
