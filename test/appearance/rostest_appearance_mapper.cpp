// rostest of the appearance_mapper node (test/appearance/appearance_mapper.test) and of the
// nodelet (appearance_mapper_nodelet.test): publishes a procedural camera sequence and WiFi
// scans once the mapper has subscribed, then checks ~status, the folder ~save writes (read back
// by the engine's reader), the vertices published over LCM, the merge result sent back as
// ~placements, ~placement_poses and ~placement_markers, that a bad image is rejected without
// losing anything, and that a mapper given a bad parameter does not start.
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/PoseArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>
#include <unistd.h>
#include <visualization_msgs/MarkerArray.h>

#include <cv_bridge/cv_bridge.h>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>

#include "ros_test_support.h"
#include "wifi_map_merge/SaveMap.h"
#include "wifi_map_merge/VertexPlacements.h"
#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/appearance/ros/appearance_mapper.h"
#include "wifi_map_merge/appearance/synthetic_scenes.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/lcm/lcm_transport.h"
#include "wifi_map_merge/lcm/vertex_receiver.h"

namespace
{
namespace app = wifi_map_merge::appearance;
namespace ll = wifi_map_merge::lcm_link;

using wifi_map_merge::test::scanAt;
using wifi_map_merge::test::spinUntil;
using wifi_map_merge::test::valueOf;
}  // namespace

namespace
{
using EdgeWeights = std::map<std::pair<wifi_map_merge::VertexId, wifi_map_merge::VertexId>, double>;
using VerticesOverLcm = std::map<wifi_map_merge::VertexId, ll::ReceivedVertex>;

/// Calls ~save and reads the folder back with the engine's reader: 10 vertices with their WiFi
/// and images, an edge between consecutive ones. `edges` gets the saved edges.
void checkSavedFolder(EdgeWeights& edges)
{
  const std::string folder = (std::filesystem::temp_directory_path() /
                              ("wmm_rostest_" + std::to_string(getpid())) / "appearance_rt")
                                 .string();
  wifi_map_merge::SaveMap save;
  save.request.directory = folder;
  ASSERT_TRUE(ros::service::call("appearance_mapper/save", save));
  ASSERT_TRUE(save.response.success) << save.response.message;
  const wifi_map_merge::AppearanceMap map = wifi_map_merge::readAppearanceMap(folder, "rt");
  ASSERT_EQ(map.vertices.size(), 10u);
  for (const auto& vertex : map.vertices)
  {
    ASSERT_EQ(vertex.readings.size(), 1u);
    EXPECT_DOUBLE_EQ(vertex.readings[0].rssi, -40.0 - static_cast<double>(vertex.id));
    EXPECT_TRUE(std::filesystem::exists(folder + "/images/" + std::to_string(vertex.id) + ".jpg"));
  }
  for (const auto& edge : map.edges)
    edges[{std::min(edge.source, edge.target), std::max(edge.source, edge.target)}] = edge.weight;
  EXPECT_EQ(edges.size(), map.edges.size());
  for (wifi_map_merge::VertexId i = 0; i + 1 < 10; ++i)
    EXPECT_TRUE(edges.count({i, i + 1})) << "no edge " << i << "-" << i + 1;
  std::filesystem::remove_all(std::filesystem::path(folder).parent_path());
}

/// Every vertex came over LCM with the same WiFi and edges as saved, and a thumbnail.
void checkVerticesOverLcm(std::mutex& mutex, const VerticesOverLcm& over_lcm,
                          const EdgeWeights& edges)
{
  ASSERT_TRUE(spinUntil(
      [&]
      {
        std::lock_guard<std::mutex> lock(mutex);
        return over_lcm.size() == 10;
      }))
      << "vertices over LCM: " << over_lcm.size();
  std::lock_guard<std::mutex> lock(mutex);
  std::size_t lcm_edges = 0;
  for (const auto& [id, vertex] : over_lcm)
  {
    EXPECT_EQ(vertex.stream.robot_id, "rt_cam");
    ASSERT_EQ(vertex.vertex.readings.size(), 1u);
    EXPECT_DOUBLE_EQ(vertex.vertex.readings[0].rssi, -40.0 - static_cast<double>(id));
    EXPECT_FALSE(vertex.thumbnail_jpeg.empty());
    for (const auto& edge : vertex.edges)
    {
      EXPECT_EQ(edges.at({edge.target, edge.source}), edge.weight);
      ++lcm_edges;
    }
  }
  EXPECT_EQ(lcm_edges, edges.size());
}

/// Sends a merge result back to the mapper's stream and checks ~placements, ~placement_poses
/// and ~placement_markers (latched): vertices 0-6 in grid map a (~grid_map_frames: frame
/// grid_robot/map), 7-8 in b (no frame given: its name), 9 in none.
void checkPlacementsComeBack(ros::NodeHandle& nh, ll::VertexReceiver& receiver,
                             const ll::StreamKey& stream)
{
  std::optional<wifi_map_merge::VertexPlacements> placements;
  std::optional<geometry_msgs::PoseArray> placement_poses;
  std::optional<visualization_msgs::MarkerArray> placement_markers;
  ros::Subscriber placements_subscriber = nh.subscribe<wifi_map_merge::VertexPlacements>(
      "appearance_mapper/placements", 2,
      [&](const wifi_map_merge::VertexPlacementsConstPtr& m) { placements = *m; });
  ros::Subscriber poses_subscriber = nh.subscribe<geometry_msgs::PoseArray>(
      "appearance_mapper/placement_poses", 2,
      [&](const geometry_msgs::PoseArrayConstPtr& m) { placement_poses = *m; });
  ros::Subscriber markers_subscriber = nh.subscribe<visualization_msgs::MarkerArray>(
      "appearance_mapper/placement_markers", 2,
      [&](const visualization_msgs::MarkerArrayConstPtr& m) { placement_markers = *m; });
  std::vector<wifi_map_merge::VertexPlacement> result;
  for (wifi_map_merge::VertexId id = 0; id < 10; ++id)
  {
    wifi_map_merge::VertexPlacement p;
    p.id = id;
    p.grid_map = id < 7 ? "a" : id < 9 ? "b" : "";
    if (p.placed()) p.position = Eigen::Vector2d(1.0 * id, -2.0 * id);
    p.overlap_confidence = 0.1 * id;
    p.position_sigma = 0.5;
    result.push_back(p);
  }
  const std::int64_t result_id = receiver.publishResult(stream, result);
  ASSERT_TRUE(spinUntil([&] { return placements && placement_poses && placement_markers; }))
      << "no placements back on the mapper's topics";
  EXPECT_EQ(placements->appearance_map, "rt_cam");
  EXPECT_EQ(placements->result_id, result_id);
  ASSERT_EQ(placements->vertex_ids.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i)
  {
    EXPECT_EQ(placements->vertex_ids[i], i);
    EXPECT_EQ(placements->grid_maps[i], result[i].grid_map);
    EXPECT_EQ(placements->frames[i], i < 7 ? "grid_robot/map" : i < 9 ? "b" : "");
    EXPECT_DOUBLE_EQ(placements->positions[i].x, result[i].position.x());
    EXPECT_DOUBLE_EQ(placements->positions[i].y, result[i].position.y());
    EXPECT_DOUBLE_EQ(placements->confidences[i], 0.1 * static_cast<double>(i));
    EXPECT_DOUBLE_EQ(placements->sigmas[i], 0.5);
  }
  // The PoseArray holds the grid map with most placements (a), in its frame.
  EXPECT_EQ(placement_poses->header.frame_id, "grid_robot/map");
  ASSERT_EQ(placement_poses->poses.size(), 7u);
  EXPECT_DOUBLE_EQ(placement_poses->poses[6].position.y, -12.0);
  // DELETEALL, then one sphere list per grid map in its frame.
  ASSERT_EQ(placement_markers->markers.size(), 3u);
  EXPECT_EQ(placement_markers->markers[0].action, visualization_msgs::Marker::DELETEALL);
  EXPECT_EQ(placement_markers->markers[1].header.frame_id, "grid_robot/map");
  EXPECT_EQ(placement_markers->markers[1].points.size(), 7u);
  EXPECT_EQ(placement_markers->markers[2].header.frame_id, "b");
  EXPECT_EQ(placement_markers->markers[2].points.size(), 2u);
}

/// Publishes a mono8 image without pixels (to be rejected), then 10 frames each after a WiFi
/// scan, and one more scan that settles the last vertex.
void publishSequence(ros::Publisher& images, ros::Publisher& wifi)
{
  const std::vector<cv::Mat> frames = app::SyntheticWorld(5).sequence(10, 40.0);
  const double t0 = 1000.0;
  sensor_msgs::Image broken;
  broken.header.stamp = ros::Time(t0 - 5.0);
  broken.encoding = sensor_msgs::image_encodings::MONO8;
  broken.width = broken.height = broken.step = 64;
  images.publish(broken);
  for (std::size_t i = 0; i < frames.size(); ++i)
  {
    wifi.publish(scanAt(t0 + i - 0.1, static_cast<int>(i)));
    std_msgs::Header header;
    header.stamp = ros::Time(t0 + i);
    images.publish(cv_bridge::CvImage(header, "bgr8", frames[i]).toImageMsg());
    ros::WallDuration(0.05).sleep();  // pacing only: the node's queue keeps 20 keyframes
  }
  wifi.publish(scanAt(t0 + frames.size(), 50));
}
}  // namespace

TEST(AppearanceMapperNode, BuildsSavesAndPublishesOverLcm)
{
  ros::NodeHandle nh;
  // The URL the mapper under test publishes on (the .test file gives each variant its own).
  const std::string url =
      ros::NodeHandle("~").param<std::string>("lcm_url", "udpm://239.255.76.67:7683?ttl=0");
  ll::LcmTransport transport(url);
  ll::ReceiverOptions options;
  options.channels = ll::Channels::withPrefix("RTEST_");
  ll::VertexReceiver receiver(transport, options);
  std::mutex mutex;
  VerticesOverLcm over_lcm;
  receiver.onVertex(
      [&](const ll::ReceivedVertex& vertex)
      {
        std::lock_guard<std::mutex> lock(mutex);
        over_lcm[vertex.vertex.id] = vertex;
      });
  ll::LcmLoop loop(transport, [&] { receiver.poll(); });

  diagnostic_msgs::DiagnosticStatus status;
  ros::Subscriber status_subscriber = nh.subscribe<diagnostic_msgs::DiagnosticStatus>(
      "appearance_mapper/status", 10,
      [&](const diagnostic_msgs::DiagnosticStatusConstPtr& message) { status = *message; });
  ros::Publisher images = nh.advertise<sensor_msgs::Image>("camera/image_raw", 50);
  ros::Publisher wifi = nh.advertise<wifi_map_merge::WifiScan>("wifi", 50);
  ASSERT_TRUE(spinUntil(
      [&]
      {
        return images.getNumSubscribers() > 0 && wifi.getNumSubscribers() > 0 &&
               status_subscriber.getNumPublishers() > 0;
      }))
      << "appearance_mapper did not subscribe";
  publishSequence(images, wifi);
  ASSERT_TRUE(spinUntil([&] { return valueOf(status, "settled_vertices") == "10"; }))
      << "settled: " << valueOf(status, "settled_vertices");
  EXPECT_EQ(valueOf(status, "rejected"), "1");  // the broken image, and nothing lost
  EXPECT_EQ(status.level, diagnostic_msgs::DiagnosticStatus::WARN);

  EdgeWeights edges;
  ASSERT_NO_FATAL_FAILURE(checkSavedFolder(edges));
  ASSERT_NO_FATAL_FAILURE(checkVerticesOverLcm(mutex, over_lcm, edges));
  EXPECT_EQ(receiver.counters().rejected_malformed, 0u);
  ll::StreamKey stream;
  {
    std::lock_guard<std::mutex> lock(mutex);
    stream = over_lcm.begin()->second.stream;
  }
  checkPlacementsComeBack(nh, receiver, stream);
}

TEST(MergerSilenceWarning, WarnsAfterTheDelayUntilAMergerAnswers)
{
  const std::string url = "udpm://239.255.76.67:7667?ttl=1";
  EXPECT_EQ(app::mergerSilenceWarning(29.0, 30.0, 5, 0, url, ""), "");
  EXPECT_EQ(app::mergerSilenceWarning(300.0, 0.0, 5, 0, url, ""), "");   // off
  EXPECT_EQ(app::mergerSilenceWarning(300.0, 30.0, 0, 0, url, ""), "");  // nothing sent yet
  EXPECT_EQ(app::mergerSilenceWarning(300.0, 30.0, 5, 1, url, ""), "");  // a merger answered
  const std::string warning = app::mergerSilenceWarning(31.0, 30.0, 5, 0, url, "TEAM2_");
  EXPECT_NE(warning.find("no merger answered in 31 s: 5 vertices sent on LCM " + url +
                         " (channels TEAM2_WMM_*), no result and no resend request back"),
            std::string::npos)
      << warning;
}

TEST(PlacementConversions, AResultWithNothingPlacedGivesAnEmptyPoseArray)
{
  wifi_map_merge::VertexPlacement outside;
  outside.id = 4;
  const wifi_map_merge::VertexPlacements message =
      app::toPlacementsMessage({outside}, "cam", "merger/1", 3, {}, ros::Time(5.0));
  ASSERT_EQ(message.vertex_ids.size(), 1u);
  EXPECT_EQ(message.frames[0], "");
  EXPECT_TRUE(app::toPoseArray(message).poses.empty());
  EXPECT_EQ(app::toPlacementMarkers(message, 0.25).markers.size(), 1u);  // DELETEALL only
}

TEST(AppearanceMapperNode, BadParameterStopsTheNode)
{
  // bad_mapper (similarity_threshold 0) must have exited instead of serving ~save.
  EXPECT_FALSE(ros::service::waitForService("bad_mapper/save", ros::Duration(3.0)));
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "appearance_mapper_rostest");
  return RUN_ALL_TESTS();
}
