// GridMapperPipeline (shared by the node and `wmm slam`) on hand-made messages: bad laser and
// WiFi scans each refused with a clear, throttled line; the journal; the saved files;
// parameter validation naming the parameter.
#include <gtest/gtest.h>
#include <filesystem>
#include <fstream>
#include <limits>

#include "synthetic_room.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/grid_mapper/pipeline.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
namespace
{
namespace fs = std::filesystem;
namespace syn = synthetic;

struct Fixture : public ::testing::Test
{
  tf2::BufferCore tf{ros::Duration(1000.0)};
  std::vector<std::string> lines;
  fs::path dir = fs::temp_directory_path() / ("wmm_grid_pipeline_" + std::to_string(::getpid()));

  void TearDown() override { fs::remove_all(dir); }

  PipelineOptions params(double throttle = 0.0)
  {
    PipelineOptions p;
    p.slam_config = std::string(WMM_SOURCE_DIR) + "/config/grid_mapper.ini";
    p.log_throttle_period = throttle;
    return p;
  }
  std::unique_ptr<GridMapperPipeline> make(const PipelineOptions& p)
  {
    return std::make_unique<GridMapperPipeline>(
        p, tf, [this](Severity, const std::string& line) { lines.push_back(line); });
  }
  bool logged(const std::string& part) const
  {
    for (const auto& line : lines)
      if (line.find(part) != std::string::npos) return true;
    return false;
  }
  /// The robot at (x, 0) in odom, the laser on base_link.
  void odometry(double stamp, double x)
  {
    geometry_msgs::TransformStamped t;
    t.header.stamp.fromSec(stamp);
    t.header.frame_id = "odom";
    t.child_frame_id = "base_link";
    t.transform.translation.x = x;
    t.transform.rotation.w = 1.0;
    tf.setTransform(t, "test");
    t.header.frame_id = "base_link";
    t.child_frame_id = "laser";
    t.transform.translation.x = 0.0;
    tf.setTransform(t, "test", true);
  }
  sensor_msgs::LaserScan laser(double stamp, double x, const std::string& frame = "laser")
  {
    sensor_msgs::LaserScan scan;
    scan.header.stamp.fromSec(stamp);
    scan.header.frame_id = frame;
    const int beams = 180;
    scan.angle_min = -M_PI;
    scan.angle_increment = 2 * M_PI / beams;
    scan.angle_max = -M_PI + (beams - 1) * scan.angle_increment;
    scan.range_min = 0.1f;
    scan.range_max = 8.0f;
    for (int i = 0; i < beams; ++i)
      scan.ranges.push_back(static_cast<float>(
          syn::rayCast(x, 0.0, scan.angle_min + i * scan.angle_increment, syn::segments())));
    return scan;
  }
  WifiScan wifi(double stamp, double rssi = -60.0, const std::string& bssid = "a4:2b:8c:01:02:03",
                const std::string& frame = "base_link")
  {
    WifiScan scan;
    scan.header.stamp.fromSec(stamp);
    scan.header.frame_id = frame;
    WifiAccessPoint ap;
    ap.bssid = bssid;
    ap.ssid = "lab, 2nd floor";  // a comma: the journal must quote it
    ap.frequency = 2412;
    ap.rssi = static_cast<float>(rssi);
    scan.access_points.push_back(ap);
    return scan;
  }
  /// Drives 1 m along x from x = start in 21 scans from t = 10, with odometry at every scan.
  void drive(GridMapperPipeline& pipeline, double start = 0.0)
  {
    for (int i = 0; i <= 20; ++i)
    {
      const double t = 10.0 + 0.1 * i, x = start + 0.05 * i;
      odometry(t, x);
      pipeline.addLaserScan(laser(t, x));
      pipeline.processReady();
    }
  }
};

TEST_F(Fixture, ProcessesGoodLaserScansAndPlacesWifiBetweenThem)
{
  auto pipeline = make(params());
  drive(*pipeline);
  EXPECT_EQ(pipeline->counters().laser_processed, 21u);
  EXPECT_TRUE(pipeline->addWifiScan(wifi(10.55)));
  const auto snap = pipeline->wifiSnapshot(false);
  ASSERT_EQ(snap.map.scans.size(), 1u);
  // Odometry is exact here, so SLAM stays on it: x(10.55) = 0.275.
  EXPECT_NEAR(snap.map.scans[0].position.x(), 0.275, 0.03);
  ASSERT_TRUE(pipeline->mapToOdom());
  EXPECT_NEAR(pipeline->mapToOdom()->x, 0.0, 0.03);
}

TEST_F(Fixture, MapFrameStartsOnTheOdomFrame)
{
  // Odometry already at x = 1 at the first scan: the SLAM starts there, not at the origin, so
  // map -> odom is the identity and WiFi positions are in the odom frame of the first scan.
  auto pipeline = make(params());
  drive(*pipeline, 1.0);
  EXPECT_TRUE(pipeline->addWifiScan(wifi(10.55)));
  const auto snap = pipeline->wifiSnapshot(false);
  ASSERT_EQ(snap.map.scans.size(), 1u);
  EXPECT_NEAR(snap.map.scans[0].position.x(), 1.275, 0.03);
  EXPECT_NEAR(snap.map.scans[0].position.y(), 0.0, 0.03);
  ASSERT_TRUE(pipeline->mapToOdom());
  EXPECT_NEAR(pipeline->mapToOdom()->x, 0.0, 0.03);
  EXPECT_NEAR(pipeline->mapToOdom()->yaw, 0.0, 0.01);
}

TEST_F(Fixture, RefusesEachKindOfBadLaserScan)
{
  auto pipeline = make(params());
  odometry(10.0, 0.0);
  pipeline->addLaserScan(laser(10.0, 0.0, ""));
  EXPECT_TRUE(logged("empty frame_id"));
  sensor_msgs::LaserScan all_nan = laser(10.0, 0.0);
  for (auto& r : all_nan.ranges) r = std::numeric_limits<float>::quiet_NaN();
  pipeline->addLaserScan(all_nan);
  EXPECT_TRUE(logged("empty scan: no range"));
  sensor_msgs::LaserScan some_nan = laser(10.0, 0.0);
  some_nan.ranges[3] = std::numeric_limits<float>::quiet_NaN();
  pipeline->addLaserScan(some_nan);  // accepted: the NaN beam is only ignored
  EXPECT_TRUE(logged("1 NaN/Inf ranges ignored"));
  pipeline->addLaserScan(laser(9.5, 0.0));
  EXPECT_TRUE(logged("time going backwards"));
  pipeline->processReady();
  EXPECT_EQ(pipeline->counters().laser_processed, 1u);
  EXPECT_EQ(pipeline->counters().laser_rejected, 3u);

  // A frame tf never heard of waits tf_timeout (1 s of message time), then is dropped.
  pipeline->addLaserScan(laser(10.1, 0.0, "laser_unknown"));
  odometry(10.2, 0.0);
  pipeline->addLaserScan(laser(10.2, 0.0));
  pipeline->processReady();
  EXPECT_EQ(pipeline->queuedScans(), 2u);
  odometry(11.5, 0.0);
  pipeline->addLaserScan(laser(11.5, 0.0));
  pipeline->processReady();
  EXPECT_TRUE(logged("dropped laser scan at 10.100 s (frame 'laser_unknown')"));
  EXPECT_EQ(pipeline->counters().laser_processed, 3u);
  EXPECT_EQ(pipeline->queuedScans(), 0u);
}

TEST_F(Fixture, RefusesEachKindOfBadWifiScanAndKeepsOnlyGoodEntries)
{
  auto pipeline = make(params());
  drive(*pipeline);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(pipeline->addWifiScan(wifi(10.2, nan)));
  EXPECT_TRUE(logged("not a finite number"));
  EXPECT_FALSE(pipeline->addWifiScan(wifi(10.3, -130.0)));
  EXPECT_TRUE(logged("outside [-120, 0]"));
  EXPECT_FALSE(pipeline->addWifiScan(wifi(10.4, -50.0, "a4:2b:8c:01:02")));
  EXPECT_TRUE(logged("malformed BSSID"));
  EXPECT_FALSE(pipeline->addWifiScan(wifi(10.5, -50.0, "a4:2b:8c:01:02:03", "antenna_unknown")));
  EXPECT_TRUE(logged("unknown frame"));
  EXPECT_FALSE(pipeline->addWifiScan(wifi(10.5, -50.0, "a4:2b:8c:01:02:03", "")));
  EXPECT_TRUE(logged("empty frame_id"));
  WifiScan empty = wifi(10.6);
  empty.access_points.clear();
  EXPECT_FALSE(pipeline->addWifiScan(empty));
  EXPECT_TRUE(logged("no access point heard"));
  EXPECT_TRUE(pipeline->addWifiScan(wifi(10.7, -55.0, "A4:2B:8C:01:02:03")));
  EXPECT_FALSE(pipeline->addWifiScan(wifi(10.65)));
  EXPECT_TRUE(logged("time going backwards"));
  EXPECT_EQ(pipeline->counters().wifi_accepted, 1u);
  EXPECT_EQ(pipeline->counters().wifi_rejected, 7u);
  const auto snap = pipeline->wifiSnapshot(true);
  ASSERT_EQ(snap.map.scans.size(), 1u);
  EXPECT_EQ(snap.map.scans[0].readings.at(0).bssid, "a4:2b:8c:01:02:03");
}

TEST_F(Fixture, ThrottlesRepeatsOfOneKindAndCountsThem)
{
  auto pipeline = make(params(5.0));
  drive(*pipeline);
  WifiScan empty = wifi(11.0);
  empty.access_points.clear();
  for (double t : {11.0, 12.0, 13.0}) pipeline->addWifiScan((empty.header.stamp.fromSec(t), empty));
  EXPECT_EQ(
      std::count_if(lines.begin(), lines.end(),
                    [](const std::string& l) { return l.find("empty scan") != std::string::npos; }),
      1);
  empty.header.stamp.fromSec(16.5);
  pipeline->addWifiScan(empty);
  EXPECT_TRUE(logged("(2 more like this since the last report)"));
}

TEST_F(Fixture, JournalsEveryScanAndSavesTheContractFiles)
{
  PipelineOptions p = params();
  p.journal_directory = (dir / "journal").string();
  {
    auto pipeline = make(p);
    drive(*pipeline);
    for (double t : {10.15, 10.45, 11.25, 11.95}) pipeline->addWifiScan(wifi(t));
    pipeline->save((dir / "grid_a").string());
    const auto saved = readGridWifiCsv((dir / "grid_a" / "wifi.csv").string(), "a");
    ASSERT_EQ(saved.scans.size(), 4u);
    EXPECT_TRUE(fs::is_regular_file(dir / "grid_a" / "map.pgm"));
    std::ifstream yaml(dir / "grid_a" / "map.yaml");
    const std::string text((std::istreambuf_iterator<char>(yaml)),
                           std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("image: map.pgm"), std::string::npos);
    EXPECT_NE(text.find("resolution: 0.05"), std::string::npos);

    // What a crash would leave: the journal alone rebuilds the same positions.
    const WifiLog rebuilt = readJournal(p.journal_directory, p.wifi);
    const auto snap = rebuilt.snapshot("a", true);
    ASSERT_EQ(snap.map.scans.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i)
      EXPECT_NEAR((snap.map.scans[i].position - saved.scans[i].position).norm(), 0.0, 1e-3);
    EXPECT_EQ(rebuilt.scans()[0].access_points[0].ssid, "lab, 2nd floor");
  }
  // A second run keeps the first run's journal aside instead of overwriting it.
  make(p);
  EXPECT_TRUE(fs::exists(dir / "journal" / "wifi_journal.csv.previous-1"));
}

TEST_F(Fixture, ValidationNamesTheParameterToFix)
{
  auto message = [this](PipelineOptions p)
  {
    try
    {
      make(p);
    }
    catch (const std::exception& error)
    {
      return std::string(error.what());
    }
    return std::string();
  };
  PipelineOptions p = params();
  p.map_name = "Lab A";
  EXPECT_NE(message(p).find("~map_name"), std::string::npos);
  p = params();
  p.slam_config = "/nonexistent.ini";
  EXPECT_NE(message(p).find("~slam_config"), std::string::npos);
  p = params();
  p.odom_frame = p.base_frame;
  EXPECT_NE(message(p).find("~odom_frame"), std::string::npos);
  p = params();
  p.wifi.max_interpolation_gap = -1;
  EXPECT_NE(message(p).find("~max_interpolation_gap"), std::string::npos);
  p = params();
  p.tf_timeout = 0;
  EXPECT_NE(message(p).find("~tf_timeout"), std::string::npos);
}

}  // namespace
}  // namespace grid_mapper
}  // namespace wifi_map_merge
