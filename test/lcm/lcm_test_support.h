// Test doubles for the LCM link: a simulated network that drops, duplicates and reorders
// packets deterministically from a seed, a manual clock and a logger that records lines.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "wifi_map_merge/lcm/codec.h"
#include "wifi_map_merge/lcm/transport.h"
#include "wifi_map_merge/lcm/vertex_receiver.h"
#include "wifi_map_merge/lcm/vertex_sender.h"

namespace wifi_map_merge::lcm_link::test
{
struct Faults
{
  double drop = 0.0;
  double duplicate = 0.0;
  bool reorder = false;
};

/// Every endpoint sees what any endpoint publishes on the channels it subscribed to, like
/// LCM multicast; packets wait in one queue until deliver() hands them out.
class SimulatedNetwork
{
 public:
  class Endpoint : public Transport
  {
   public:
    explicit Endpoint(SimulatedNetwork& network) : network_(network) {}
    void publish(const std::string& channel, const Bytes& data) override
    {
      if (alive_) network_.send(channel, data);
    }
    void subscribe(const std::string& channel, Handler handler) override
    {
      network_.handlers_[channel].push_back({this, std::move(handler)});
    }
    /// A process killed: it neither sends nor receives from now on, so the object behind
    /// it may be destroyed.
    void kill() { alive_ = false; }
    bool alive() const { return alive_; }

   private:
    SimulatedNetwork& network_;
    bool alive_ = true;
  };

  explicit SimulatedNetwork(unsigned seed = 1, Faults faults = {}) : random_(seed), faults_(faults)
  {
  }
  Endpoint& endpoint()
  {
    endpoints_.emplace_back(*this);
    return endpoints_.back();
  }
  /// Delivers what is queued now (not what handlers publish meanwhile); returns the count.
  std::size_t deliver()
  {
    std::deque<Packet> batch;
    batch.swap(queue_);
    if (faults_.reorder) std::shuffle(batch.begin(), batch.end(), random_);
    for (const Packet& packet : batch)
      for (auto& [endpoint, handler] : handlers_[packet.channel])
        if (endpoint->alive()) handler(packet.channel, packet.data.data(), packet.data.size());
    return batch.size();
  }
  /// Injects raw bytes as if a peer had published them.
  void inject(const std::string& channel, const Bytes& data) { queue_.push_back({channel, data}); }
  std::vector<Bytes> published(const std::string& channel) const
  {
    std::vector<Bytes> out;
    for (const auto& packet : log_)
      if (packet.channel == channel) out.push_back(packet.data);
    return out;
  }
  std::size_t dropped() const { return dropped_; }
  /// Whether each packet of `channel` (in published() order) was dropped.
  std::vector<bool> droppedFlags(const std::string& channel) const
  {
    std::vector<bool> out;
    for (const auto& packet : log_)
      if (packet.channel == channel) out.push_back(packet.dropped);
    return out;
  }
  void setFaults(Faults faults) { faults_ = faults; }

 private:
  struct Packet
  {
    std::string channel;
    Bytes data;
    bool dropped = false;
  };
  void send(const std::string& channel, const Bytes& data)
  {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const bool drop = unit(random_) < faults_.drop;
    log_.push_back({channel, data, drop});
    if (drop)
    {
      ++dropped_;
      return;
    }
    queue_.push_back({channel, data});
    if (unit(random_) < faults_.duplicate) queue_.push_back({channel, data});
  }

  std::mt19937 random_;
  Faults faults_;
  std::deque<Endpoint> endpoints_;
  std::map<std::string, std::vector<std::pair<Endpoint*, Transport::Handler>>> handlers_;
  std::deque<Packet> queue_;
  std::vector<Packet> log_;
  std::size_t dropped_ = 0;
};

struct ManualClock
{
  double now = 1000.0;
  Clock clock()
  {
    return [this] { return now; };
  }
};

struct RecordingLogger
{
  std::vector<std::string> lines;
  Logger logger()
  {
    return [this](LogLevel level, const std::string& text)
    {
      if (level != LogLevel::kDebug) lines.push_back(text);
    };
  }
};

/// A vertex with a few readings that depend on its id.
inline AppearanceVertex makeVertex(VertexId id)
{
  AppearanceVertex vertex;
  vertex.id = id;
  vertex.stamp = 10.0 + 0.5 * static_cast<double>(id);
  for (int k = 0; k < 3; ++k)
  {
    char bssid[18];
    std::snprintf(bssid, sizeof(bssid), "a4:2b:8c:00:%02x:%02x", k, static_cast<int>(id % 256));
    vertex.readings.push_back({bssid, -40.0 - static_cast<double>((id * 7 + k * 13) % 70)});
  }
  return vertex;
}

/// Edges of vertex id to its one or two predecessors.
inline std::vector<AppearanceEdge> makeEdges(VertexId id)
{
  std::vector<AppearanceEdge> edges;
  if (id >= 1) edges.push_back({id, id - 1, 100.0 + static_cast<double>(id)});
  if (id >= 3) edges.push_back({id - 3, id, 20.0});
  return edges;
}

inline Bytes fakeJpeg(std::size_t size)
{
  Bytes jpeg(size, 0x42);
  const std::uint8_t head[] = {0xFF, 0xD8, 0xFF, 0xE0};
  for (std::size_t i = 0; i < 4 && i < size; ++i) jpeg[i] = head[i];
  return jpeg;
}

}  // namespace wifi_map_merge::lcm_link::test
