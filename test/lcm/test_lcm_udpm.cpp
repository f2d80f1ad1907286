// C++ to C++ over real LCM multicast on the loopback-scoped provider (ttl=0).
#include <gtest/gtest.h>
#include <unistd.h>

#include "lcm_test_support.h"
#include "wifi_map_merge/lcm/lcm_transport.h"

namespace wifi_map_merge::lcm_link::test
{
/// A port of its own per test process, so concurrent runs do not hear each other.
std::string uniqueUrl(int offset)
{
  const int port = 20000 + static_cast<int>(::getpid() % 20000) * 2 + offset;
  return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0";
}

TEST(LcmUdpm, SenderToReceiverAndResultBack)
{
  const std::string url = uniqueUrl(0);
  LcmTransport camera_side(url);
  LcmTransport merger_side(url);
  const Bytes key(24, 0x33);
  SenderOptions sender_options;
  sender_options.robot_id = "udpm_cam";
  sender_options.key = key;
  sender_options.heartbeat_period = 0.05;
  sender_options.channels = Channels::withPrefix("T_");
  ReceiverOptions receiver_options;
  receiver_options.key = key;
  receiver_options.resend_initial_backoff = 0.05;
  receiver_options.channels = Channels::withPrefix("T_");
  VertexSender sender(camera_side, sender_options);
  VertexReceiver receiver(merger_side, receiver_options);
  std::vector<ReceivedVertex> delivered;
  receiver.onVertex([&](const ReceivedVertex& vertex) { delivered.push_back(vertex); });
  const VertexId count = 30;
  for (VertexId id = 0; id < count; ++id)
    sender.publishVertex(makeVertex(id), makeEdges(id), id == 0 ? fakeJpeg(20000) : Bytes{});
  bool published = false;
  for (int i = 0; i < 2000 && !sender.latestResult(); ++i)
  {
    merger_side.handleTimeout(5);
    camera_side.handleTimeout(1);
    sender.poll();
    receiver.poll();
    if (!published && delivered.size() == count)
    {
      VertexPlacement placement;
      placement.id = 3;
      placement.grid_map = "lab";
      placement.position = {1.0, 2.0};
      placement.overlap_confidence = 0.9;
      receiver.publishResult(delivered[0].stream, {placement});
      published = true;
    }
  }
  ASSERT_EQ(delivered.size(), count);
  EXPECT_EQ(delivered[0].thumbnail_jpeg.size(), 20000u);
  EXPECT_EQ(delivered[0].stream.robot_id, "udpm_cam");
  ASSERT_TRUE(sender.latestResult().has_value());
  ASSERT_EQ(sender.latestResult()->placements.size(), 1u);
  EXPECT_EQ(sender.latestResult()->placements[0].grid_map, "lab");
  EXPECT_DOUBLE_EQ(sender.latestResult()->placements[0].position.y(), 2.0);
  EXPECT_EQ(receiver.counters().rejected_auth, 0u);
}

TEST(LcmUdpm, LoopThreadDeliversToo)
{
  const std::string url = uniqueUrl(1);
  LcmTransport camera_side(url);
  LcmTransport merger_side(url);
  SenderOptions sender_options;
  sender_options.robot_id = "loop_cam";
  sender_options.heartbeat_period = 0.05;
  VertexSender sender(camera_side, sender_options);
  VertexReceiver receiver(merger_side, ReceiverOptions{});
  std::mutex mutex;
  std::condition_variable arrived;
  std::size_t delivered = 0;
  receiver.onVertex(
      [&](const ReceivedVertex&)
      {
        std::lock_guard<std::mutex> lock(mutex);
        ++delivered;
        arrived.notify_all();
      });
  LcmLoop merger_loop(
      merger_side, [&] { receiver.poll(); }, 10);
  LcmLoop camera_loop(
      camera_side, [&] { sender.poll(); }, 10);
  for (VertexId id = 0; id < 10; ++id) sender.publishVertex(makeVertex(id), makeEdges(id));
  std::unique_lock<std::mutex> lock(mutex);
  // A bound on the wait, not a speed requirement: resends fill any loss long before.
  arrived.wait_for(lock, std::chrono::seconds(30), [&] { return delivered == 10; });
  EXPECT_EQ(delivered, 10u);
}

}  // namespace wifi_map_merge::lcm_link::test
