// Transport over a real lcm::LCM, and a thread that pumps it and polls the sender or
// receiver on top of it.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "wifi_map_merge/lcm/transport.h"

namespace wifi_map_merge::lcm_link
{
class LcmTransport : public Transport
{
 public:
  /// e.g. "udpm://239.255.76.67:7667?ttl=0"; empty: LCM's default (LCM_DEFAULT_URL).
  /// Throws std::runtime_error naming the URL when LCM cannot start.
  explicit LcmTransport(const std::string& url);
  ~LcmTransport() override;

  void publish(const std::string& channel, const Bytes& data) override;
  void subscribe(const std::string& channel, Handler handler) override;
  /// Handles the messages that arrive within timeout_ms; >0 handled, 0 timeout, <0 error.
  int handleTimeout(int timeout_ms);

 private:
  struct Subscription
  {
    Handler handler;
    void onMessage(const lcm::ReceiveBuffer* buffer, const std::string& channel);
  };
  lcm::LCM lcm_;
  std::vector<std::unique_ptr<Subscription>> subscriptions_;
};

/// Runs transport.handleTimeout() and poll() on its own thread until stop() or destruction.
class LcmLoop
{
 public:
  LcmLoop(LcmTransport& transport, std::function<void()> poll, int handle_timeout_ms = 50);
  ~LcmLoop();
  LcmLoop(const LcmLoop&) = delete;
  LcmLoop& operator=(const LcmLoop&) = delete;
  void stop();

 private:
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace wifi_map_merge::lcm_link
