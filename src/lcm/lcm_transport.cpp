#include "wifi_map_merge/lcm/lcm_transport.h"

#include <stdexcept>

namespace wifi_map_merge::lcm_link
{
LcmTransport::LcmTransport(const std::string& url) : lcm_(url)
{
  if (!lcm_.good())
    throw std::runtime_error("LCM cannot start on '" + url +
                             "' (is a multicast route up? see docs/lcm.md)");
}

LcmTransport::~LcmTransport() = default;

void LcmTransport::publish(const std::string& channel, const Bytes& data)
{
  lcm_.publish(channel, data.data(), static_cast<unsigned int>(data.size()));
}

void LcmTransport::subscribe(const std::string& channel, Handler handler)
{
  subscriptions_.push_back(std::make_unique<Subscription>(Subscription{std::move(handler)}));
  lcm_.subscribe(channel, &Subscription::onMessage, subscriptions_.back().get());
}

void LcmTransport::Subscription::onMessage(const lcm::ReceiveBuffer* buffer,
                                           const std::string& channel)
{
  handler(channel, static_cast<const std::uint8_t*>(buffer->data), buffer->data_size);
}

int LcmTransport::handleTimeout(int timeout_ms)
{
  return lcm_.handleTimeout(timeout_ms);
}

LcmLoop::LcmLoop(LcmTransport& transport, std::function<void()> poll, int handle_timeout_ms)
    : thread_(
          [this, &transport, poll = std::move(poll), handle_timeout_ms]
          {
            while (running_)
            {
              if (transport.handleTimeout(handle_timeout_ms) < 0)
                running_ = false;  // the LCM socket failed; nothing more will arrive
              if (poll) poll();
            }
          })
{
}

LcmLoop::~LcmLoop()
{
  stop();
}

void LcmLoop::stop()
{
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

}  // namespace wifi_map_merge::lcm_link
