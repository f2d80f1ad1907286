// The link of test_lcm_link.cpp and test_lcm_restart.cpp: one camera robot (cam1, session
// 100) and one merger (session 7) on a simulated network, with a manual clock.
#pragma once

#include <algorithm>
#include <map>
#include <memory>
#include <vector>

#include "lcm_test_support.h"

namespace wifi_map_merge::lcm_link::test
{
struct Link
{
  explicit Link(unsigned seed = 1, Faults faults = {}, Limits limits = {}, Bytes key = {})
      : network(seed, faults)
  {
    SenderOptions sender_options;
    sender_options.robot_id = "cam1";
    sender_options.session_id = 100;
    sender_options.heartbeat_period = 1.0;
    sender_options.limits = limits;
    sender_options.key = key;
    sender_options.clock = clock.clock();
    sender_options.logger = sender_log.logger();
    receiver_options.session_id = 7;
    receiver_options.limits = limits;
    receiver_options.key = key;
    receiver_options.clock = clock.clock();
    receiver_options.logger = receiver_log.logger();
    sender = std::make_unique<VertexSender>(network.endpoint(), sender_options);
    startReceiver();
  }

  /// The merger killed (it sends and hears nothing more) and started again with a new
  /// session, knowing nothing of the link (what it journaled is the merger's business).
  void restartReceiver(std::int64_t session_id)
  {
    receiver_endpoint->kill();
    receiver.reset();
    receiver_options.session_id = session_id;
    startReceiver();
  }

  void startReceiver()
  {
    receiver_endpoint = &network.endpoint();
    receiver = std::make_unique<VertexReceiver>(*receiver_endpoint, receiver_options);
    receiver->onVertex([this](const ReceivedVertex& vertex) { delivered.push_back(vertex); });
  }

  /// One step of 0.25 s: both sides poll, then the network delivers what is queued.
  void step()
  {
    clock.now += 0.25;
    sender->poll();
    receiver->poll();
    network.deliver();
  }

  /// Steps until `done` or max_steps; returns the steps taken.
  template <class Done>
  int runUntil(Done done, int max_steps = 4000)
  {
    int steps = 0;
    while (!done() && steps < max_steps)
    {
      step();
      ++steps;
    }
    return steps;
  }

  std::map<VertexId, int> deliveryCounts() const
  {
    std::map<VertexId, int> counts;
    for (const auto& vertex : delivered) ++counts[vertex.vertex.id];
    return counts;
  }

  ManualClock clock;
  RecordingLogger sender_log;
  RecordingLogger receiver_log;
  SimulatedNetwork network;
  std::unique_ptr<VertexSender> sender;
  ReceiverOptions receiver_options;
  SimulatedNetwork::Endpoint* receiver_endpoint = nullptr;
  std::unique_ptr<VertexReceiver> receiver;
  std::vector<ReceivedVertex> delivered;
};

inline void sendGraph(VertexSender& sender, VertexId count, VertexId stride = 1)
{
  for (VertexId i = 0; i < count; ++i)
  {
    const VertexId id = i * stride;
    std::vector<AppearanceEdge> edges;
    if (i >= 1) edges.push_back({id, id - stride, 50.0 + static_cast<double>(i)});
    sender.publishVertex(makeVertex(id), edges);
  }
}

inline bool allInSync(const VertexReceiver& receiver)
{
  const auto streams = receiver.streams();
  return !streams.empty() && std::all_of(streams.begin(), streams.end(),
                                         [](const StreamStatus& s) { return s.in_sync; });
}

}  // namespace wifi_map_merge::lcm_link::test
