// The grid mapper's statuses (free functions, tested alone) and their publication.
#include "wifi_map_merge/grid_mapper/grid_mapper_diagnostics.h"

#include <cmath>
#include <sstream>

#include "wifi_map_merge/ros_diagnostics.h"
#include "wifi_map_merge/ros_parameter.h"

namespace wifi_map_merge::grid_mapper
{
namespace
{
using diagnostic_msgs::DiagnosticStatus;

diagnostic_msgs::KeyValue entry(const std::string& key, const std::string& value)
{
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  return kv;
}

void copyInto(const DiagnosticStatus& from, diagnostic_updater::DiagnosticStatusWrapper& to)
{
  to.summary(from.level, from.message);
  to.values.insert(to.values.end(), from.values.begin(), from.values.end());
}

double minRate(const ros::NodeHandle& pnh, const std::string& name, double fallback)
{
  const double rate = readParameter(pnh, name, fallback);
  if (!std::isfinite(rate) || rate < 0.0)
    throw std::invalid_argument("parameter ~" + name + ": must be a number >= 0 (Hz), got " +
                                std::to_string(rate));
  return rate;
}
}  // namespace

DiagnosticStatus gridMapperTfStatus(const GridMapperHealth& health, std::size_t dropped_before,
                                    double tf_timeout)
{
  DiagnosticStatus status;
  status.name = "tf";
  const std::size_t dropped = health.counters.laser_tf_dropped;
  const std::size_t recent = dropped - std::min(dropped, dropped_before);
  std::ostringstream text;
  if (recent > 0)
  {
    status.level = DiagnosticStatus::WARN;
    text << recent << " laser scans dropped since the last report: no odom -> base -> laser "
         << "transform within ~tf_timeout " << tf_timeout << " s (check ~odom_frame, "
         << "~base_frame and tf)";
  }
  else
  {
    status.level = DiagnosticStatus::OK;
    text << health.queued_scans << " laser scans waiting for their tf";
  }
  status.message = text.str();
  status.values = {entry("dropped for tf", std::to_string(dropped)),
                   entry("waiting for tf", std::to_string(health.queued_scans))};
  return status;
}

DiagnosticStatus gridMapperMapStatus(const GridMapperHealth& health)
{
  DiagnosticStatus status;
  status.name = "map";
  status.values = {entry("width", std::to_string(health.map_width)),
                   entry("height", std::to_string(health.map_height)),
                   entry("resolution", std::to_string(health.map_resolution)),
                   entry("WiFi scans", std::to_string(health.counters.wifi_accepted))};
  if (health.map_width == 0 || health.map_height == 0)
  {
    status.level = DiagnosticStatus::WARN;
    status.message = "no map yet: no laser scan processed";
    return status;
  }
  std::ostringstream text;
  text.precision(3);
  text << health.map_width << " x " << health.map_height << " cells at " << health.map_resolution
       << " m (" << health.map_width * health.map_resolution << " x "
       << health.map_height * health.map_resolution << " m)";
  status.level = DiagnosticStatus::OK;
  status.message = text.str();
  return status;
}

// -------------------------------------------------------------------------------------------
GridMapperDiagnostics::GridMapperDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh,
                                             double tf_timeout,
                                             std::function<GridMapperHealth()> health)
    : health_(std::move(health)), tf_timeout_(tf_timeout)
{
  const double laser_min = minRate(pnh, "diagnostics_min_scan_rate", 1.0);
  const double wifi_min = minRate(pnh, "diagnostics_min_wifi_rate", 0.1);
  const double period = readParameter(pnh, "diagnostic_period", 1.0);
  if (!(period > 0.0) || !std::isfinite(period))
    throw std::invalid_argument("parameter ~diagnostic_period: must be a number > 0 (s), got " +
                                std::to_string(period));
  // The node's own name: in a nodelet, ros::this_node is the manager.
  updater_ = std::make_unique<QuietUpdater>(nh, pnh, pnh.getNamespace());
  updater_->setHardwareID("none");
  laser_rate_ =
      std::make_unique<InputRate>("laser scans", laser_min, rateWindow(laser_min, period),
                                  [this](diagnostic_updater::DiagnosticStatusWrapper& status)
                                  {
                                    std::lock_guard<std::mutex> lock(mutex_);
                                    status.add("processed", latest_.counters.laser_processed);
                                    status.add("refused", latest_.counters.laser_rejected);
                                  });
  wifi_rate_ = std::make_unique<InputRate>(
      "WiFi scans", wifi_min, rateWindow(wifi_min, period),
      [this](diagnostic_updater::DiagnosticStatusWrapper& status)
      {
        std::lock_guard<std::mutex> lock(mutex_);
        status.add("accepted", latest_.counters.wifi_accepted);
        status.add("refused", latest_.counters.wifi_rejected);
        status.add("access points dropped", latest_.counters.access_points_dropped);
      });
  updater_->add(*laser_rate_);
  updater_->add(*wifi_rate_);
  updater_->add("tf",
                [this](diagnostic_updater::DiagnosticStatusWrapper& status)
                {
                  std::lock_guard<std::mutex> lock(mutex_);
                  copyInto(gridMapperTfStatus(latest_, dropped_before_, tf_timeout_), status);
                  dropped_before_ = latest_.counters.laser_tf_dropped;
                });
  updater_->add("map",
                [this](diagnostic_updater::DiagnosticStatusWrapper& status)
                {
                  std::lock_guard<std::mutex> lock(mutex_);
                  copyInto(gridMapperMapStatus(latest_), status);
                });
  timer_ = nh.createTimer(ros::Duration(period), &GridMapperDiagnostics::update, this);
}

GridMapperDiagnostics::~GridMapperDiagnostics()
{
  timer_.stop();
}

void GridMapperDiagnostics::onLaserScan()
{
  laser_rate_->tick();
}

void GridMapperDiagnostics::onWifiScan()
{
  wifi_rate_->tick();
}

void GridMapperDiagnostics::update(const ros::TimerEvent&)
{
  const GridMapperHealth health = health_();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = health;
  }
  updater_->force_update();
}

}  // namespace wifi_map_merge::grid_mapper
