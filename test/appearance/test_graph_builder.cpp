// The appearance graph: edges along a sequence, none between unrelated scenes, candidate
// selection against brute force, WiFi of each vertex, bad input, and the saved folder.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "wifi_map_merge/appearance/graph_builder.h"
#include "wifi_map_merge/appearance/synthetic_scenes.h"
#include "wifi_map_merge/core/dataset_io.h"

namespace app = wifi_map_merge::appearance;
namespace fs = std::filesystem;
using wifi_map_merge::AppearanceEdge;
using wifi_map_merge::VertexId;

namespace
{
using EdgeSet = std::map<std::pair<VertexId, VertexId>, double>;

EdgeSet edgesOf(const wifi_map_merge::AppearanceMap& map)
{
  EdgeSet edges;
  for (const AppearanceEdge& edge : map.edges)
    edges[{std::min(edge.source, edge.target), std::max(edge.source, edge.target)}] = edge.weight;
  return edges;
}

app::AppearanceOptions smallParameters()
{
  app::AppearanceOptions parameters;
  parameters.vocabulary.training_images = 8;
  parameters.image_format = "png";
  return parameters;
}

/// Frames 0-9: world 21 left to right; frames 10-19: world 22.
std::vector<cv::Mat> twoScenes()
{
  std::vector<cv::Mat> frames = app::SyntheticWorld(21).sequence(10, 40.0, 100.0);
  for (cv::Mat& frame : app::SyntheticWorld(22).sequence(10, 40.0, 100.0, 50))
    frames.push_back(frame);
  return frames;
}

app::WifiScanSample scanAt(double stamp, double rssi)
{
  return app::WifiScanSample{stamp, {{"a4:2b:8c:01:02:03", rssi}, {"a4:2b:8c:01:02:04", -80}}};
}
}  // namespace

TEST(AppearanceGraphBuilder, ConsecutiveKeyframesAreJoinedUnrelatedScenesAreNot)
{
  app::AppearanceGraphBuilder builder(smallParameters());
  const std::vector<cv::Mat> frames = twoScenes();
  for (std::size_t i = 0; i < frames.size(); ++i)
  {
    builder.addWifiScan(scanAt(i - 0.1, -50.0 - i));
    EXPECT_EQ(builder.addImage(static_cast<double>(i), frames[i]), i);
  }
  builder.finish();
  const auto map = builder.map("test");
  ASSERT_EQ(map.vertices.size(), frames.size());
  const EdgeSet edges = edgesOf(map);
  for (VertexId i = 0; i + 1 < frames.size(); ++i)
  {
    if (i == 9) continue;  // the change of scene
    ASSERT_TRUE(edges.count({i, i + 1})) << "no edge " << i << "-" << i + 1;
    EXPECT_GE(edges.at({i, i + 1}), 20.0);
  }
  for (const auto& [ends, weight] : edges)
    EXPECT_EQ(ends.first < 10, ends.second < 10)
        << "edge " << ends.first << "-" << ends.second << " joins two scenes, weight " << weight;
  EXPECT_TRUE(builder.statistics().vocabulary_trained);
}

TEST(AppearanceGraphBuilder, CandidateSelectionFindsTheStrongEdgesOfBruteForce)
{
  // 20 frames of one world, 10 of another, then 12 frames revisiting the first world half a
  // step aside: loop closures far back in time that only the vocabulary can propose.
  const app::SyntheticWorld first(31), second(32);
  std::vector<cv::Mat> frames = first.sequence(20, 50.0, 0.0, 1);
  for (cv::Mat& frame : second.sequence(10, 50.0, 0.0, 100)) frames.push_back(frame);
  for (cv::Mat& frame : first.sequence(12, 50.0, 25.0, 200)) frames.push_back(frame);

  app::AppearanceOptions brute = smallParameters();
  brute.selection = app::CandidateSelection::kBruteForce;
  app::AppearanceOptions vocabulary = smallParameters();
  vocabulary.candidates = 8;
  vocabulary.recent_candidates = 0;  // the index alone must find the loop closures
  app::AppearanceGraphBuilder reference(brute), fast(vocabulary);
  for (std::size_t i = 0; i < frames.size(); ++i)
  {
    reference.addImage(static_cast<double>(i), frames[i]);
    fast.addImage(static_cast<double>(i), frames[i]);
  }
  reference.finish();
  fast.finish();
  const EdgeSet truth = edgesOf(reference.map("a"));
  const EdgeSet found = edgesOf(fast.map("a"));

  for (double level : {20.0, 60.0, 100.0, 150.0, 200.0})
  {
    std::size_t n = 0, r = 0;
    for (const auto& [ends, weight] : truth)
      if (weight >= level)
      {
        ++n;
        r += found.count(ends);
      }
    std::cerr << "level " << level << ": " << r << " of " << n << "\n";
  }
  std::size_t strong = 0, recalled = 0, loop_closures = 0;
  for (const auto& [ends, weight] : truth)
  {
    if (weight < 60.0) continue;
    ++strong;
    if (ends.second >= 30 && ends.first < 20) ++loop_closures;
    if (found.count(ends))
    {
      ++recalled;
      EXPECT_EQ(found.at(ends), weight);  // same verification, same weight
    }
  }
  EXPECT_GE(loop_closures, 10u) << "the sequence should have strong loop closures";
  EXPECT_GE(recalled, strong * 9 / 10) << recalled << " of " << strong << " strong edges";
  for (const auto& [ends, weight] : found) EXPECT_TRUE(truth.count(ends));
  EXPECT_LT(fast.statistics().verifications, reference.statistics().verifications / 2);
}

TEST(AppearanceGraphBuilder, EachVertexGetsTheNearestScanAndTheCallbackSeesItsEdges)
{
  app::AppearanceGraphBuilder builder(smallParameters());
  std::vector<app::NewVertex> seen;
  builder.setVertexCallback([&seen](const app::NewVertex& vertex) { seen.push_back(vertex); });
  const auto frames = app::SyntheticWorld(41).sequence(4, 40.0);
  builder.addWifiScan(scanAt(0.0, -40));
  builder.addImage(0.2, frames[0]);
  EXPECT_TRUE(seen.empty());  // a nearer scan may still come
  builder.addWifiScan(scanAt(1.0, -41));
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_DOUBLE_EQ(seen[0].vertex.readings.at(0).rssi, -40);
  builder.addImage(1.9, frames[1]);
  builder.addImage(2.1, frames[2]);
  builder.addWifiScan(scanAt(2.0, -42));
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[1].vertex.id, 1u);
  EXPECT_DOUBLE_EQ(seen[1].vertex.readings.at(0).rssi, -42);
  ASSERT_EQ(seen[1].edges.size(), 1u);
  EXPECT_EQ(seen[1].edges[0].source, 0u);
  EXPECT_EQ(seen[1].edges[0].target, 1u);
  builder.addWifiScan(scanAt(5.0, -45));  // 2.1: 0.1 s after the scan at 2.0
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_DOUBLE_EQ(seen[2].vertex.readings.at(0).rssi, -42);
  EXPECT_EQ(builder.map("a").vertices.size(), 3u);
  builder.addImage(6.0, frames[3]);
  EXPECT_EQ(builder.map("a").vertices.size(), 3u);  // vertex 3 waits for a later scan
  builder.finish();
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_DOUBLE_EQ(seen[3].vertex.readings.at(0).rssi, -45);
  EXPECT_TRUE(seen[3].wifi_within_gap);
}

TEST(AppearanceGraphBuilder, BadInputIsRejectedAndChangesNothing)
{
  app::AppearanceGraphBuilder builder(smallParameters());
  const auto frames = app::SyntheticWorld(51).sequence(3, 40.0);
  builder.addWifiScan(scanAt(0.5, -50));
  builder.addImage(1.0, frames[0]);
  builder.addWifiScan(scanAt(1.5, -51));
  const app::BuilderStatistics before = builder.statistics();

  auto expectRejected = [&](auto call, const std::string& words)
  {
    try
    {
      call();
      ADD_FAILURE() << "accepted input that should fail with '" << words << "'";
    }
    catch (const app::AppearanceInputError& error)
    {
      EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
    }
    const app::BuilderStatistics after = builder.statistics();
    EXPECT_EQ(after.images, before.images);
    EXPECT_EQ(after.settled, before.settled);
    EXPECT_EQ(after.edges, before.edges);
  };
  expectRejected([&] { builder.addImage(2.0, cv::Mat()); }, "empty image");
  expectRejected([&] { builder.addImage(2.0, cv::Mat(240, 320, CV_32FC1, cv::Scalar(0.5))); },
                 "unsupported pixel type");
  expectRejected([&] { builder.addImage(2.0, cv::Mat(240, 320, CV_16UC1, cv::Scalar(1000))); },
                 "unsupported pixel type");
  expectRejected([&] { builder.addImage(2.0, cv::Mat(240, 320, CV_8UC2, cv::Scalar(0))); },
                 "unsupported pixel type");
  expectRejected([&] { builder.addImage(0.5, frames[1]); }, "time going backwards");
  expectRejected([&] { builder.addImage(NAN, frames[1]); }, "not a finite number");
  expectRejected([&] { builder.addWifiScan(scanAt(1.2, -50)); }, "time going backwards");
  expectRejected([&] { builder.addWifiScan(scanAt(3.0, NAN)); }, "rssi");
  expectRejected([&] { builder.addWifiScan(app::WifiScanSample{3.0, {{"a4:2b", -50}}}); }, "bssid");

  // Nothing was corrupted: the next good inputs carry on where the good ones stopped.
  EXPECT_EQ(builder.addImage(2.0, frames[1]), 1u);
  builder.addWifiScan(scanAt(2.3, -52));
  const auto map = builder.map("a");
  ASSERT_EQ(map.vertices.size(), 2u);
  EXPECT_DOUBLE_EQ(map.vertices[1].readings.at(0).rssi, -52);
  EXPECT_EQ(edgesOf(map).count({0, 1}), 1u);
}

TEST(AppearanceGraphBuilder, InvalidParametersNameTheParameter)
{
  app::AppearanceOptions parameters;
  parameters.similarity_threshold = 0;
  try
  {
    app::AppearanceGraphBuilder builder(parameters);
    FAIL() << "threshold 0 accepted";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("similarity_threshold"), std::string::npos);
  }
  parameters = {};
  parameters.image_format = "bmp";
  EXPECT_THROW(app::AppearanceGraphBuilder{parameters}, std::invalid_argument);
  parameters = {};
  parameters.vocabulary.branching = 1;
  EXPECT_THROW(app::AppearanceGraphBuilder{parameters}, std::invalid_argument);
  parameters = {};
  parameters.candidates = 10;
  parameters.max_candidates = 9;
  try
  {
    app::AppearanceGraphBuilder builder(parameters);
    FAIL() << "max_candidates below candidates accepted";
  }
  catch (const std::invalid_argument& error)
  {
    EXPECT_NE(std::string(error.what()).find("max_candidates"), std::string::npos);
  }
}

TEST(AppearanceGraphBuilder, SavedFolderIsReadByTheEngine)
{
  app::AppearanceGraphBuilder builder(smallParameters());
  const auto frames = app::SyntheticWorld(61).sequence(5, 40.0);
  for (std::size_t i = 0; i < frames.size(); ++i)
  {
    builder.addWifiScan(scanAt(i + 0.1, -60.0 + i));
    builder.addImage(i + 0.2, frames[i]);
  }
  builder.finish();
  const fs::path folder =
      fs::temp_directory_path() / ("wmm_app_test_" + std::to_string(::getpid())) / "appearance_cam";
  app::saveAppearanceFolder(builder, builder.map("cam"), folder.string());
  const auto read = wifi_map_merge::readAppearanceMap(folder.string(), "cam");
  EXPECT_EQ(read.vertices.size(), 5u);
  EXPECT_EQ(edgesOf(read), edgesOf(builder.map("cam")));
  EXPECT_DOUBLE_EQ(read.vertices[4].readings.at(0).rssi, -56.0);
  for (VertexId id = 0; id < 5; ++id)
  {
    const cv::Mat image = cv::imread((folder / "images" / (std::to_string(id) + ".png")).string());
    EXPECT_EQ(image.size(), frames[id].size()) << "image of vertex " << id;
  }
  fs::remove_all(folder.parent_path());
}
