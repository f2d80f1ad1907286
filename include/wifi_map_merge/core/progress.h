// Progress of the engine's long work (training, evaluation, placement) for whoever shows it:
// the core only counts and calls a sink; it never prints (the `wmm` tool's terminal
// rendering is tools/progress_bar.h). Without a sink nothing is counted or called, and the
// results never depend on whether a sink is set.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>

namespace wifi_map_merge
{
/// Told about one stage at a time: (stage, 0, total) when it starts, then `done` rising
/// (never falling) at a coarse granularity, and (stage, total, total) exactly once when it
/// ends. total >= 1 (a stage with nothing to count reports 0 of 1, then 1 of 1). Calls may
/// come from worker threads, but never two at once.
using ProgressSink =
    std::function<void(const std::string& stage, std::size_t done, std::size_t total)>;

/// One stage's counter: reports its start on construction, its end on finish(), and in
/// between about every hundredth of `total` items. advance() may be called from several
/// threads at once (parallelFor). With an empty sink each call is one test of a pointer.
class ProgressStage
{
 public:
  static constexpr std::size_t kReportsPerStage = 100;

  /// `sink` may be empty, or null; when set it must outlive this.
  ProgressStage(const ProgressSink* sink, std::string stage, std::size_t total);
  ProgressStage(const ProgressStage&) = delete;
  ProgressStage& operator=(const ProgressStage&) = delete;

  /// `items` more are done.
  void advance(std::size_t items = 1)
  {
    if (sink_) counted(items);
  }
  /// Reports the end (done = total) unless already reported; later calls do nothing.
  void finish();

 private:
  void counted(std::size_t items);

  const ProgressSink* sink_;  ///< null: no sink
  std::string stage_;
  std::size_t total_;
  std::size_t step_;
  std::atomic<std::size_t> done_{0};
  std::mutex report_;
  std::size_t reported_ = 0;  ///< under report_
  bool finished_ = false;     ///< under report_
};

}  // namespace wifi_map_merge
