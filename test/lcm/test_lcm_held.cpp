// Held vertices (waiting for an edge's target) are bounded per stream, per robot and in
// total, the oldest going first; a receiver without a team key accepts a bounded number of
// robots (a stranger's vertices with edges to ids never sent filled the memory).
#include <gtest/gtest.h>

#include "lcm_link_fixture.h"

namespace wifi_map_merge::lcm_link::test
{
namespace
{
/// A vertex of (robot, session) whose edge points to an id its sender never sent.
Bytes stranded(const std::string& robot, std::int64_t session, std::int64_t id,
               const Bytes& key = {})
{
  wmm::vertex_t message;
  message.header.robot_id = robot;
  message.header.session_id = session;
  message.header.sequence = id + 1;
  message.header.tag_size = 0;
  message.vertex_id = id + 1000000;
  message.stamp = 1.0;
  message.num_readings = 0;
  message.thumbnail_size = 0;
  message.num_edges = 1;
  message.edge_target = {id};
  message.edge_weight = {1.0};
  return encodeSigned(message, Authenticator(key));
}

struct Receiver
{
  explicit Receiver(Limits limits, Bytes key = {})
  {
    ReceiverOptions options;
    options.session_id = 7;
    options.limits = limits;
    options.key = std::move(key);
    options.clock = clock.clock();
    options.logger = log.logger();
    receiver = std::make_unique<VertexReceiver>(network.endpoint(), options);
  }
  std::size_t held(const std::string& robot = "") const
  {
    std::size_t total = 0;
    for (const StreamStatus& s : receiver->streams())
      if (robot.empty() || s.stream.robot_id == robot) total += s.held;
    return total;
  }
  std::size_t heldIn(const StreamKey& key) const
  {
    for (const StreamStatus& s : receiver->streams())
      if (s.stream == key) return s.held;
    return 0;
  }

  ManualClock clock;
  RecordingLogger log;
  SimulatedNetwork network;
  std::unique_ptr<VertexReceiver> receiver;
};

Limits smallCaps()
{
  Limits limits;
  limits.max_held_vertices = 100;
  limits.max_held_per_robot = 150;
  limits.max_held_total = 200;
  return limits;
}
}  // namespace

TEST(LcmHeld, AFloodOfStrandedVerticesKeepsOnlyTheNewestPerStream)
{
  Receiver r(smallCaps());
  for (std::int64_t i = 0; i < 5000; ++i) r.network.inject("WMM_VERTEX", stranded("x", 1, i));
  r.network.deliver();
  EXPECT_EQ(r.held(), 100u);
  const ReceiverCounters counters = r.receiver->counters();
  EXPECT_EQ(counters.held, 5000u);
  EXPECT_EQ(counters.held_dropped, 4900u);
  EXPECT_EQ(counters.delivered, 0u);
  // One log line for the first drop and one per thousand after, not one per drop.
  EXPECT_LE(r.log.lines.size(), 10u);
}

TEST(LcmHeld, OneRobotsSessionsShareItsBoundAndTheOldestGoFirst)
{
  Receiver r(smallCaps());
  for (std::int64_t i = 0; i < 100; ++i) r.network.inject("WMM_VERTEX", stranded("x", 1, i));
  r.network.deliver();
  for (std::int64_t i = 0; i < 100; ++i) r.network.inject("WMM_VERTEX", stranded("x", 2, i));
  r.network.deliver();
  EXPECT_EQ(r.held("x"), 150u);
  EXPECT_EQ(r.heldIn({"x", 1}), 50u);  // the older session's first 50 went
  EXPECT_EQ(r.heldIn({"x", 2}), 100u);
  EXPECT_EQ(r.receiver->counters().held_dropped, 50u);
}

TEST(LcmHeld, AllRobotsShareTheTotalBound)
{
  Receiver r(smallCaps());
  for (const char* robot : {"a", "b", "c"})
    for (std::int64_t i = 0; i < 100; ++i) r.network.inject("WMM_VERTEX", stranded(robot, 1, i));
  r.network.deliver();
  EXPECT_EQ(r.held(), 200u);
  EXPECT_EQ(r.held("a"), 0u);  // the oldest
  EXPECT_EQ(r.held("b"), 100u);
  EXPECT_EQ(r.held("c"), 100u);
}

TEST(LcmHeld, WithoutAKeyOnlySoManyRobotsGetAStream)
{
  Limits limits;
  limits.max_streams_without_key = 3;
  Receiver keyless(limits);
  for (const char* robot : {"a", "b", "c", "d", "e"})
    keyless.network.inject("WMM_VERTEX", stranded(robot, 1, 0));
  keyless.network.inject("WMM_VERTEX", stranded("a", 2, 0));  // a restart is not a new robot
  keyless.network.deliver();
  EXPECT_EQ(keyless.receiver->streams().size(), 4u);
  EXPECT_EQ(keyless.receiver->counters().rejected_limits, 2u);

  const Bytes key(32, 'k');
  Receiver keyed(limits, key);
  for (const char* robot : {"a", "b", "c", "d", "e"})
    keyed.network.inject("WMM_VERTEX", stranded(robot, 1, 0, key));
  keyed.network.deliver();
  EXPECT_EQ(keyed.receiver->streams().size(), 5u);
}

TEST(LcmHeld, ACameraRobotLosesNothingWhenItsHeldVerticesAreDropped)
{
  Limits limits;
  limits.max_held_vertices = 10;
  Link link(1, Faults{}, limits);
  link.network.setFaults(Faults{1.0, 0.0, false});
  link.sender->publishVertex(makeVertex(0), {});  // lost: every later vertex waits for it
  link.network.setFaults(Faults{});
  for (VertexId id = 1; id < 60; ++id)
    link.sender->publishVertex(makeVertex(id), {{id, id - 1, 1.0}});
  link.network.deliver();
  EXPECT_EQ(link.receiver->streams().at(0).held, 10u);
  EXPECT_EQ(link.receiver->counters().held_dropped, 49u);
  link.runUntil([&] { return link.delivered.size() == 60 && allInSync(*link.receiver); }, 400);
  const auto counts = link.deliveryCounts();
  ASSERT_EQ(counts.size(), 60u);
  for (const auto& [id, times] : counts) EXPECT_EQ(times, 1) << "vertex " << id;
}

TEST(LcmHeld, ZeroBoundsAreRefusedNamingTheLimit)
{
  for (std::size_t Limits::*field : {&Limits::max_held_vertices, &Limits::max_held_per_robot,
                                     &Limits::max_held_total, &Limits::max_streams_without_key})
  {
    Limits limits;
    limits.*field = 0;
    SimulatedNetwork network;
    ReceiverOptions options;
    options.limits = limits;
    try
    {
      VertexReceiver receiver(network.endpoint(), options);
      ADD_FAILURE() << "accepted";
    }
    catch (const std::invalid_argument& error)
    {
      EXPECT_NE(std::string(error.what()).find("ReceiverOptions.limits.max_"), std::string::npos)
          << error.what();
    }
  }
}

}  // namespace wifi_map_merge::lcm_link::test
