#include "wifi_map_merge/lcm/options.h"

#include <chrono>
#include <iostream>
#include <random>

namespace wifi_map_merge::lcm_link
{
Channels Channels::withPrefix(const std::string& prefix)
{
  Channels channels;
  channels.vertex = prefix + channels.vertex;
  channels.heartbeat = prefix + channels.heartbeat;
  channels.resend = prefix + channels.resend;
  channels.result = prefix + channels.result;
  return channels;
}

const char* toString(LogLevel level)
{
  switch (level)
  {
    case LogLevel::kDebug:
      return "DEBUG";
    case LogLevel::kInfo:
      return "INFO";
    case LogLevel::kWarn:
      return "WARN";
    case LogLevel::kError:
      return "ERROR";
  }
  return "?";
}

Logger stderrLogger()
{
  return [](LogLevel level, const std::string& text)
  {
    if (level != LogLevel::kDebug)
      std::cerr << "[wmm_lcm] " << toString(level) << ": " << text << std::endl;
  };
}

Clock steadyClock()
{
  return []
  {
    const auto now = std::chrono::steady_clock::now().time_since_epoch();
    return std::chrono::duration<double>(now).count();
  };
}

std::int64_t newSessionId()
{
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  const auto micros = std::chrono::duration_cast<std::chrono::microseconds>(since_epoch).count();
  std::random_device random;
  return static_cast<std::int64_t>(micros) * 16 + static_cast<std::int64_t>(random() % 16);
}

}  // namespace wifi_map_merge::lcm_link
