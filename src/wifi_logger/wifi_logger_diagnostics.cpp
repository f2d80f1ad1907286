// wifi_logger's statuses (free functions, tested alone) and their publication.
#include "wifi_map_merge/wifi_logger/wifi_logger_diagnostics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "wifi_map_merge/ros_diagnostics.h"
#include "wifi_map_merge/ros_parameter.h"

namespace wifi_map_merge::wifi_logger
{
namespace
{
using diagnostic_msgs::DiagnosticStatus;

diagnostic_msgs::KeyValue entry(const std::string& key, std::size_t value)
{
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = std::to_string(value);
  return kv;
}

double positive(const ros::NodeHandle& pnh, const std::string& name, double fallback, bool zero_ok)
{
  const double value = readParameter(pnh, name, fallback);
  if (!std::isfinite(value) || value < 0.0 || (!zero_ok && value == 0.0))
    throw std::invalid_argument("parameter ~" + name + ": must be a number " +
                                (zero_ok ? ">= 0" : "> 0") + ", got " + std::to_string(value));
  return value;
}
}  // namespace

DiagnosticStatus wifiLoggerTfStatus(const WifiLoggerHealth& health, std::size_t failed_before)
{
  DiagnosticStatus status;
  status.name = "tf";
  std::ostringstream text;
  text << health.placed << " scans placed, " << health.pending << " waiting for tf, "
       << health.failed << " failed, " << health.jumps << " map -> odom jumps";
  const std::size_t recent = health.failed - std::min(health.failed, failed_before);
  if (recent > 0)
  {
    status.level = DiagnosticStatus::WARN;
    text << "; " << recent << " more failed since the last report: their transforms are gone "
         << "from tf (raise ~tf_cache_time, check the frames)";
  }
  else
  {
    status.level = DiagnosticStatus::OK;
  }
  status.message = text.str();
  status.values = {entry("placed", health.placed), entry("waiting for tf", health.pending),
                   entry("tf lookups failed", health.failed), entry("jumps", health.jumps)};
  return status;
}

// -------------------------------------------------------------------------------------------
WifiLoggerDiagnostics::WifiLoggerDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh,
                                             std::function<WifiLoggerHealth()> health)
    : health_(std::move(health))
{
  const double wifi_min = positive(pnh, "diagnostics_min_wifi_rate", 0.1, true);
  const double period = positive(pnh, "diagnostic_period", 1.0, false);
  // The node's own name: in a nodelet, ros::this_node is the manager.
  updater_ = std::make_unique<QuietUpdater>(nh, pnh, pnh.getNamespace());
  updater_->setHardwareID("none");
  wifi_rate_ =
      std::make_unique<InputRate>("WiFi scans", wifi_min, rateWindow(wifi_min, period),
                                  [this](diagnostic_updater::DiagnosticStatusWrapper& status)
                                  {
                                    std::lock_guard<std::mutex> lock(mutex_);
                                    status.add("logged", latest_.logged);
                                    status.add("refused", latest_.refused);
                                  });
  updater_->add(*wifi_rate_);
  updater_->add("tf",
                [this](diagnostic_updater::DiagnosticStatusWrapper& status)
                {
                  std::lock_guard<std::mutex> lock(mutex_);
                  const DiagnosticStatus tf = wifiLoggerTfStatus(latest_, failed_before_);
                  status.summary(tf.level, tf.message);
                  status.values.insert(status.values.end(), tf.values.begin(), tf.values.end());
                  failed_before_ = latest_.failed;
                });
  timer_ = nh.createTimer(ros::Duration(period), &WifiLoggerDiagnostics::update, this);
}

WifiLoggerDiagnostics::~WifiLoggerDiagnostics()
{
  timer_.stop();
}

void WifiLoggerDiagnostics::onWifiScan()
{
  wifi_rate_->tick();
}

void WifiLoggerDiagnostics::update(const ros::TimerEvent&)
{
  const WifiLoggerHealth health = health_();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = health;
  }
  updater_->force_update();
}

}  // namespace wifi_map_merge::wifi_logger
