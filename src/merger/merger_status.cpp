#include "wifi_map_merge/merger/merger_status.h"

#include <algorithm>

namespace wifi_map_merge::merger
{
namespace
{
diagnostic_msgs::KeyValue entry(const std::string& key, const std::string& value)
{
  diagnostic_msgs::KeyValue out;
  out.key = key;
  out.value = value;
  return out;
}

diagnostic_msgs::KeyValue entry(const std::string& key, std::uint64_t value)
{
  return entry(key, std::to_string(value));
}
}  // namespace

diagnostic_msgs::DiagnosticStatus mergerStatus(const MergerStatusInputs& in)
{
  std::vector<double> latencies = in.latencies;
  std::sort(latencies.begin(), latencies.end());
  double mean = 0.0;
  for (double l : latencies) mean += l / static_cast<double>(latencies.size());
  const auto ms = [](double seconds) { return std::to_string(1e3 * seconds); };
  std::uint64_t held_now = 0;
  for (const lcm_link::StreamStatus& stream : in.streams) held_now += stream.held;
  const lcm_link::ReceiverCounters& lcm = in.lcm;
  const LiveMergerStats& engine = in.engine;

  diagnostic_msgs::DiagnosticStatus status;
  status.name = "merger: engine";
  status.hardware_id = in.robot_id;
  const std::uint64_t errors = engine.errors + in.ros_input_errors;
  status.level =
      errors ? diagnostic_msgs::DiagnosticStatus::WARN : diagnostic_msgs::DiagnosticStatus::OK;
  status.message =
      std::to_string(engine.vertices) + " vertices, " + std::to_string(errors) + " input errors";
  status.values = {
      entry("vertices", engine.vertices),
      entry("merges", engine.merges),
      entry("full merges", engine.full_merges),
      entry("trainings", engine.trainings),
      entry("trainings skipped", engine.trainings_skipped),
      entry("extensions", engine.extensions),
      entry("wifi map updates", in.wifi_map_updates),
      entry("wifi map updates held", in.wifi_map_updates_held),
      entry("wifi map updates dropped", in.wifi_map_updates_dropped),
      entry("scans appended", engine.scans_appended),
      entry("appended scans lost", engine.appends_lost),
      entry("errors", engine.errors),
      entry("ros input errors", in.ros_input_errors),
      entry("latency samples", latencies.size()),
      entry("latency mean ms", ms(mean)),
      entry("latency p50 ms", ms(latencies.empty() ? 0.0 : latencies[latencies.size() / 2])),
      entry("latency p95 ms", ms(latencies.empty() ? 0.0 : latencies[latencies.size() * 95 / 100])),
      entry("latency max ms", ms(latencies.empty() ? 0.0 : latencies.back())),
      entry("lcm streams", in.streams.size()),
      entry("lcm delivered", lcm.delivered),
      entry("lcm duplicates", lcm.duplicates),
      entry("lcm replayed", lcm.replayed),
      entry("lcm held now", held_now),
      entry("lcm held total", lcm.held),
      entry("lcm held dropped", lcm.held_dropped),
      entry("lcm rejected", lcm.rejected_auth + lcm.rejected_malformed + lcm.rejected_limits),
      entry("lcm rejected auth", lcm.rejected_auth),
      entry("lcm rejected malformed", lcm.rejected_malformed),
      entry("lcm rejected limits", lcm.rejected_limits),
      entry("lcm resend requests", lcm.resend_requests_sent),
      entry("lcm results published", lcm.results_published)};
  return status;
}

}  // namespace wifi_map_merge::merger
