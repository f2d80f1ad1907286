// A merger killed and started again while a camera robot keeps running: the robot
// must end with the restarted merger's result, although the new session starts with no
// memory of the result ids it used before.
#include <gtest/gtest.h>

#include <numeric>

#include "lcm_link_fixture.h"

namespace wifi_map_merge::lcm_link::test
{
namespace
{
const StreamKey kCam{"cam1", 100};

/// Placements of vertices 0..count-1; `tag` tells whose result it is (x = tag + id).
std::vector<VertexPlacement> placements(VertexId count, double tag)
{
  std::vector<VertexPlacement> out;
  for (VertexId id = 0; id < count; ++id)
  {
    VertexPlacement placement;
    placement.id = id;
    placement.grid_map = "lab";
    placement.position = {tag + static_cast<double>(id), 1.0};
    placement.overlap_confidence = 0.5;
    placement.position_sigma = 1.0;
    out.push_back(placement);
  }
  return out;
}

/// Every placement of the robot's latest result has this tag.
bool latestHasTag(const VertexSender& sender, double tag)
{
  const auto result = sender.latestResult();
  if (!result || result->placements.empty()) return false;
  return std::all_of(result->placements.begin(), result->placements.end(),
                     [tag](const VertexPlacement& p)
                     { return p.position.x() == tag + static_cast<double>(p.id); });
}

/// Ten vertices delivered, then six results of the first merger (session 7), the last one
/// acknowledged by the robot's heartbeat.
void runFirstMerger(Link& link)
{
  sendGraph(*link.sender, 10);
  link.network.deliver();
  for (int i = 0; i < 6; ++i)
  {
    link.receiver->publishResult(kCam, placements(10, 100.0));
    link.network.deliver();
  }
  link.runUntil([&] { return link.receiver->streams().at(0).result_id_received == 6; }, 20);
  ASSERT_EQ(link.receiver->streams().at(0).result_id_received, 6);
  ASSERT_EQ(link.sender->latestResult()->result_id, 6);
}

/// Then that merger is killed and session 8 starts.
void runFirstMergerThenRestart(Link& link)
{
  runFirstMerger(link);
  link.restartReceiver(8);
}

/// The robot's next vertex reaches the new merger (which now knows the stream) before any
/// heartbeat does.
void sendNextVertex(Link& link)
{
  link.sender->publishVertex(makeVertex(10), {{10, 9, 1.0}});
  link.network.deliver();
  ASSERT_EQ(link.receiver->streams().size(), 1u);
}
}  // namespace

TEST(LcmRestart, SenderTakesARestartedMergersResultDespiteItsSmallerId)
{
  Link link;
  runFirstMergerThenRestart(link);
  sendNextVertex(link);
  // No heartbeat yet: the new merger cannot know the robot holds id 6, and starts at 1.
  EXPECT_EQ(link.receiver->publishResult(kCam, placements(11, 200.0)), 1);
  link.network.deliver();
  const auto result = link.sender->latestResult();
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->merger, (StreamKey{"merger", 8}));
  EXPECT_EQ(result->result_id, 1);
  EXPECT_EQ(result->placements.size(), 11u);
  EXPECT_TRUE(latestHasTag(*link.sender, 200.0));
  link.runUntil([&] { return link.receiver->streams().at(0).result_id_received == 1; }, 20);
  EXPECT_EQ(link.receiver->streams().at(0).result_id_received, 1);
}

TEST(LcmRestart, RestartedMergerNumbersItsResultsAboveWhatTheRobotHolds)
{
  Link link;
  runFirstMergerThenRestart(link);
  link.sender->publishHeartbeat();  // tells the new merger the robot holds result 6
  link.network.deliver();
  ASSERT_EQ(link.receiver->streams().at(0).result_id_received, 6);
  EXPECT_EQ(link.receiver->publishResult(kCam, placements(10, 200.0)), 7);
  link.network.deliver();
  EXPECT_EQ(link.sender->latestResult()->result_id, 7);
  EXPECT_TRUE(latestHasTag(*link.sender, 200.0));
}

TEST(LcmRestart, RestartedMergerOutbidsAnOldResultTheRobotStillReports)
{
  Link link;
  runFirstMergerThenRestart(link);
  sendNextVertex(link);
  link.network.setFaults(Faults{1.0, 0.0, false});
  EXPECT_EQ(link.receiver->publishResult(kCam, placements(11, 200.0)), 1);  // lost
  link.network.setFaults(Faults{});
  // The robot's heartbeats report 6, larger than the new merger's 1: it sends its result
  // again under 7 instead of taking 6 for an acknowledgement of 1.
  link.runUntil([&] { return latestHasTag(*link.sender, 200.0); }, 40);
  EXPECT_TRUE(latestHasTag(*link.sender, 200.0));
  EXPECT_EQ(link.sender->latestResult()->result_id, 7);
  link.runUntil([&] { return link.receiver->streams().at(0).result_id_received == 7; }, 20);
  EXPECT_EQ(link.receiver->streams().at(0).result_id, 7);
  EXPECT_EQ(link.receiver->streams().at(0).result_id_received, 7);
}

TEST(LcmRestart, PartsOfTwoMergerSessionsWithTheSameIdAreNeverMixed)
{
  Limits limits;
  limits.max_placements_per_part = 4;  // 10 placements: 3 parts
  Link link(1, Faults{}, limits);
  runFirstMerger(link);
  // The first merger's result 7 gets out only its part 0 before the merger is killed.
  link.network.setFaults(Faults{1.0, 0.0, false});
  ASSERT_EQ(link.receiver->publishResult(kCam, placements(10, 150.0)), 7);
  const auto old_parts = link.network.published("WMM_RESULT");
  link.restartReceiver(8);
  link.network.setFaults(Faults{});
  link.network.inject("WMM_RESULT", old_parts[old_parts.size() - 3]);
  link.network.deliver();
  EXPECT_EQ(link.sender->latestResult()->result_id, 6);

  // The new merger hears the heartbeat (6) and publishes its own result 7; only its parts 1
  // and 2 arrive. Mixed with the old part 0 they would make a result of neither merger.
  link.sender->publishHeartbeat();
  link.network.deliver();
  link.network.setFaults(Faults{1.0, 0.0, false});
  ASSERT_EQ(link.receiver->publishResult(kCam, placements(10, 200.0)), 7);
  const auto new_parts = link.network.published("WMM_RESULT");
  link.network.setFaults(Faults{});
  link.network.inject("WMM_RESULT", new_parts[new_parts.size() - 2]);
  link.network.inject("WMM_RESULT", new_parts[new_parts.size() - 1]);
  link.network.deliver();
  EXPECT_EQ(link.sender->latestResult()->result_id, 6);
  EXPECT_TRUE(latestHasTag(*link.sender, 100.0));

  link.runUntil([&] { return latestHasTag(*link.sender, 200.0); }, 40);
  EXPECT_TRUE(latestHasTag(*link.sender, 200.0));
  EXPECT_EQ(link.sender->latestResult()->merger, (StreamKey{"merger", 8}));
}

TEST(LcmRestart, WhatTheJournalHoldsIsNeverAskedForAgain)
{
  Link link;
  // The first merger got vertices 0..49 and journaled them; this one starts from its journal.
  std::vector<std::int64_t> journaled(50);
  std::iota(journaled.begin(), journaled.end(), 0);
  link.receiver->addDelivered(kCam, journaled);
  ASSERT_EQ(link.receiver->streams().size(), 1u);
  EXPECT_FALSE(link.receiver->streams()[0].heard);
  link.network.setFaults(Faults{1.0, 0.0, false});
  sendGraph(*link.sender, 50);
  link.network.setFaults(Faults{});
  for (VertexId id = 50; id < 100; ++id)
    link.sender->publishVertex(makeVertex(id), {{id, id - 1, 1.0}});
  link.network.deliver();
  EXPECT_EQ(link.delivered.size(), 50u);  // 50..99, none waits for a journaled target
  link.runUntil([&] { return allInSync(*link.receiver); }, 20);
  EXPECT_TRUE(allInSync(*link.receiver));
  EXPECT_TRUE(link.receiver->streams()[0].heard);
  const ReceiverCounters counters = link.receiver->counters();
  EXPECT_EQ(counters.resend_requests_sent, 0u);
  EXPECT_EQ(counters.resend_ids_requested, 0u);
  EXPECT_EQ(link.delivered.size(), 50u);
}

}  // namespace wifi_map_merge::lcm_link::test
