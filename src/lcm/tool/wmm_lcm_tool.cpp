// wmm_lcm_tool: the link's two ends over real LCM, for manual checks and for the Python
// interoperability tests.
//   send    --dir DIR --robot R      publish appearance_<name>/ DIR as robot R, then wait for
//                                    a merge result covering every vertex and print it
//   receive --count N                receive until N vertices of one stream are delivered,
//                                    print them; --publish-result sends back a made-up result
//                                    (map "lcm_tool", x = id, y = -id) until acknowledged
// Common: --url U, --prefix P, --key FILE, --session S, --max-iterations K (of 50 ms).
// Exit status 0 when the goal was reached, 1 when the iterations ran out, 2 on bad usage.
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <string>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/lcm/auth.h"
#include "wifi_map_merge/lcm/lcm_transport.h"
#include "wifi_map_merge/lcm/vertex_receiver.h"
#include "wifi_map_merge/lcm/vertex_sender.h"

namespace lcm_link = wifi_map_merge::lcm_link;

namespace
{
struct Arguments
{
  std::string command;
  std::map<std::string, std::string> values;
  bool has(const std::string& name) const { return values.count(name) != 0; }
  std::string get(const std::string& name, const std::string& fallback = "") const
  {
    const auto it = values.find(name);
    return it == values.end() ? fallback : it->second;
  }
};

Arguments parse(int argc, char** argv)
{
  Arguments arguments;
  if (argc < 2) throw std::invalid_argument("missing command (send or receive)");
  arguments.command = argv[1];
  for (int i = 2; i < argc; ++i)
  {
    const std::string name = argv[i];
    if (name.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument '" + name + "'");
    if (name == "--publish-result")
      arguments.values[name.substr(2)] = "1";
    else if (i + 1 < argc)
      arguments.values[name.substr(2)] = argv[++i];
    else
      throw std::invalid_argument("option " + name + " needs a value");
  }
  return arguments;
}

lcm_link::Bytes readThumbnail(const std::string& directory, wifi_map_merge::VertexId id)
{
  std::ifstream file(directory + "/images/" + std::to_string(id) + ".jpg", std::ios::binary);
  if (!file) return {};
  return lcm_link::Bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
}

int send(const Arguments& arguments, lcm_link::LcmTransport& transport,
         const lcm_link::Channels& channels, const lcm_link::Bytes& key, long iterations)
{
  const std::string directory = arguments.get("dir");
  const wifi_map_merge::AppearanceMap map = wifi_map_merge::readAppearanceMap(directory, "tool");
  lcm_link::SenderOptions options;
  options.robot_id = arguments.get("robot");
  options.session_id = std::stoll(arguments.get("session", "0"));
  options.channels = channels;
  options.key = key;
  options.heartbeat_period = 0.2;
  lcm_link::VertexSender sender(transport, options);
  // Each edge travels with its larger end, so it always points to an earlier vertex.
  std::map<wifi_map_merge::VertexId, std::vector<wifi_map_merge::AppearanceEdge>> edges_of;
  for (const auto& edge : map.edges) edges_of[std::max(edge.source, edge.target)].push_back(edge);
  std::map<wifi_map_merge::VertexId, const wifi_map_merge::AppearanceVertex*> by_id;
  for (const auto& vertex : map.vertices) by_id[vertex.id] = &vertex;
  for (const auto& [id, vertex] : by_id)
    sender.publishVertex(*vertex, edges_of[id], readThumbnail(directory, id));
  for (long i = 0; i < iterations; ++i)
  {
    transport.handleTimeout(50);
    sender.poll();
    const auto result = sender.latestResult();
    if (result && result->placements.size() == by_id.size())
    {
      for (const auto& placement : result->placements)
        std::cout << "RESULT " << placement.id << "," << placement.grid_map << ","
                  << placement.position.x() << "," << placement.position.y() << ","
                  << placement.overlap_confidence << "\n";
      // Acknowledge at once and for another second: the merger repeats the result until a
      // heartbeat says it arrived, and this process is about to stop sending heartbeats.
      sender.publishHeartbeat();
      for (int linger = 0; linger < 20; ++linger)
      {
        transport.handleTimeout(50);
        sender.poll();
      }
      return 0;
    }
  }
  std::cerr << "wmm_lcm_tool send: no complete result within " << iterations << " iterations\n";
  return 1;
}

void printCounters(const lcm_link::ReceiverCounters& c)
{
  std::cout << "COUNTERS received=" << c.received << " delivered=" << c.delivered
            << " duplicates=" << c.duplicates << " rejected_auth=" << c.rejected_auth
            << " rejected_malformed=" << c.rejected_malformed << " replayed=" << c.replayed
            << " resend_requests_sent=" << c.resend_requests_sent << std::endl;
}

int receive(const Arguments& arguments, lcm_link::LcmTransport& transport,
            const lcm_link::Channels& channels, const lcm_link::Bytes& key, long iterations)
{
  const std::size_t count = std::stoul(arguments.get("count", "1"));
  lcm_link::ReceiverOptions options;
  options.channels = channels;
  options.key = key;
  options.resend_initial_backoff = 0.2;
  lcm_link::VertexReceiver receiver(transport, options);
  std::map<lcm_link::StreamKey, std::size_t> delivered;
  std::optional<lcm_link::StreamKey> done;
  receiver.onVertex(
      [&](const lcm_link::ReceivedVertex& received)
      {
        std::cout << "VERTEX " << received.stream.robot_id << " " << received.stream.session_id
                  << " " << received.vertex.id << " " << received.vertex.stamp;
        for (const auto& reading : received.vertex.readings)
          std::cout << " " << reading.bssid << "=" << reading.rssi;
        for (const auto& edge : received.edges)
          std::cout << " edge:" << edge.target << "=" << edge.weight;
        std::cout << " thumbnail:" << received.thumbnail_jpeg.size() << std::endl;
        if (++delivered[received.stream] == count) done = received.stream;
      });
  bool published = false;
  for (long i = 0; i < iterations; ++i)
  {
    transport.handleTimeout(50);
    receiver.poll();
    if (!done) continue;
    if (!arguments.has("publish-result"))
    {
      printCounters(receiver.counters());
      return 0;
    }
    if (!published)
    {
      std::vector<wifi_map_merge::VertexPlacement> placements;
      for (std::size_t id = 0; id < count; ++id)
      {
        wifi_map_merge::VertexPlacement placement;
        placement.id = id;
        placement.grid_map = "lcm_tool";
        placement.position = {static_cast<double>(id), -static_cast<double>(id)};
        placement.overlap_confidence = 0.5;
        placements.push_back(placement);
      }
      receiver.publishResult(*done, placements);
      published = true;
    }
    for (const auto& status : receiver.streams())
      if (status.stream == *done && status.result_id_received >= status.result_id)
      {
        printCounters(receiver.counters());
        return 0;
      }
  }
  std::cerr << "wmm_lcm_tool receive: goal not reached within " << iterations << " iterations\n";
  printCounters(receiver.counters());
  return 1;
}
}  // namespace

int main(int argc, char** argv)
{
  try
  {
    const Arguments arguments = parse(argc, argv);
    const lcm_link::Channels channels = lcm_link::Channels::withPrefix(arguments.get("prefix"));
    const lcm_link::Bytes key =
        arguments.has("key") ? lcm_link::loadTeamKey(arguments.get("key")) : lcm_link::Bytes{};
    const long iterations = std::stol(arguments.get("max-iterations", "600"));
    lcm_link::LcmTransport transport(arguments.get("url", "udpm://239.255.76.67:7667?ttl=0"));
    if (arguments.command == "send") return send(arguments, transport, channels, key, iterations);
    if (arguments.command == "receive")
      return receive(arguments, transport, channels, key, iterations);
    throw std::invalid_argument("unknown command '" + arguments.command + "'");
  }
  catch (const std::invalid_argument& error)
  {
    std::cerr << "wmm_lcm_tool: " << error.what()
              << "\nusage: wmm_lcm_tool send|receive [options], see the source's head\n";
    return 2;
  }
  catch (const std::exception& error)
  {
    std::cerr << "wmm_lcm_tool: " << error.what() << "\n";
    return 2;
  }
}
