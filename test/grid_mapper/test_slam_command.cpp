// `wmm slam --rawlog` (the offline mode from an MRPT rawlog) and `wmm slam --journal` on a
// rawlog written here from the synthetic room: known poses, known WiFi positions.
#include <gtest/gtest.h>
#include <mrpt/io/CFileGZOutputStream.h>
#include <mrpt/obs/CObservation2DRangeScan.h>
#include <mrpt/obs/CObservationOdometry.h>
#include <mrpt/serialization/CArchive.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "synthetic_room.h"
#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
namespace grid_mapper
{
namespace
{
namespace fs = std::filesystem;
namespace syn = synthetic;

constexpr double kT0 = 50.0;
constexpr int kScans = 41;  // 2 m along x at 0.05 m per scan, 10 Hz

double truthX(double stamp)
{
  return 0.5 * (stamp - kT0);
}  // 0.5 m/s from x = 0

/// Observation-only rawlog: odometry (exact) and a 270-degree scan with the laser 0.1 m ahead.
void writeRawlog(const fs::path& path)
{
  mrpt::io::CFileGZOutputStream file(path.string());
  auto archive = mrpt::serialization::archiveFrom(file);
  const auto walls = syn::segments();
  for (int i = 0; i < kScans; ++i)
  {
    const double stamp = kT0 + 0.1 * i, x = truthX(stamp);
    auto odometry = std::make_shared<mrpt::obs::CObservationOdometry>();
    odometry->timestamp = mrpt::Clock::fromDouble(stamp);
    odometry->odometry = mrpt::poses::CPose2D(x, 0.0, 0.0);
    archive << *odometry;
    auto scan = std::make_shared<mrpt::obs::CObservation2DRangeScan>();
    scan->timestamp = odometry->timestamp;
    scan->sensorLabel = "laser";
    scan->aperture = static_cast<float>(1.5 * M_PI);
    scan->rightToLeft = true;
    scan->maxRange = 8.0f;
    scan->sensorPose = mrpt::poses::CPose3D(0.1, 0.0, 0.0, 0.0, 0.0, 0.0);
    const int beams = 271;
    scan->resizeScan(beams);
    for (int b = 0; b < beams; ++b)
    {
      const double angle = -0.75 * M_PI + b * (1.5 * M_PI / (beams - 1));
      const double range = syn::rayCast(x + 0.1, 0.0, angle, walls);
      scan->setScanRange(b, static_cast<float>(std::min(range, 8.0)));
      scan->setScanRangeValidity(b, range < 8.0);
    }
    archive << *scan;
  }
}

/// A journal as a live run writes it: two WiFi scans (one of two access points) and no pose.
void writeWifiJournal(const fs::path& dir)
{
  fs::create_directories(dir);
  std::ofstream(dir / "trajectory_journal.csv") << "stamp,x,y,yaw,keyframe\n";
  std::ofstream(dir / "wifi_journal.csv") << "stamp,bssid,ssid,frequency,rssi\n"
                                          << "50.750000,a4:2b:8c:01:02:03,lab,2412,-61.0\n"
                                          << "50.750000,a4:2b:8c:01:02:04,\"a,b\",5180,-70.0\n"
                                          << "53.250000,a4:2b:8c:01:02:03,lab,2412,-64.0\n";
}

std::string run(const std::string& arguments)
{
  const fs::path log = fs::temp_directory_path() / ("wmm_slam_test_" + std::to_string(::getpid()));
  const std::string command =
      std::string(WMM_TOOL_PATH) + " slam " + arguments + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  fs::remove(log);
  EXPECT_EQ(status, 0) << command << "\n" << text.str();
  return text.str();
}

TEST(SlamCommand, RawlogWithJournaledWifiGivesTheTruePositions)
{
  const fs::path dir =
      fs::temp_directory_path() / ("wmm_slam_rawlog_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  writeRawlog(dir / "run.rawlog");
  writeWifiJournal(dir / "live");
  run("--rawlog " + (dir / "run.rawlog").string() + " --wifi " + (dir / "live").string() +
      " --name lab --out " + (dir / "grid_lab").string());

  // Each WiFi scan at the pose interpolated at its stamp (50.75 s: halfway between two scans).
  const GridWifiMap map = readGridWifiCsv((dir / "grid_lab" / "wifi.csv").string(), "lab");
  ASSERT_EQ(map.scans.size(), 2u);
  EXPECT_NEAR(map.scans[0].position.x(), truthX(50.75), 0.03);
  EXPECT_NEAR(map.scans[0].position.y(), 0.0, 0.03);
  ASSERT_EQ(map.scans[0].readings.size(), 2u);
  EXPECT_NEAR(map.scans[1].position.x(), truthX(53.25), 0.03);
  EXPECT_TRUE(fs::is_regular_file(dir / "grid_lab" / "map.pgm"));
  EXPECT_TRUE(fs::is_regular_file(dir / "grid_lab" / "map.yaml"));

  // The trajectory follows the truth at every scan.
  std::ifstream trajectory(dir / "grid_lab" / "trajectory.csv");
  std::string line;
  std::getline(trajectory, line);
  int poses = 0;
  while (std::getline(trajectory, line))
  {
    double stamp = 0, x = 0, y = 0;
    char comma = 0;
    std::istringstream(line) >> stamp >> comma >> x >> comma >> y;
    EXPECT_NEAR(x, truthX(stamp), 0.03) << line;
    EXPECT_NEAR(y, 0.0, 0.03) << line;
    ++poses;
  }
  EXPECT_EQ(poses, kScans);

  // What a crash leaves (the journal of that run) rebuilds the same wifi.csv.
  run("--journal " + (dir / "grid_lab").string() + " --name lab --out " +
      (dir / "rebuilt").string());
  const GridWifiMap rebuilt = readGridWifiCsv((dir / "rebuilt" / "wifi.csv").string(), "lab");
  ASSERT_EQ(rebuilt.scans.size(), map.scans.size());
  for (std::size_t i = 0; i < map.scans.size(); ++i)
    EXPECT_NEAR((rebuilt.scans[i].position - map.scans[i].position).norm(), 0.0, 1e-3);
  fs::remove_all(dir);
}

TEST(SlamCommand, NamesTheMissingScanTopic)
{
  const fs::path out = fs::temp_directory_path() / ("wmm_slam_topic_" + std::to_string(::getpid()));
  const std::string command = std::string(WMM_TOOL_PATH) + " slam " + WMM_SOURCE_DIR +
                              "/test/data/grid_mapper/loop.bag --scan-topic nothing_here --out " +
                              out.string() + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string text;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe)) text += buffer;
  EXPECT_NE(pclose(pipe), 0);
  EXPECT_NE(text.find("no sensor_msgs/LaserScan on topic 'nothing_here'"), std::string::npos)
      << text;
  EXPECT_NE(text.find("/scan (sensor_msgs/LaserScan)"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out / "wifi.csv"));
  fs::remove_all(out);
}

// Piped, a line when the bag's stage starts (with its count of messages) and ends, then the
// writing; --quiet: none of them, the same wifi.csv.
TEST(SlamCommand, ShowsTheBagsProgressUnlessQuiet)
{
  const fs::path out =
      fs::temp_directory_path() / ("wmm_slam_progress_" + std::to_string(::getpid()));
  const std::string bag = std::string(WMM_SOURCE_DIR) + "/test/data/grid_mapper/loop.bag";
  const std::string shown = run(bag + " --out " + (out / "shown").string());
  EXPECT_NE(shown.find("slam " + bag + ": started ("), std::string::npos) << shown;
  EXPECT_NE(shown.find("slam " + bag + ": done in "), std::string::npos) << shown;
  EXPECT_NE(shown.find("write " + (out / "shown").string() + ": done in "), std::string::npos)
      << shown;
  const std::string quiet = run(bag + " --out " + (out / "quiet").string() + " --quiet");
  EXPECT_EQ(quiet.find("started"), std::string::npos) << quiet;
  EXPECT_NE(quiet.find("slam: "), std::string::npos) << "the summary stays: " << quiet;
  auto contents = [](const fs::path& path)
  {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  EXPECT_FALSE(contents(out / "shown" / "wifi.csv").empty());
  EXPECT_EQ(contents(out / "shown" / "wifi.csv"), contents(out / "quiet" / "wifi.csv"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace grid_mapper
}  // namespace wifi_map_merge
