// The merger's statuses (free functions, tested alone) and their publication on /diagnostics.
#include "wifi_map_merge/merger/merger_diagnostics.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "merger_helpers.h"
#include "wifi_map_merge/ros_diagnostics.h"
#include "wifi_map_merge/ros_parameter.h"

namespace wifi_map_merge::merger
{
namespace
{
using diagnostic_msgs::DiagnosticStatus;

std::string count(std::uint64_t value)
{
  return std::to_string(value);
}

std::string milliseconds(double seconds)
{
  std::ostringstream text;
  text.precision(1);
  text << std::fixed << 1e3 * seconds;
  return text.str();
}

void copyInto(const DiagnosticStatus& from, diagnostic_updater::DiagnosticStatusWrapper& to)
{
  to.summary(from.level, from.message);
  to.hardware_id = from.hardware_id;
  to.values = from.values;
}
}  // namespace

DiagnosticStatus undecidedStatus(const std::string& map, std::size_t count)
{
  DiagnosticStatus status;
  status.name = "merger: appearance map " + map;
  status.hardware_id = map;
  status.values.push_back(keyValue("vertices", std::to_string(count)));
  status.level = DiagnosticStatus::STALE;
  status.message = "undecided: no grid map trained yet";
  status.values.push_back(keyValue("decision", "undecided"));
  return status;
}

DiagnosticStatus overlapStatus(const std::string& map, std::size_t count,
                               const OverlapSummary& summary,
                               const std::vector<std::string>& grid_maps,
                               std::vector<std::string>& overlapping)
{
  DiagnosticStatus status;
  status.name = "merger: appearance map " + map;
  status.hardware_id = map;
  status.values.push_back(keyValue("vertices", std::to_string(count)));
  std::vector<std::string> apart;
  for (const auto& [grid, inside] : summary.vertices_in)
  {
    (inside > 0 ? overlapping : apart).push_back(grid);
    status.values.push_back(keyValue("in " + grid, std::to_string(inside)));
    const auto offset = summary.card_offset_db.find(grid);
    if (offset != summary.card_offset_db.end())
      status.values.push_back(keyValue("card offset dB " + grid, std::to_string(offset->second)));
    const auto added = summary.new_access_points.find(grid);
    if (added != summary.new_access_points.end())
      status.values.push_back(
          keyValue("new access points ignored " + grid, std::to_string(added->second)));
    const auto unheard = summary.unheard_rule.find(grid);
    if (unheard != summary.unheard_rule.end())
      status.values.push_back(keyValue("unheard rule " + grid, unheard->second ? "on" : "off"));
  }
  status.values.push_back(keyValue("outside", std::to_string(summary.vertices_outside)));
  status.values.push_back(keyValue("mean confidence", std::to_string(summary.mean_confidence)));
  status.values.push_back(keyValue("verdict", summary.verdict()));
  status.values.push_back(keyValue("decision", overlapping.empty() ? "none" : joined(overlapping)));
  std::ostringstream text;
  if (overlapping.empty())
  {
    status.level = DiagnosticStatus::WARN;
    text << "does not overlap any grid map (" << joined(grid_maps) << "): " << count
         << " vertices outside every map";
  }
  else
  {
    // A shaky decision is a warning: the map it draws is plausible and may be wrong.
    status.level = summary.uncertain() ? DiagnosticStatus::WARN : DiagnosticStatus::OK;
    text << "overlaps " << joined(overlapping) << " (" << (count - summary.vertices_outside)
         << " of " << count << " vertices inside)";
    if (!apart.empty()) text << "; does not overlap " << joined(apart);
  }
  text << ", mean confidence " << summary.mean_confidence << "; " << summary.verdict();
  status.message = text.str();
  return status;
}

VertexCounters vertexCounters(const MergerStatusInputs& in)
{
  VertexCounters c;
  c.received = in.lcm.delivered;
  c.merged = in.engine.vertices;
  c.rejected = in.lcm.rejected_auth + in.lcm.rejected_malformed + in.lcm.rejected_limits;
  c.duplicates = in.lcm.duplicates;
  c.resends = in.lcm.resend_requests_sent;
  for (const lcm_link::StreamStatus& stream : in.streams) c.held_now += stream.held;
  c.held_dropped = in.lcm.held_dropped;
  return c;
}

DiagnosticStatus vertexStatus(const VertexCounters& now, const VertexCounters& before)
{
  DiagnosticStatus status;
  status.name = "vertices";
  const std::uint64_t rejected = now.rejected - std::min(now.rejected, before.rejected);
  const std::uint64_t dropped = now.held_dropped - std::min(now.held_dropped, before.held_dropped);
  std::ostringstream text;
  text << now.merged << " merged, " << now.received << " received over LCM";
  if (rejected > 0 || dropped > 0)
  {
    status.level = DiagnosticStatus::WARN;
    text << "; since the last report " << rejected << " LCM messages rejected, " << dropped
         << " held vertices dropped (see the log)";
  }
  else
  {
    status.level = DiagnosticStatus::OK;
    if (now.held_now > 0) text << ", " << now.held_now << " held for a missing vertex";
  }
  status.message = text.str();
  status.values = {keyValue("received", count(now.received)),
                   keyValue("merged", count(now.merged)),
                   keyValue("rejected", count(now.rejected)),
                   keyValue("duplicates", count(now.duplicates)),
                   keyValue("resend requests", count(now.resends)),
                   keyValue("held now", count(now.held_now)),
                   keyValue("held dropped", count(now.held_dropped))};
  return status;
}

DiagnosticStatus latencyStatus(std::vector<double> recent, double warn_above)
{
  DiagnosticStatus status;
  status.name = "latency";
  status.level = DiagnosticStatus::OK;
  status.values.push_back(keyValue("samples", count(recent.size())));
  if (recent.empty())
  {
    status.message = "no vertex published since the last report";
    return status;
  }
  std::sort(recent.begin(), recent.end());
  double mean = 0.0;
  for (double l : recent) mean += l / static_cast<double>(recent.size());
  const double p50 = recent[recent.size() / 2];
  const double max = recent.back();
  status.values.push_back(keyValue("mean ms", milliseconds(mean)));
  status.values.push_back(keyValue("p50 ms", milliseconds(p50)));
  status.values.push_back(keyValue("max ms", milliseconds(max)));
  status.message =
      "receipt -> publication p50 " + milliseconds(p50) + " ms, max " + milliseconds(max) + " ms";
  if (warn_above > 0.0 && max > warn_above)
  {
    status.level = DiagnosticStatus::WARN;
    status.message += " (above ~diagnostics_latency_warning " + milliseconds(warn_above) + " ms)";
  }
  return status;
}

std::string diagnosticTaskName(const std::string& status_name)
{
  const std::string prefix = "merger: ";
  return status_name.compare(0, prefix.size(), prefix) == 0 ? status_name.substr(prefix.size())
                                                            : status_name;
}

// -------------------------------------------------------------------------------------------
MergerDiagnostics::MergerDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh,
                                     const std::string& robot_id, double period)
{
  latency_warning_ = readParameter(pnh, "diagnostics_latency_warning", latency_warning_);
  if (!std::isfinite(latency_warning_) || latency_warning_ < 0.0)
    throw std::invalid_argument(
        "parameter ~diagnostics_latency_warning: must be a number >= 0 "
        "(seconds; 0: never warn), got " +
        std::to_string(latency_warning_));
  // The node's own name: in a nodelet, ros::this_node is the manager.
  updater_ = std::make_unique<QuietUpdater>(nh, pnh, pnh.getNamespace());
  updater_->setHardwareID(robot_id);
  // A merge may wait min_merge_interval, a training longer: a window of 10 s at least.
  const int window = std::max(rateWindow(0.2, period), static_cast<int>(std::ceil(10.0 / period)));
  snapshot_rate_ = std::make_unique<PublicationRate>(
      "merged publications",
      [this]
      {
        std::lock_guard<std::mutex> lock(mutex_);
        return merged_inputs_;
      },
      window);
  map_rate_ = std::make_unique<PublicationRate>(
      "merged map",
      [this]
      {
        std::lock_guard<std::mutex> lock(mutex_);
        return map_inputs_;
      },
      window);
  for (const std::string name : {"engine", "vertices", "latency", "runtime parameters"})
    updater_->add(name,
                  [this, name](diagnostic_updater::DiagnosticStatusWrapper& status)
                  {
                    std::lock_guard<std::mutex> lock(mutex_);
                    const auto found = fixed_.find(name);
                    if (found == fixed_.end())
                      status.summary(DiagnosticStatus::STALE, "not measured yet");
                    else
                      copyInto(found->second, status);
                  });
  updater_->add(*snapshot_rate_);
  updater_->add(*map_rate_);
}

MergerDiagnostics::~MergerDiagnostics() = default;

void MergerDiagnostics::onSnapshot(const MergeSnapshot& snapshot)
{
  snapshot_rate_->tick();
  const SteadyTime now = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  for (const SteadyTime& receipt : snapshot.receipts)
    recent_latencies_.push_back(std::chrono::duration<double>(now - receipt).count());
}

void MergerDiagnostics::onMapInput()
{
  std::lock_guard<std::mutex> lock(mutex_);
  ++map_inputs_;
}

void MergerDiagnostics::onMapPublished()
{
  map_rate_->tick();
}

void MergerDiagnostics::setOverlap(const std::vector<DiagnosticStatus>& statuses)
{
  std::lock_guard<std::mutex> lock(mutex_);
  for (const DiagnosticStatus& status : statuses)
    overlap_[diagnosticTaskName(status.name)] = status;
}

void MergerDiagnostics::setRuntimeParameters(const DiagnosticStatus& status)
{
  std::lock_guard<std::mutex> lock(mutex_);
  fixed_["runtime parameters"] = status;
}

void MergerDiagnostics::report(const MergerStatusInputs& in, const DiagnosticStatus& engine,
                               const std::vector<DiagnosticStatus>& grids)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const VertexCounters counters = vertexCounters(in);
    fixed_["engine"] = engine;
    fixed_["vertices"] = vertexStatus(counters, before_);
    fixed_["latency"] = latencyStatus(std::move(recent_latencies_), latency_warning_);
    recent_latencies_.clear();
    before_ = counters;
    merged_inputs_ = in.engine.vertices;
    grids_.clear();
    for (const DiagnosticStatus& grid : grids) grids_[diagnosticTaskName(grid.name)] = grid;
  }
  syncMapTasks();
  updater_->force_update();
}

void MergerDiagnostics::syncMapTasks()
{
  std::set<std::string> wanted;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [name, status] : overlap_) wanted.insert(name);
    for (const auto& [name, status] : grids_) wanted.insert(name);
  }
  for (const std::string& name : map_tasks_)
    if (!wanted.count(name)) updater_->removeByName(name);
  for (const std::string& name : wanted)
  {
    if (map_tasks_.count(name)) continue;
    updater_->add(name,
                  [this, name](diagnostic_updater::DiagnosticStatusWrapper& status)
                  {
                    std::lock_guard<std::mutex> lock(mutex_);
                    const auto overlap = overlap_.find(name);
                    const auto grid = grids_.find(name);
                    if (overlap != overlap_.end())
                      copyInto(overlap->second, status);
                    else if (grid != grids_.end())
                      copyInto(grid->second, status);
                    else
                      status.summary(DiagnosticStatus::STALE, "gone");
                  });
  }
  map_tasks_ = wanted;
}

}  // namespace wifi_map_merge::merger
