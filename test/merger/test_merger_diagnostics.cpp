// The merger's /diagnostics statuses and runtime knobs, without a node: the statuses from
// plain state, the idle-aware publication rate, the knobs' checks, and LiveMerger::setOptions.
#include <gtest/gtest.h>
#include <ros/time.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>

#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/merger/merger_diagnostics.h"
#include "wifi_map_merge/merger/merger_reconfigure.h"
#include "wifi_map_merge/ros_diagnostics.h"

using namespace wifi_map_merge;
using namespace wifi_map_merge::merger;
using diagnostic_msgs::DiagnosticStatus;
namespace fs = std::filesystem;

namespace
{
std::map<std::string, std::string> values(const DiagnosticStatus& status)
{
  std::map<std::string, std::string> out;
  for (const auto& kv : status.values) out[kv.key] = kv.value;
  return out;
}

/// A status as diagnostic_updater::Updater starts each task's.
diagnostic_updater::DiagnosticStatusWrapper unset()
{
  diagnostic_updater::DiagnosticStatusWrapper status;
  status.level = DiagnosticStatus::ERROR;
  status.message = "No message was set";
  return status;
}
}  // namespace

TEST(MergerDiagnosticsTest, VerticesWarnOnlyForRejectionsAndDropsSinceTheLastReport)
{
  MergerStatusInputs in;
  in.engine.vertices = 250;
  in.lcm.delivered = 240;
  in.lcm.rejected_auth = 2;
  in.lcm.rejected_limits = 1;
  in.lcm.resend_requests_sent = 4;
  in.streams.resize(1);
  in.streams[0].held = 3;
  const VertexCounters now = vertexCounters(in);
  EXPECT_EQ(now.rejected, 3u);
  EXPECT_EQ(now.held_now, 3u);

  const DiagnosticStatus fresh = vertexStatus(now, VertexCounters{});
  EXPECT_EQ(fresh.level, DiagnosticStatus::WARN);
  EXPECT_NE(fresh.message.find("3 LCM messages rejected"), std::string::npos) << fresh.message;
  const auto v = values(fresh);
  EXPECT_EQ(v.at("received"), "240");
  EXPECT_EQ(v.at("merged"), "250");
  EXPECT_EQ(v.at("rejected"), "3");
  EXPECT_EQ(v.at("resend requests"), "4");
  EXPECT_EQ(v.at("held now"), "3");

  // Nothing new since: the counts stay, the warning goes.
  const DiagnosticStatus later = vertexStatus(now, now);
  EXPECT_EQ(later.level, DiagnosticStatus::OK);
  EXPECT_EQ(values(later).at("rejected"), "3");

  VertexCounters dropped = now;
  ++dropped.held_dropped;
  EXPECT_EQ(vertexStatus(dropped, now).level, DiagnosticStatus::WARN);
}

TEST(MergerDiagnosticsTest, LatencyOfTheLastWindowWarnsAboveTheThreshold)
{
  const DiagnosticStatus none = latencyStatus({}, 1.0);
  EXPECT_EQ(none.level, DiagnosticStatus::OK);
  EXPECT_EQ(values(none).at("samples"), "0");

  const DiagnosticStatus fast = latencyStatus({0.030, 0.010, 0.020}, 1.0);
  EXPECT_EQ(fast.level, DiagnosticStatus::OK);
  EXPECT_EQ(values(fast).at("p50 ms"), "20.0");
  EXPECT_EQ(values(fast).at("max ms"), "30.0");
  EXPECT_EQ(values(fast).at("samples"), "3");

  const DiagnosticStatus slow = latencyStatus({0.2, 1.5}, 1.0);
  EXPECT_EQ(slow.level, DiagnosticStatus::WARN);
  EXPECT_NE(slow.message.find("diagnostics_latency_warning"), std::string::npos);
  EXPECT_EQ(latencyStatus({0.2, 1.5}, 0.0).level, DiagnosticStatus::OK);  // 0: never
}

TEST(MergerDiagnosticsTest, OverlapStatusWarnsWhenNoGridMapOrAnUncertainVerdict)
{
  OverlapSummary sure;
  sure.appearance_map = "cam";
  sure.vertices = 10;
  sure.vertices_in = {{"a", 8}, {"b", 0}};
  sure.vertices_outside = 2;
  sure.mean_confidence = 0.95;
  std::vector<std::string> overlapping;
  const DiagnosticStatus ok = overlapStatus("cam", 10, sure, {"a", "b"}, overlapping);
  EXPECT_EQ(ok.level, DiagnosticStatus::OK);
  EXPECT_EQ(ok.name, "merger: appearance map cam");
  EXPECT_EQ(ok.hardware_id, "cam");
  EXPECT_EQ(values(ok).at("decision"), "a");
  EXPECT_EQ(overlapping, std::vector<std::string>{"a"});

  OverlapSummary shaky = sure;
  shaky.mean_confidence = 0.6;
  overlapping.clear();
  EXPECT_EQ(overlapStatus("cam", 10, shaky, {"a", "b"}, overlapping).level, DiagnosticStatus::WARN);

  OverlapSummary apart = sure;
  apart.vertices_in = {{"a", 0}, {"b", 0}};
  apart.vertices_outside = 10;
  overlapping.clear();
  const DiagnosticStatus none = overlapStatus("cam", 10, apart, {"a", "b"}, overlapping);
  EXPECT_EQ(none.level, DiagnosticStatus::WARN);
  EXPECT_EQ(values(none).at("decision"), "none");

  EXPECT_EQ(undecidedStatus("cam", 3).level, DiagnosticStatus::STALE);
  EXPECT_EQ(diagnosticTaskName("merger: appearance map cam"), "appearance map cam");
  EXPECT_EQ(diagnosticTaskName("merger: grid map a"), "grid map a");
  EXPECT_EQ(diagnosticTaskName("latency"), "latency");
}

TEST(MergerDiagnosticsTest, APublicationWithoutInputIsIdleAndWithInputButNoEventAnError)
{
  ros::Time::init();
  std::uint64_t inputs = 0;
  PublicationRate rate(
      "merged publications", [&] { return inputs; }, 1);

  diagnostic_updater::DiagnosticStatusWrapper idle = unset();
  rate.run(idle);  // no event, no input: FrequencyStatus alone says ERROR
  EXPECT_EQ(idle.level, DiagnosticStatus::OK) << idle.message;
  EXPECT_NE(idle.message.find("idle"), std::string::npos);

  inputs = 3;
  diagnostic_updater::DiagnosticStatusWrapper stuck = unset();
  rate.run(stuck);
  EXPECT_EQ(stuck.level, DiagnosticStatus::ERROR);
  EXPECT_NE(stuck.message.find("3 inputs"), std::string::npos) << stuck.message;

  inputs = 5;
  rate.tick();
  diagnostic_updater::DiagnosticStatusWrapper working = unset();
  rate.run(working);
  EXPECT_EQ(working.level, DiagnosticStatus::OK) << working.message;
  EXPECT_EQ(values(working).at("Inputs in window"), "2");
  EXPECT_EQ(values(working).at("Events in window"), "1");
}

TEST(MergerDiagnosticsTest, TheRateWindowHoldsTwoEventsAtTheLeastRate)
{
  EXPECT_EQ(rateWindow(10.0, 1.0), 5);  // diagnostic_updater's default at least
  EXPECT_EQ(rateWindow(0.1, 1.0), 20);
  EXPECT_EQ(rateWindow(0.1, 0.5), 40);
  EXPECT_EQ(rateWindow(0.0, 1.0), 5);
}

TEST(MergerReconfigureTest, AKnobOutOfRangeIsRefusedByName)
{
  const LiveMergerOptions live;
  const RuntimeKnobs good = knobsOf(live, 0.25);
  const auto refusal = [&](RuntimeKnobs knobs) -> std::string
  {
    try
    {
      withKnobs(live, knobs);
    }
    catch (const std::invalid_argument& error)
    {
      return error.what();
    }
    return "";
  };
  EXPECT_EQ(refusal(good), "");
  RuntimeKnobs k = good;
  k.min_merge_interval = -1.0;
  EXPECT_EQ(refusal(k), "parameter ~min_merge_interval: must be a number >= 0, got -1");
  k = good;
  k.min_train_interval = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(refusal(k).find("parameter ~min_train_interval"), std::string::npos);
  k = good;
  k.smoothing_strength = -0.5;
  EXPECT_NE(refusal(k).find("parameter ~smoothing_strength"), std::string::npos);
  k = good;
  k.boundary_quantile = 1.0;
  EXPECT_EQ(refusal(k), "parameter ~boundary_quantile: must be a number in (0, 1), got 1");
  k = good;
  k.vertex_scale = 0.0;
  EXPECT_NE(refusal(k).find("parameter ~vertex_scale"), std::string::npos);
  k = good;
  k.vertex_scale = std::numeric_limits<double>::infinity();
  EXPECT_NE(refusal(k).find("parameter ~vertex_scale"), std::string::npos);
}

TEST(MergerReconfigureTest, AcceptedKnobsReachTheOptionsAndSayWhatChanged)
{
  const LiveMergerOptions live;
  RuntimeKnobs k = knobsOf(live, 0.25);
  const RuntimeKnobs before = k;
  k.min_merge_interval = 1.5;
  k.smoothing_strength = 0.0;
  const LiveMergerOptions next = withKnobs(live, k);
  EXPECT_EQ(next.min_merge_interval, 1.5);
  EXPECT_EQ(next.engine.overlap.smoothing_strength, 0.0);
  EXPECT_EQ(next.engine.overlap.boundary_quantile, live.engine.overlap.boundary_quantile);
  EXPECT_EQ(describeChanges(before, k), "min_merge_interval 0 -> 1.5, smoothing_strength 1 -> 0");
  EXPECT_EQ(describeChanges(k, k), "");
  EXPECT_FALSE(needsRetraining(before, k));
  k.boundary_quantile = 0.5;
  EXPECT_TRUE(needsRetraining(before, k));

  EXPECT_EQ(runtimeParametersStatus(k, "").level, DiagnosticStatus::OK);
  EXPECT_EQ(values(runtimeParametersStatus(k, "")).at("min_merge_interval"), "1.5");
  const DiagnosticStatus refused = runtimeParametersStatus(k, "parameter ~vertex_scale: ...");
  EXPECT_EQ(refused.level, DiagnosticStatus::WARN);
  EXPECT_NE(refused.message.find("~vertex_scale"), std::string::npos);
}

namespace
{
GridWifiMap officeGridMap()
{
  const fs::path dir =
      fs::temp_directory_path() / ("wmm_merger_diagnostics_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string command = std::string(WMM_TOOL_PATH) + " gen --world office --seed 1 --out " +
                              dir.string() + " > /dev/null";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("failed: " + command);
  const Dataset dataset = readDataset(dir.string());
  fs::remove_all(dir);
  return dataset.grid_maps.front();
}
}  // namespace

TEST(MergerReconfigureTest, NewOptionsRetrainWhenAskedAndMergeFromScratch)
{
  LiveMerger live(
      LiveMergerOptions(), [](std::shared_ptr<const MergeSnapshot>) {}, [](const std::string&) {});
  live.setGridMap(officeGridMap());
  ASSERT_TRUE(live.waitForFullMerge(60.0));
  ASSERT_EQ(live.stats().trainings, 1u);
  const std::uint64_t full_merges = live.stats().full_merges;

  LiveMergerOptions options = live.options();
  options.engine.overlap.smoothing_strength = 0.25;
  live.setOptions(options, false);
  ASSERT_TRUE(live.waitForFullMerge(60.0));
  EXPECT_EQ(live.options().engine.overlap.smoothing_strength, 0.25);
  EXPECT_EQ(live.stats().trainings, 1u);
  EXPECT_GT(live.stats().full_merges, full_merges);

  options.engine.overlap.boundary_quantile = 0.5;
  live.setOptions(options, true);
  ASSERT_TRUE(live.waitForFullMerge(60.0));
  EXPECT_EQ(live.stats().trainings, 2u);

  options.min_train_interval = -1.0;
  EXPECT_THROW(live.setOptions(options, false), std::invalid_argument);
  EXPECT_EQ(live.options().min_train_interval, LiveMergerOptions().min_train_interval);
}
