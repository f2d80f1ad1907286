// rostest of the appearance_mapper node with ~image_transport compressed
// (test/appearance/appearance_mapper_compressed.test): it subscribes to
// camera/image_raw/compressed, builds its graph from JPEG frames, and rejects and counts a
// compressed image that does not decode without losing any frame; an unknown transport
// stops the node.
#include <diagnostic_msgs/DiagnosticStatus.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/CompressedImage.h>

#include <opencv2/imgcodecs.hpp>

#include "ros_test_support.h"
#include "wifi_map_merge/WifiScan.h"
#include "wifi_map_merge/appearance/synthetic_scenes.h"

namespace
{
using wifi_map_merge::test::scanAt;
using wifi_map_merge::test::spinUntil;
using wifi_map_merge::test::valueOf;

/// A corrupt JPEG, then 5 JPEG frames each after a WiFi scan, and a scan settling the last.
void publishSequence(ros::Publisher& images, ros::Publisher& wifi)
{
  const auto frames = wifi_map_merge::appearance::SyntheticWorld(9).sequence(5, 40.0);
  const double t0 = 500.0;
  sensor_msgs::CompressedImage jpeg;
  jpeg.header.stamp = ros::Time(t0 - 5.0);
  jpeg.format = "bgr8; jpeg compressed bgr8";
  jpeg.data = {0xff, 0xd8, 0x00, 0x01, 0x02};
  images.publish(jpeg);
  for (std::size_t i = 0; i < frames.size(); ++i)
  {
    wifi.publish(scanAt(t0 + i - 0.1, static_cast<int>(i)));
    jpeg.header.stamp = ros::Time(t0 + i);
    cv::imencode(".jpg", frames[i], jpeg.data);
    images.publish(jpeg);
    ros::WallDuration(0.05).sleep();  // pacing only: the node's queue keeps 20 keyframes
  }
  wifi.publish(scanAt(t0 + frames.size(), 50));
}
}  // namespace

TEST(AppearanceMapperCompressed, BuildsFromJpegFramesAndRejectsACorruptOne)
{
  ros::NodeHandle nh;
  diagnostic_msgs::DiagnosticStatus status;
  ros::Subscriber status_subscriber = nh.subscribe<diagnostic_msgs::DiagnosticStatus>(
      "appearance_mapper/status", 10,
      [&](const diagnostic_msgs::DiagnosticStatusConstPtr& message) { status = *message; });
  ros::Publisher images =
      nh.advertise<sensor_msgs::CompressedImage>("camera/image_raw/compressed", 50);
  ros::Publisher wifi = nh.advertise<wifi_map_merge::WifiScan>("wifi", 50);
  ASSERT_TRUE(spinUntil(
      [&]
      {
        return images.getNumSubscribers() > 0 && wifi.getNumSubscribers() > 0 &&
               status_subscriber.getNumPublishers() > 0;
      }))
      << "appearance_mapper did not subscribe to camera/image_raw/compressed";
  publishSequence(images, wifi);
  ASSERT_TRUE(spinUntil([&] { return valueOf(status, "settled_vertices") == "5"; }))
      << "settled: " << valueOf(status, "settled_vertices");
  EXPECT_EQ(valueOf(status, "images_received"), "6");
  EXPECT_EQ(valueOf(status, "rejected"), "1");  // the corrupt JPEG, and nothing lost
  EXPECT_NE(valueOf(status, "edges"), "0");
}

TEST(AppearanceMapperCompressed, AnUnknownImageTransportStopsTheNode)
{
  // bad_transport_mapper (~image_transport jpeg) must have exited instead of serving ~save.
  EXPECT_FALSE(ros::service::waitForService("bad_transport_mapper/save", ros::Duration(3.0)));
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "appearance_mapper_compressed_rostest");
  return RUN_ALL_TESTS();
}
