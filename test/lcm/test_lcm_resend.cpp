// Resend requests under a burst (the merger asked for 4-7x more vertices than were
// missing): many camera robots (30) send their graphs at once over a network that loses 20 % of
// the packets and reorders the rest; each lost vertex is sent again about once.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "lcm_test_support.h"

namespace wifi_map_merge::lcm_link::test
{
namespace
{
struct Team
{
  Team(std::size_t robots, unsigned seed) : network(seed, Faults{0.2, 0.0, true})
  {
    for (std::size_t r = 0; r < robots; ++r)
    {
      SenderOptions options;
      options.robot_id = "cam" + std::to_string(r);
      options.session_id = 100 + static_cast<std::int64_t>(r);
      options.clock = clock.clock();
      options.logger = log.logger();
      senders.push_back(std::make_unique<VertexSender>(network.endpoint(), options));
    }
    ReceiverOptions options;
    options.session_id = 7;
    options.clock = clock.clock();
    options.logger = log.logger();
    receiver = std::make_unique<VertexReceiver>(network.endpoint(), options);
    receiver->onVertex([this](const ReceivedVertex& v) { ++delivered[v.stream.robot_id]; });
  }

  void step()
  {
    clock.now += 0.25;
    for (auto& sender : senders) sender->poll();
    receiver->poll();
    network.deliver();
  }

  /// Vertices whose first transmission the network dropped: what the merger must ask for.
  std::size_t lostFirstTransmissions() const
  {
    const auto packets = network.published("WMM_VERTEX");
    const auto dropped = network.droppedFlags("WMM_VERTEX");
    std::set<std::pair<std::string, std::int64_t>> seen;
    std::size_t lost = 0;
    for (std::size_t i = 0; i < packets.size(); ++i)
    {
      wmm::vertex_t message;
      message.decode(packets[i].data(), 0, static_cast<int>(packets[i].size()));
      if (seen.emplace(message.header.robot_id, message.vertex_id).second && dropped[i]) ++lost;
    }
    return lost;
  }

  ManualClock clock;
  RecordingLogger log;
  SimulatedNetwork network;
  std::vector<std::unique_ptr<VertexSender>> senders;
  std::unique_ptr<VertexReceiver> receiver;
  std::map<std::string, std::size_t> delivered;
};
}  // namespace

class ResendBurst : public ::testing::TestWithParam<unsigned>
{
};

TEST_P(ResendBurst, EachLostVertexIsAskedForAboutOnce)
{
  const std::size_t robots = 30;  // the burst: 30 camera robots at once
  const VertexId count = 250;
  Team team(robots, GetParam());
  // A burst: every robot sends its whole graph, a step (a quarter second) every 50 vertices.
  for (VertexId id = 0; id < count; ++id)
  {
    for (auto& sender : team.senders)
      sender->publishVertex(makeVertex(id), id == 0
                                                ? std::vector<AppearanceEdge>{}
                                                : std::vector<AppearanceEdge>{{id, id - 1, 1.0}});
    if (id % 50 == 49) team.step();
  }
  std::size_t steps = 0;
  const auto done = [&]
  {
    for (auto& [robot, n] : team.delivered)
      if (n != count) return false;
    return team.delivered.size() == robots;
  };
  while (!done() && steps++ < 2000) team.step();
  ASSERT_TRUE(done());
  const std::size_t lost = team.lostFirstTransmissions();
  ASSERT_GT(lost, 0u);
  // Vertices the robots sent again. A resend is lost like anything else (so is a request),
  // so at 20 % loss each lost vertex costs 1.25 resends on average when asked for once.
  std::uint64_t resent = 0;
  for (const auto& sender : team.senders) resent += sender->counters().vertices_resent;
  const ReceiverCounters counters = team.receiver->counters();
  const double per_lost = static_cast<double>(resent) / static_cast<double>(lost);
  std::printf(
      "lost %zu, resent %llu (%.2f per lost vertex), asked for %llu in %llu requests, "
      "%llu duplicates\n",
      lost, static_cast<unsigned long long>(resent), per_lost,
      static_cast<unsigned long long>(counters.resend_ids_requested),
      static_cast<unsigned long long>(counters.resend_requests_sent),
      static_cast<unsigned long long>(counters.duplicates));
  EXPECT_LE(per_lost, 1.5);
}

INSTANTIATE_TEST_SUITE_P(Seeds, ResendBurst, ::testing::Values(1u, 2u, 3u));

}  // namespace wifi_map_merge::lcm_link::test
