#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "wifi_map_merge/merger/merger_ros.h"

using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;

namespace
{
WifiAccessPoint ap(const std::string& bssid, float rssi)
{
  WifiAccessPoint a;
  a.bssid = bssid;
  a.rssi = rssi;
  return a;
}

/// `message` as the merger's subscription reads it: serialized, then streamed.
StreamedWifiMap streamed(const WifiMap& message, const std::string& name, std::size_t max_scans)
{
  namespace ser = ros::serialization;
  std::vector<std::uint8_t> buffer(ser::serializationLength(message));
  ser::OStream out(buffer.data(), static_cast<std::uint32_t>(buffer.size()));
  ser::serialize(out, message);
  StreamedWifiMap read;
  read.name = name;
  read.max_scans = max_scans;
  ser::IStream in(buffer.data(), static_cast<std::uint32_t>(buffer.size()));
  ser::deserialize(in, read);
  return read;
}

LocatedWifiScan scan(double stamp, double x, double y, std::vector<WifiAccessPoint> aps)
{
  LocatedWifiScan s;
  s.stamp = ros::Time(stamp);
  s.x = x;
  s.y = y;
  s.access_points = std::move(aps);
  return s;
}
}  // namespace

TEST(ConversionsTest, WifiMapKeepsGoodReadingsAndNamesEveryBadOne)
{
  WifiMap message;
  message.scans = {
      scan(12.5, 3.2, -1.05, {ap("a4:2b:8c:01:02:03", -61.0f), ap("a4:2b:8c:01:02:04", 5.0f)}),
      scan(13.0, std::numeric_limits<double>::quiet_NaN(), 0.0, {ap("a4:2b:8c:01:02:03", -60.0f)}),
      scan(14.0, 1.0, 2.0, {ap("", -50.0f), ap("a4:2b:8c:01:02:05", std::nanf(""))})};
  message.map_name = "grid_a";
  const StreamedWifiMap read = streamed(message, "a", 10);
  EXPECT_FALSE(read.refused);
  EXPECT_EQ(read.map_name, "grid_a");
  EXPECT_EQ(read.scans_sent, 3u);
  const GridWifiMap map = read.map.unpack();
  const std::vector<std::string>& problems = read.problems;
  EXPECT_EQ(map.name, "a");
  ASSERT_EQ(map.scans.size(), 2u);  // the scan at NaN is gone
  EXPECT_DOUBLE_EQ(map.scans[0].stamp, 12.5);
  EXPECT_DOUBLE_EQ(map.scans[0].position.x(), 3.2);
  ASSERT_EQ(map.scans[0].readings.size(), 1u);
  EXPECT_EQ(map.scans[0].readings[0].bssid, "a4:2b:8c:01:02:03");
  EXPECT_DOUBLE_EQ(map.scans[0].readings[0].rssi, -61.0);
  EXPECT_TRUE(map.scans[1].readings.empty());
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_NE(problems[0].find("wifi_map of 'a', scan 0, access point 1"), std::string::npos)
      << problems[0];
  EXPECT_NE(problems[0].find("rssi outside [-120, 0]"), std::string::npos) << problems[0];
  EXPECT_NE(problems[1].find("scan 1: position is not finite"), std::string::npos) << problems[1];
  EXPECT_NE(problems[2].find("scan 2, access point 0"), std::string::npos) << problems[2];
  EXPECT_NE(problems[2].find("bssid"), std::string::npos) << problems[2];
  EXPECT_NE(problems[3].find("scan 2, access point 1"), std::string::npos) << problems[3];
}

TEST(ConversionsTest, OccupancyGridBecomesAGridImageWithItsYaw)
{
  nav_msgs::OccupancyGrid message;
  message.header.frame_id = "grid_robot/map";
  message.info.width = 2;
  message.info.height = 1;
  message.info.resolution = 0.05f;
  message.info.origin.position.x = -3.0;
  message.info.origin.position.y = 4.0;
  message.info.origin.orientation.z = std::sin(0.25);  // yaw 0.5
  message.info.origin.orientation.w = std::cos(0.25);
  message.data = {-1, 100};
  const GridImage grid = toOccupancyGrid(message, "a");
  EXPECT_EQ(grid.check(), "");
  EXPECT_EQ(grid.frame, "grid_robot/map");
  EXPECT_EQ(grid.width, 2);
  EXPECT_NEAR(grid.resolution, 0.05, 1e-7);
  EXPECT_DOUBLE_EQ(grid.origin.x(), -3.0);
  EXPECT_NEAR(grid.origin_yaw, 0.5, 1e-12);
  EXPECT_EQ(grid.cells, (std::vector<std::int8_t>{-1, 100}));
  message.data.pop_back();
  EXPECT_NE(toOccupancyGrid(message, "a").check(), "");
}

namespace
{
VertexPlacement placement(VertexId id, const std::string& grid, double x, double y)
{
  VertexPlacement p;
  p.appearance_map = "cam";
  p.id = id;
  p.grid_map = grid;
  p.position = {x, y};
  p.overlap_confidence = 1.0;
  return p;
}

const visualization_msgs::Marker* find(const visualization_msgs::MarkerArray& array,
                                       const std::string& ns)
{
  for (const auto& m : array.markers)
    if (m.ns == ns) return &m;
  return nullptr;
}
}  // namespace

TEST(MarkersTest, VerticesByMapOutsideInARowEdgesInOneLineListStaleOnesDeleted)
{
  MergeSnapshot snapshot;
  snapshot.grid_maps = {"a"};
  snapshot.placements = {placement(0, "a", 1.0, 2.0), placement(1, "a", 3.0, 2.0),
                         placement(2, "", 0, 0)};
  snapshot.edges["cam"] = {{1, 0, 10.0}, {2, 1, 4.0}};  // the second joins a vertex outside
  GridImage grid;
  grid.name = "a";
  grid.origin = {-5.0, -4.0};
  grid.width = 100;  // 10 m x 8 m
  grid.height = 80;
  grid.resolution = 0.1;
  const std::map<std::string, Pose2> layout = {{"a", Pose2{10.0, 0.0, 0.0}}};
  std::set<std::pair<std::string, int>> live;
  const auto first = toMarkers(snapshot, {grid}, layout, "merged_map", 0.25, ros::Time(1.0), live);
  ASSERT_EQ(first.markers.size(), 4u);
  const auto* vertices = find(first, "vertices/a");
  ASSERT_NE(vertices, nullptr);
  EXPECT_EQ(vertices->type, visualization_msgs::Marker::SPHERE_LIST);
  EXPECT_EQ(vertices->header.frame_id, "merged_map");
  ASSERT_EQ(vertices->points.size(), 2u);
  EXPECT_DOUBLE_EQ(vertices->points[0].x, 11.0);  // through the layout pose
  EXPECT_EQ(vertices->colors.size(), 2u);
  const auto* outside = find(first, "outside");
  ASSERT_NE(outside, nullptr);
  ASSERT_EQ(outside->points.size(), 1u);
  EXPECT_DOUBLE_EQ(outside->points[0].x, 5.0);   // left edge of the grid in merged_map
  EXPECT_DOUBLE_EQ(outside->points[0].y, -5.0);  // 1 m below it
  const auto* edges = find(first, "edges");
  ASSERT_NE(edges, nullptr);
  EXPECT_EQ(edges->type, visualization_msgs::Marker::LINE_LIST);
  ASSERT_EQ(edges->points.size(), 2u);  // only the edge between placed vertices
  const auto* name = find(first, "names");
  ASSERT_NE(name, nullptr);
  EXPECT_EQ(name->type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(name->action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(name->text, "a");
  EXPECT_EQ(name->header.frame_id, "merged_map");
  EXPECT_DOUBLE_EQ(name->pose.position.x, 10.0);  // the grid's centre in merged_map
  EXPECT_DOUBLE_EQ(name->pose.position.y, 0.0);
  EXPECT_GT(name->scale.z, 0.0);
  EXPECT_EQ(live.size(), 4u);

  // Everything now outside: the grid map's vertices and the edges are deleted, its name stays.
  for (auto& p : snapshot.placements) p.grid_map.clear();
  const auto second = toMarkers(snapshot, {grid}, layout, "merged_map", 0.25, ros::Time(2.0), live);
  ASSERT_EQ(second.markers.size(), 4u);
  EXPECT_EQ(find(second, "outside")->action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(find(second, "outside")->points.size(), 3u);
  EXPECT_EQ(find(second, "vertices/a")->action, visualization_msgs::Marker::DELETE);
  EXPECT_EQ(find(second, "edges")->action, visualization_msgs::Marker::DELETE);
  EXPECT_EQ(find(second, "names")->action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(live.size(), 2u);
  // Nothing stale left: no more DELETE.
  EXPECT_EQ(
      toMarkers(snapshot, {grid}, layout, "merged_map", 0.25, ros::Time(3.0), live).markers.size(),
      2u);
}

TEST(MarkersTest, NamesOfAlignedGridMapsOnlyAndOutsideBelowATurnedMap)
{
  MergeSnapshot snapshot;
  snapshot.grid_maps = {"a", "b"};
  snapshot.placements = {placement(0, "", 0, 0)};
  GridImage a, b;
  a.name = "a";
  a.width = a.height = 100;  // 10 m x 10 m from (0, 0), turned by +90 degrees in merged_map
  a.resolution = 0.1;
  b.name = "b";
  b.frame = "robot_b/map";
  const std::map<std::string, Pose2> aligned = {{"a", Pose2{0.0, 0.0, M_PI / 2}}};  // b is not
  std::set<std::pair<std::string, int>> live;
  const auto array = toMarkers(snapshot, {a, b}, aligned, "merged_map", 0.25, ros::Time(1.0), live);
  const auto* name = find(array, "names");
  ASSERT_NE(name, nullptr);
  EXPECT_EQ(name->text, "a");
  EXPECT_NEAR(name->pose.position.x, -5.0, 1e-9);
  EXPECT_NEAR(name->pose.position.y, 5.0, 1e-9);
  int names = 0;
  for (const auto& m : array.markers) names += m.ns == "names";
  EXPECT_EQ(names, 1);  // none for b, which is not in merged_map
  // The turned map spans x in [-10, 0]: the outside row starts at its left edge, below it.
  const auto* outside = find(array, "outside");
  ASSERT_NE(outside, nullptr);
  EXPECT_NEAR(outside->points[0].x, -10.0, 1e-9);
  EXPECT_NEAR(outside->points[0].y, -1.0, 1e-9);

  // a no longer aligned: its name is deleted.
  const auto later = toMarkers(snapshot, {a, b}, {}, "merged_map", 0.25, ros::Time(2.0), live);
  ASSERT_NE(find(later, "names"), nullptr);
  EXPECT_EQ(find(later, "names")->action, visualization_msgs::Marker::DELETE);
}

TEST(MarkersTest, UndecidedVerticesAreNotDrawnAsOutside)
{
  MergeSnapshot snapshot;  // no grid map trained yet
  snapshot.placements = {placement(0, "", 0, 0)};
  std::set<std::pair<std::string, int>> live;
  EXPECT_TRUE(
      toMarkers(snapshot, {}, {}, "merged_map", 0.25, ros::Time(1.0), live).markers.empty());
}

TEST(ConversionsTest, WifiMapLargerThanTheBoundIsRefusedNamingRobotAndSize)
{
  WifiMap message;
  for (int i = 0; i < 11; ++i) message.scans.push_back(scan(i, 0.0, 0.0, {}));
  message.scans[3].access_points = {ap("", -50.0f)};  // never read: no problem reported
  const GridRobot robot{"/robot_a", "a"};
  const StreamedWifiMap taken = streamed(message, "a", 11);
  EXPECT_EQ(checkWifiMapSize(taken, robot), "");
  EXPECT_EQ(taken.map.size(), 11u);
  const StreamedWifiMap refused = streamed(message, "a", 10);
  EXPECT_TRUE(refused.refused);
  EXPECT_EQ(refused.scans_sent, 11u);
  EXPECT_TRUE(refused.map.empty());
  EXPECT_TRUE(refused.problems.empty());
  const std::string why = checkWifiMapSize(refused, robot);
  EXPECT_NE(why.find("/robot_a/wifi_map of grid map 'a'"), std::string::npos) << why;
  EXPECT_NE(why.find("11 scans"), std::string::npos) << why;
  EXPECT_NE(why.find("~max_wifi_map_scans (10)"), std::string::npos) << why;
}

TEST(ConversionsTest, AWifiMapShorterThanItsCountThrowsAsRoscppExpects)
{
  // roscpp drops a message whose deserialization throws, with an error naming its publisher.
  namespace ser = ros::serialization;
  WifiMap message;
  for (int i = 0; i < 4; ++i)
    message.scans.push_back(scan(i, 0.0, 0.0, {ap("a4:2b:8c:01:02:03", -61.0f)}));
  std::vector<std::uint8_t> buffer(ser::serializationLength(message));
  ser::OStream out(buffer.data(), static_cast<std::uint32_t>(buffer.size()));
  ser::serialize(out, message);
  StreamedWifiMap read;
  read.name = "a";
  read.max_scans = 100;
  ser::IStream in(buffer.data(), static_cast<std::uint32_t>(buffer.size() - 20));
  EXPECT_THROW(ser::deserialize(in, read), ser::StreamOverrunException);
}

TEST(MarkersTest, AGridMapNotAlignedKeepsItsVerticesInItsOwnFrameWithoutEdges)
{
  MergeSnapshot snapshot;
  snapshot.grid_maps = {"a", "b"};
  snapshot.placements = {placement(0, "b", 1.0, 2.0), placement(1, "b", 3.0, 2.0)};
  snapshot.edges["cam"] = {{1, 0, 10.0}};
  GridImage b;
  b.name = "b";
  b.frame = "robot_b/map";
  const std::map<std::string, Pose2> aligned = {{"a", Pose2{10.0, 0.0, 0.0}}};  // b is not
  std::set<std::pair<std::string, int>> live;
  const auto array = toMarkers(snapshot, {b}, aligned, "merged_map", 0.25, ros::Time(1.0), live);
  const auto* vertices = find(array, "vertices/b");
  ASSERT_NE(vertices, nullptr);
  EXPECT_EQ(vertices->header.frame_id, "robot_b/map");
  ASSERT_EQ(vertices->points.size(), 2u);
  EXPECT_DOUBLE_EQ(vertices->points[0].x, 1.0);  // as placed, no made-up pose
  EXPECT_EQ(find(array, "edges"), nullptr);
}

TEST(ConversionsTest, OccupancyGridMessageRoundTrip)
{
  GridImage grid;
  grid.name = "(merged)";
  grid.frame = "merged_map";
  grid.width = 3;
  grid.height = 2;
  grid.resolution = 0.1;
  grid.origin = {-1.5, 2.0};
  grid.origin_yaw = 0.3;
  grid.cells = {-1, 0, 100, 50, 0, -1};
  const nav_msgs::OccupancyGrid message = toOccupancyGridMsg(grid, grid.frame, ros::Time(5.0));
  EXPECT_EQ(message.header.frame_id, "merged_map");
  EXPECT_EQ(message.header.stamp, ros::Time(5.0));
  EXPECT_EQ(message.info.width, 3u);
  EXPECT_EQ(message.info.height, 2u);
  const GridImage back = toOccupancyGrid(message, "(merged)");
  EXPECT_EQ(back.cells, grid.cells);
  EXPECT_NEAR(back.resolution, 0.1, 1e-7);
  EXPECT_DOUBLE_EQ(back.origin.x(), -1.5);
  EXPECT_NEAR(back.origin_yaw, 0.3, 1e-12);
}

TEST(DiscoveryTest, GridRobotsAreTheWifiMapTopicsUnderThePrefix)
{
  const std::vector<std::pair<std::string, std::string>> topics = {
      {"/robots/scout_1/wifi_map", "wifi_map_merge/WifiMap"},
      {"/robots/scout_1/map", "nav_msgs/OccupancyGrid"},
      {"/robots/scout_2/wifi_map", "wifi_map_merge/WifiMap"},
      {"/robots/scout_3/wifi_map", "std_msgs/String"},  // the wrong type: not a grid robot
      {"/other/wifi_map", "wifi_map_merge/WifiMap"},
      {"/robots/scout_2/wifi_map_old", "wifi_map_merge/WifiMap"},
      {"/wifi_map", "wifi_map_merge/WifiMap"}};
  EXPECT_EQ(matchGridRobotTopics(topics, "/robots", "wifi_map"),
            (std::vector<std::string>{"/robots/scout_1", "/robots/scout_2"}));
  EXPECT_EQ(matchGridRobotTopics(topics, "", "wifi_map"),
            (std::vector<std::string>{"/other", "/robots/scout_1", "/robots/scout_2"}));
  EXPECT_EQ(matchGridRobotTopics(topics, "robots/scout_2", "wifi_map_old"),
            (std::vector<std::string>{"/robots/scout_2"}));
  EXPECT_EQ(mapNameOf("/robots/Scout-2/"), "scout_2");
}
