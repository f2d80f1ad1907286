// The packet layer under VertexSender and VertexReceiver: publish bytes on a channel and get
// the bytes published on a channel. LcmTransport puts it over lcm::LCM; tests put a simulated
// lossy network under it instead.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace wifi_map_merge::lcm_link
{
using Bytes = std::vector<std::uint8_t>;

class Transport
{
 public:
  using Handler =
      std::function<void(const std::string& channel, const std::uint8_t* data, std::size_t size)>;

  virtual ~Transport() = default;
  virtual void publish(const std::string& channel, const Bytes& data) = 0;
  /// Handlers run on the thread that pumps the transport (LcmTransport::handleTimeout).
  virtual void subscribe(const std::string& channel, Handler handler) = 0;
};

}  // namespace wifi_map_merge::lcm_link
