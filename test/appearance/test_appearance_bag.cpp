// buildFromBag and `wmm appearance --bag`: a bag of raw and JPEG-compressed frames (on the raw
// and the compressed topic) and WiFi scans gives the graph of the same frames fed to the
// builder directly, a corrupt compressed
// image is rejected and counted without losing anything, and a wrong topic is an error naming
// the bag and the topic and listing the bag's topics.
#include <gtest/gtest.h>

#include <cv_bridge/cv_bridge.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <tuple>

#include <tf2_msgs/TFMessage.h>

#include "ros_test_support.h"
#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/appearance/ros/appearance_bag.h"
#include "wifi_map_merge/appearance/synthetic_scenes.h"
#include "wifi_map_merge/core/dataset_io.h"

namespace app = wifi_map_merge::appearance;
namespace fs = std::filesystem;

namespace
{
/// What the builder is fed, in the bag's order: a WiFi scan (empty pixels) or an image.
struct Input
{
  double stamp = 0.0;
  cv::Mat pixels;  ///< as the builder must see it: a compressed frame decoded
  app::WifiScanSample scan;
};

tf2_msgs::TFMessage odometryAt(double stamp, double x)
{
  geometry_msgs::TransformStamped transform;
  transform.header.stamp = ros::Time(stamp);
  transform.header.frame_id = "odom";
  transform.child_frame_id = "base_link";
  transform.transform.translation.x = x;
  transform.transform.rotation.w = 1.0;
  tf2_msgs::TFMessage message;
  message.transforms.push_back(transform);
  return message;
}

class AppearanceBag : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    root_ = fs::temp_directory_path() / ("wmm_app_bag_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  /// Eight frames, each after a WiFi scan: even ones raw on /camera/image_raw, odd ones JPEG
  /// on /camera/image_raw/compressed, a corrupt JPEG there after frame 2, and a last scan.
  /// Returns what the builder must see when the images of `image_topic` are read: every scan
  /// and the frames of that topic (the JPEG ones decoded).
  /// With `odometry_step`, /tf also has odom -> base_link moving that far (m) per frame.
  std::vector<Input> writeBag(const std::string& image_topic, double odometry_step = 0.0)
  {
    const auto frames = app::SyntheticWorld(23).sequence(8, 30.0);
    rosbag::Bag bag(bag_path(), rosbag::bagmode::Write);
    std::vector<Input> inputs;
    for (std::size_t i = 0; i <= frames.size(); ++i)
    {
      const double t = 100.0 + static_cast<double>(i);
      const auto scan = wifi_map_merge::test::scanAt(t - 0.1, static_cast<int>(i));
      bag.write("/wifi", scan.header.stamp, scan);
      inputs.push_back(Input{t - 0.1, cv::Mat(), app::toWifiScanSample(scan)});
      if (i == frames.size()) break;
      if (odometry_step > 0.0)  // stamped at the frame, recorded just after it
        bag.write("/tf", ros::Time(t + 0.01),
                  odometryAt(t, static_cast<double>(i) * odometry_step));
      std_msgs::Header header;
      header.stamp = ros::Time(t);
      if (i % 2 == 0)
      {
        bag.write(kRaw, header.stamp, cv_bridge::CvImage(header, "bgr8", frames[i]).toImageMsg());
        if (image_topic == kRaw) inputs.push_back(Input{t, frames[i], {}});
        continue;
      }
      sensor_msgs::CompressedImage jpeg;
      jpeg.header = header;
      jpeg.format = "bgr8; jpeg compressed bgr8";
      cv::imencode(".jpg", frames[i], jpeg.data);
      bag.write(kCompressed, header.stamp, jpeg);
      if (image_topic == kCompressed)
        inputs.push_back(Input{t, cv::imdecode(jpeg.data, cv::IMREAD_COLOR), {}});
      if (i != 3) continue;
      jpeg.header.stamp = ros::Time(t - 0.5);  // after frame 2: in time, but not an image
      jpeg.data = {0xff, 0xd8, 0x00, 0x01, 0x02};
      bag.write(kCompressed, jpeg.header.stamp, jpeg);
    }
    return inputs;
  }

  static constexpr const char* kRaw = "/camera/image_raw";
  static constexpr const char* kCompressed = "/camera/image_raw/compressed";

  std::string bag_path() const { return (root_ / "camera.bag").string(); }

  fs::path root_;
};

/// The node's defaults, every image a keyframe (the bag has no odometry).
app::AppearanceMapperOptions nodeParams()
{
  app::AppearanceMapperOptions p;
  p.keyframes.interval = 0.0;
  return p;
}

wifi_map_merge::AppearanceMap fedDirectly(const std::vector<Input>& inputs)
{
  app::AppearanceGraphBuilder builder(app::AppearanceOptions{});
  for (const Input& input : inputs)
    if (input.pixels.empty())
      builder.addWifiScan(input.scan);
    else
      builder.addImage(input.stamp, input.pixels);
  builder.finish();
  return builder.map("cam");
}

void expectSameGraph(const wifi_map_merge::AppearanceMap& a, const wifi_map_merge::AppearanceMap& b)
{
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i)
  {
    EXPECT_EQ(a.vertices[i].id, b.vertices[i].id);
    EXPECT_DOUBLE_EQ(a.vertices[i].stamp, b.vertices[i].stamp);
    ASSERT_EQ(a.vertices[i].readings.size(), b.vertices[i].readings.size());
    for (std::size_t r = 0; r < a.vertices[i].readings.size(); ++r)
    {
      EXPECT_EQ(a.vertices[i].readings[r].bssid, b.vertices[i].readings[r].bssid);
      EXPECT_DOUBLE_EQ(a.vertices[i].readings[r].rssi, b.vertices[i].readings[r].rssi);
    }
  }
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); ++i)
  {
    EXPECT_EQ(a.edges[i].source, b.edges[i].source);
    EXPECT_EQ(a.edges[i].target, b.edges[i].target);
    EXPECT_DOUBLE_EQ(a.edges[i].weight, b.edges[i].weight);
  }
}

/// Runs `wmm appearance --bag` with `extra`; returns the exit status, `log` gets its output.
int runTool(const std::string& bag, const fs::path& out, const std::string& extra, std::string& log)
{
  const fs::path log_path = out.parent_path() / "log.txt";
  const std::string command = std::string(WMM_TOOL_PATH) + " appearance --bag " + bag + " --out " +
                              out.string() + " " + extra + " > " + log_path.string() + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(log_path);
  log.assign(std::istreambuf_iterator<char>(in), {});
  return status;
}
}  // namespace

TEST_F(AppearanceBag, RawImagesGiveTheGraphOfTheFramesFedDirectly)
{
  const auto inputs = writeBag(kRaw);
  app::AppearanceGraphBuilder builder(app::AppearanceOptions{});
  const app::BagCounters counters =
      app::buildFromBag(bag_path(), nodeParams(), builder, [](const std::string&) {});
  EXPECT_EQ(counters.images, 4u);
  EXPECT_EQ(counters.keyframes, 4u);
  EXPECT_EQ(counters.scans, 9u);
  EXPECT_EQ(counters.rejected, 0u);
  const auto map = builder.map("cam");
  EXPECT_EQ(map.vertices.size(), 4u);
  EXPECT_FALSE(map.edges.empty());
  expectSameGraph(map, fedDirectly(inputs));
}

TEST_F(AppearanceBag, KeyframesAreSelectedByTheBagsOdometryAsTheNodeDoes)
{
  // Raw frames 0.4 m apart: with keyframe_distance 0.5, frames 0 and 2 of the four. Their
  // poses come after them in the bag: the reader interpolates at the image's stamp (taking the
  // latest pose known when the image comes would lag a frame behind).
  auto inputs = writeBag(kRaw, 0.2);
  app::AppearanceMapperOptions p = nodeParams();
  p.keyframes.angle = 0.0;
  app::AppearanceGraphBuilder builder(app::AppearanceOptions{});
  const app::BagCounters counters =
      app::buildFromBag(bag_path(), p, builder, [](const std::string&) {});
  EXPECT_EQ(counters.images, 4u);
  EXPECT_EQ(counters.keyframes, 2u);
  int image = 0;
  inputs.erase(
      std::remove_if(inputs.begin(), inputs.end(),
                     [&](const Input& input) { return !input.pixels.empty() && image++ % 2 == 1; }),
      inputs.end());
  expectSameGraph(builder.map("cam"), fedDirectly(inputs));

  p.odom_frame = "map";  // no such tf in the bag: keyframes by interval only (0: every image)
  app::AppearanceGraphBuilder every(app::AppearanceOptions{});
  EXPECT_EQ(app::buildFromBag(bag_path(), p, every, [](const std::string&) {}).keyframes, 4u);
}

TEST_F(AppearanceBag, CompressedImagesGiveTheGraphOfTheDecodedFramesAndACorruptOneIsRejected)
{
  const auto inputs = writeBag(kCompressed);
  app::AppearanceMapperOptions by_transport = nodeParams();
  by_transport.image_transport = "compressed";  // camera/image_raw + /compressed
  app::AppearanceMapperOptions by_topic = nodeParams();
  by_topic.image_topic = "camera/image_raw/compressed";  // read by each message's type
  for (const app::AppearanceMapperOptions& p : {by_transport, by_topic})
  {
    app::AppearanceGraphBuilder builder(app::AppearanceOptions{});
    std::vector<std::string> warnings;
    const app::BagCounters counters = app::buildFromBag(
        bag_path(), p, builder, [&](const std::string& w) { warnings.push_back(w); });
    EXPECT_EQ(counters.images, 5u);
    EXPECT_EQ(counters.keyframes, 4u);
    EXPECT_EQ(counters.rejected, 1u);  // the corrupt JPEG, and nothing else lost
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_EQ(warnings[0].rfind(bag_path() + ": " + kCompressed + " at 102.5", 0), 0u)
        << warnings[0];
    EXPECT_NE(warnings[0].find("does not decode"), std::string::npos) << warnings[0];
    const auto map = builder.map("cam");
    EXPECT_EQ(map.vertices.size(), 4u);
    EXPECT_FALSE(map.edges.empty());
    expectSameGraph(map, fedDirectly(inputs));
  }
}

TEST_F(AppearanceBag, AWrongTopicNamesTheBagAndTheTopic)
{
  writeBag(kRaw);
  for (const auto& [image_topic, wifi_topic, expected] :
       {std::tuple<std::string, std::string, std::string>{"front/image", "wifi",
                                                          ": no image on topic 'front/image'"},
        {"camera/image_raw", "scans", ": no wifi_map_merge/WifiScan on topic 'scans'"}})
  {
    app::AppearanceMapperOptions p = nodeParams();
    p.image_topic = image_topic;
    p.wifi_topic = wifi_topic;
    app::AppearanceGraphBuilder builder(app::AppearanceOptions{});
    try
    {
      app::buildFromBag(bag_path(), p, builder, [](const std::string&) {});
      ADD_FAILURE() << "no error for " << image_topic << " / " << wifi_topic;
    }
    catch (const std::runtime_error& error)
    {
      const std::string text = error.what();
      EXPECT_EQ(text.rfind(bag_path() + expected, 0), 0u) << text;
      EXPECT_NE(text.find("the bag has: "), std::string::npos) << text;
      EXPECT_NE(text.find(" /wifi (wifi_map_merge/WifiScan)"), std::string::npos) << text;
      EXPECT_NE(text.find("/camera/image_raw (sensor_msgs/Image)"), std::string::npos) << text;
      EXPECT_NE(text.find("/camera/image_raw/compressed (sensor_msgs/CompressedImage)"),
                std::string::npos)
          << text;
    }
  }
}

TEST_F(AppearanceBag, TheCommandWritesTheBagsGraphAndNamesAWrongTopic)
{
  const auto inputs = writeBag(kCompressed);
  const fs::path out = root_ / "appearance_cam";
  std::string log;
  ASSERT_EQ(runTool(bag_path(), out, "--image-transport compressed --keyframe-interval 0", log), 0)
      << log;
  EXPECT_NE(log.find("4 keyframes of 5 images, 1 messages rejected"), std::string::npos) << log;
  EXPECT_NE(log.find("does not decode"), std::string::npos) << log;
  expectSameGraph(wifi_map_merge::readAppearanceMap(out.string(), "cam"), fedDirectly(inputs));

  fs::remove_all(out);
  EXPECT_NE(runTool(bag_path(), out, "--image-topic nope", log), 0);
  EXPECT_NE(log.find(bag_path() + ": no image on topic 'nope'"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(runTool(bag_path(), out, "--images " + root_.string(), log), 0);
  EXPECT_NE(log.find("give either --images and --wifi, or --bag"), std::string::npos) << log;
  EXPECT_NE(runTool(bag_path(), out, "--image-transport jpeg", log), 0);
  EXPECT_NE(log.find("--image-transport must be raw or compressed, got 'jpeg'"), std::string::npos)
      << log;
}
