// VertexSender and VertexReceiver over the simulated network: exactly-once delivery under
// loss, duplication and reordering; held edges; sessions; results.
#include <gtest/gtest.h>

#include <set>

#include "lcm_link_fixture.h"

namespace wifi_map_merge::lcm_link::test
{

TEST(LcmLink, PerfectNetworkDeliversVerticesEdgesAndThumbnails)
{
  Link link;
  for (VertexId id = 0; id < 20; ++id)
    link.sender->publishVertex(makeVertex(id), makeEdges(id), id == 5 ? fakeJpeg(2000) : Bytes{});
  link.network.deliver();
  ASSERT_EQ(link.delivered.size(), 20u);
  for (VertexId id = 0; id < 20; ++id)
  {
    const ReceivedVertex& got = link.delivered[id];
    EXPECT_EQ(got.stream.robot_id, "cam1");
    EXPECT_EQ(got.stream.session_id, 100);
    EXPECT_EQ(got.vertex.id, id);
    EXPECT_DOUBLE_EQ(got.vertex.stamp, makeVertex(id).stamp);
    ASSERT_EQ(got.vertex.readings.size(), 3u);
    EXPECT_EQ(got.vertex.readings[1].bssid, makeVertex(id).readings[1].bssid);
    EXPECT_DOUBLE_EQ(got.vertex.readings[2].rssi, makeVertex(id).readings[2].rssi);
    const auto expected_edges = makeEdges(id);
    ASSERT_EQ(got.edges.size(), expected_edges.size());
    for (const AppearanceEdge& edge : got.edges)
    {
      EXPECT_EQ(edge.source, id);
      EXPECT_LT(edge.target, id);
    }
    EXPECT_EQ(got.thumbnail_jpeg.size(), id == 5 ? 2000u : 0u);
  }
  link.step();  // a heartbeat
  link.network.deliver();
  EXPECT_TRUE(allInSync(*link.receiver));
  EXPECT_EQ(link.receiver->counters().resend_requests_sent, 0u);
  EXPECT_EQ(link.receiver->counters().rejected_malformed, 0u);
}

class LossyLink : public ::testing::TestWithParam<unsigned>
{
};

TEST_P(LossyLink, EveryVertexArrivesExactlyOnceAndTheResultComesBack)
{
  Limits limits;
  limits.max_placements_per_part = 16;  // a result in many parts, some of them lost
  Link link(GetParam(), Faults{0.2, 0.1, true}, limits);
  const VertexId count = 150;
  for (VertexId id = 0; id < count; ++id)
  {
    link.sender->publishVertex(makeVertex(id), makeEdges(id));
    if (id % 10 == 9) link.step();  // vertices and heartbeats interleave, as on a robot
  }
  link.runUntil([&] { return link.delivered.size() >= count && allInSync(*link.receiver); });
  const auto counts = link.deliveryCounts();
  ASSERT_EQ(counts.size(), count);
  for (const auto& [id, times] : counts) EXPECT_EQ(times, 1) << "vertex " << id;
  EXPECT_EQ(link.delivered.size(), count);
  EXPECT_GT(link.network.dropped(), 0u);
  const ReceiverCounters counters = link.receiver->counters();
  EXPECT_GT(counters.resend_requests_sent, 0u);
  EXPECT_GT(counters.duplicates + counters.replayed, 0u);
  EXPECT_EQ(counters.rejected_malformed + counters.rejected_auth, 0u);
  // Every delivered edge points to a vertex delivered before it.
  std::set<VertexId> seen;
  for (const auto& vertex : link.delivered)
  {
    for (const auto& edge : vertex.edges)
      EXPECT_EQ(seen.count(edge.target), 1u) << vertex.vertex.id << "->" << edge.target;
    EXPECT_EQ(vertex.edges.size(), makeEdges(vertex.vertex.id).size());
    seen.insert(vertex.vertex.id);
  }

  std::vector<VertexPlacement> placements;
  for (VertexId id = 0; id < count; ++id)
  {
    VertexPlacement placement;
    placement.id = id;
    placement.grid_map = id % 3 == 0 ? "" : "lab";
    placement.position = {0.5 * static_cast<double>(id), 2.0};
    placement.overlap_confidence = 0.75;
    placement.position_sigma = 1.5;
    placements.push_back(placement);
  }
  const StreamKey stream{"cam1", 100};
  const std::int64_t result_id = link.receiver->publishResult(stream, placements);
  int results = 0;
  link.sender->onResult([&](const MergeResult&) { ++results; });
  link.runUntil(
      [&]
      {
        const auto status = link.receiver->streams();
        return status.size() == 1 && status[0].result_id_received == result_id;
      });
  const auto result = link.sender->latestResult();
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(results, 1);
  EXPECT_EQ(result->result_id, result_id);
  ASSERT_EQ(result->placements.size(), count);
  for (const VertexPlacement& placement : result->placements)
  {
    EXPECT_EQ(placement.appearance_map, "cam1");
    EXPECT_EQ(placement.placed(), placement.id % 3 != 0);
    if (placement.placed())
    {
      EXPECT_DOUBLE_EQ(placement.position.x(), 0.5 * static_cast<double>(placement.id));
    }
    EXPECT_DOUBLE_EQ(placement.overlap_confidence, 0.75);
    EXPECT_DOUBLE_EQ(placement.position_sigma, 1.5);
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, LossyLink, ::testing::Values(1u, 2u, 3u, 4u, 5u));

TEST(LcmLink, SparseIdsWithPagedHeartbeatsAllArrive)
{
  Limits limits;
  limits.max_ranges_per_message = 4;  // 60 ranges: heartbeats come in 15 pages
  Link link(11, Faults{0.2, 0.05, true}, limits);
  sendGraph(*link.sender, 60, 3);
  link.runUntil([&] { return link.delivered.size() >= 60 && allInSync(*link.receiver); });
  const auto counts = link.deliveryCounts();
  ASSERT_EQ(counts.size(), 60u);
  for (const auto& [id, times] : counts)
  {
    EXPECT_EQ(id % 3, 0u);
    EXPECT_EQ(times, 1);
  }
  EXPECT_TRUE(allInSync(*link.receiver));
}

TEST(LcmLink, LostLastVertexIsFoundFromTheHeartbeat)
{
  Link link;
  sendGraph(*link.sender, 5);
  link.network.setFaults(Faults{1.0, 0.0, false});
  link.sender->publishVertex(makeVertex(5), {{5, 4, 9.0}});
  link.network.setFaults(Faults{});
  link.network.deliver();
  ASSERT_EQ(link.delivered.size(), 5u);
  link.runUntil([&] { return link.delivered.size() == 6; }, 100);
  ASSERT_EQ(link.delivered.size(), 6u);
  EXPECT_EQ(link.delivered.back().vertex.id, 5u);
  const ReceiverCounters counters = link.receiver->counters();
  EXPECT_GE(counters.resend_requests_sent, 1u);
  EXPECT_EQ(counters.resend_ids_requested, counters.resend_requests_sent);  // only vertex 5
}

TEST(LcmLink, VertexWaitsForTheTargetOfItsEdge)
{
  Link link;
  link.sender->publishVertex(makeVertex(0), {});
  link.sender->publishVertex(makeVertex(1), {{1, 0, 5.0}});
  link.sender->publishVertex(makeVertex(2), {{2, 1, 6.0}, {2, 0, 7.0}});
  const auto packets = link.network.published("WMM_VERTEX");
  ASSERT_EQ(packets.size(), 3u);
  Link fresh;  // a receiver that gets the same packets in the order 2, 1, 0
  for (int i = 2; i >= 0; --i)
  {
    fresh.network.inject("WMM_VERTEX", packets[static_cast<std::size_t>(i)]);
    fresh.network.deliver();
    if (i > 0)
    {
      EXPECT_TRUE(fresh.delivered.empty());
    }
  }
  ASSERT_EQ(fresh.delivered.size(), 3u);
  EXPECT_EQ(fresh.delivered[0].vertex.id, 0u);
  EXPECT_EQ(fresh.delivered[1].vertex.id, 1u);
  EXPECT_EQ(fresh.delivered[2].vertex.id, 2u);
  EXPECT_EQ(fresh.delivered[2].edges.size(), 2u);
  EXPECT_EQ(fresh.receiver->counters().held, 2u);
}

TEST(LcmLink, EdgeToAVertexNeverSentIsDroppedAfterTheHeartbeat)
{
  Link link;
  link.sender->publishVertex(makeVertex(0), {});
  link.network.deliver();
  // A peer (same stream, later sequence) claims an edge to vertex 3, which was never sent.
  wmm::vertex_t forged;
  forged.header.robot_id = "cam1";
  forged.header.session_id = 100;
  forged.header.sequence = 50;
  forged.vertex_id = 4;
  forged.stamp = 1.0;
  forged.num_readings = 0;
  forged.thumbnail_size = 0;
  forged.num_edges = 2;
  forged.edge_target = {0, 3};
  forged.edge_weight = {1.0, 2.0};
  link.network.inject("WMM_VERTEX", encodeSigned(forged, Authenticator()));
  link.network.deliver();
  ASSERT_EQ(link.delivered.size(), 1u);  // vertex 4 is held
  // The sender's sequence is far behind 50 but inside the replay window: accepted.
  link.runUntil([&] { return link.delivered.size() == 2; }, 20);
  ASSERT_EQ(link.delivered.size(), 2u);
  EXPECT_EQ(link.delivered[1].vertex.id, 4u);
  ASSERT_EQ(link.delivered[1].edges.size(), 1u);
  EXPECT_EQ(link.delivered[1].edges[0].target, 0u);
  EXPECT_EQ(link.receiver->counters().edges_rejected, 1u);
}

TEST(LcmLink, NewSessionIsKeptApartAndSupersedesTheOldOne)
{
  Link link;
  std::vector<std::pair<StreamKey, std::optional<StreamKey>>> sessions;
  link.receiver->onSession([&](const StreamKey& stream, const std::optional<StreamKey>& old)
                           { sessions.emplace_back(stream, old); });
  sendGraph(*link.sender, 10);
  link.network.deliver();
  // The old process loses its last vertex, then the robot restarts with a new session.
  link.network.setFaults(Faults{1.0, 0.0, false});
  link.sender->publishVertex(makeVertex(10), {{10, 9, 1.0}});
  link.network.setFaults(Faults{});
  const auto old_packets = link.network.published("WMM_VERTEX");

  SenderOptions options;
  options.robot_id = "cam1";
  options.session_id = 200;
  options.clock = link.clock.clock();
  options.logger = link.sender_log.logger();
  VertexSender restarted(link.network.endpoint(), options);
  // The old sender object stays (its handlers are subscribed) but is never polled again.
  for (VertexId id = 0; id < 4; ++id)
  {
    AppearanceVertex vertex = makeVertex(id);
    vertex.stamp = 500.0 + static_cast<double>(id);
    restarted.publishVertex(vertex, {});
  }
  link.network.deliver();
  ASSERT_EQ(link.delivered.size(), 14u);
  std::map<std::int64_t, int> per_session;
  for (const auto& vertex : link.delivered)
  {
    ++per_session[vertex.stream.session_id];
    if (vertex.stream.session_id == 200)
      EXPECT_GE(vertex.vertex.stamp, 500.0);
    else
      EXPECT_LT(vertex.vertex.stamp, 500.0);
  }
  EXPECT_EQ(per_session[100], 10);
  EXPECT_EQ(per_session[200], 4);
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_FALSE(sessions[0].second.has_value());
  EXPECT_EQ(sessions[1].first, (StreamKey{"cam1", 200}));
  ASSERT_TRUE(sessions[1].second.has_value());
  EXPECT_EQ(*sessions[1].second, (StreamKey{"cam1", 100}));

  // The old stream's late vertex still lands in the old stream only; no resend requests go
  // to the superseded session.
  link.network.inject("WMM_VERTEX", old_packets.back());
  for (int i = 0; i < 8; ++i)
  {
    link.clock.now += 0.5;
    restarted.poll();
    link.receiver->poll();
    link.network.deliver();
  }
  ASSERT_EQ(link.delivered.size(), 15u);
  EXPECT_EQ(link.delivered.back().stream.session_id, 100);
  EXPECT_EQ(link.delivered.back().vertex.id, 10u);
  for (const Bytes& request : link.network.published("WMM_RESEND"))
  {
    wmm::resend_request_t decoded;
    ASSERT_EQ(decoded.decode(request.data(), 0, static_cast<int>(request.size())),
              static_cast<int>(request.size()));
    EXPECT_EQ(decoded.target_session_id, 200);
  }
  for (const auto& status : link.receiver->streams())
    EXPECT_EQ(status.superseded, status.stream.session_id == 100);
  EXPECT_EQ(link.receiver->counters().sessions_superseded, 1u);
}

TEST(LcmLink, OversizedThumbnailIsDroppedAndTheVertexStillSent)
{
  Link link;
  link.sender->publishVertex(makeVertex(0), {}, fakeJpeg(40000));
  link.sender->publishVertex(makeVertex(1), {}, fakeJpeg(30000));
  link.network.deliver();
  ASSERT_EQ(link.delivered.size(), 2u);
  EXPECT_TRUE(link.delivered[0].thumbnail_jpeg.empty());
  EXPECT_EQ(link.delivered[1].thumbnail_jpeg, fakeJpeg(30000));
  EXPECT_EQ(link.sender->counters().thumbnails_dropped, 1u);
  EXPECT_EQ(link.sender_log.lines.size(), 1u);
  for (const Bytes& packet : link.network.published("WMM_VERTEX"))
    EXPECT_LE(packet.size(), Limits().max_message_bytes);
}

TEST(LcmLink, SenderRefusesVerticesThatBreakTheContract)
{
  Link link;
  link.sender->publishVertex(makeVertex(3), {});
  EXPECT_THROW(link.sender->publishVertex(makeVertex(3), {}), std::invalid_argument);
  EXPECT_THROW(link.sender->publishVertex(makeVertex(4), {{4, 2, 1.0}}), std::invalid_argument);
  EXPECT_THROW(link.sender->publishVertex(makeVertex(2), {{2, 3, 1.0}}), std::invalid_argument);
  EXPECT_THROW(link.sender->publishVertex(makeVertex(5), {{5, 3, 0.0}}), std::invalid_argument);
  AppearanceVertex loud = makeVertex(6);
  loud.readings[0].rssi = 3.0;
  EXPECT_THROW(link.sender->publishVertex(loud, {}), std::invalid_argument);
  EXPECT_THROW(link.sender->publishVertex(makeVertex(7), {}, Bytes(100, 1)), std::invalid_argument);
  EXPECT_EQ(link.sender->journalSize(), 1u);
  SenderOptions bad;
  bad.robot_id = "Cam 1";
  SimulatedNetwork network;
  EXPECT_THROW(VertexSender(network.endpoint(), bad), std::invalid_argument);
}

}  // namespace wifi_map_merge::lcm_link::test
