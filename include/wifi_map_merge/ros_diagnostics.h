// Pieces of the nodes' /diagnostics (diagnostic_updater) shared by the merger and the front
// ends: the rate of an input or a publication, and the window a rate is measured over.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

namespace wifi_map_merge
{
/// How many reports a rate is measured over so that the window holds at least two events at
/// `min_rate` Hz, reporting every `period` s (at least 5, diagnostic_updater's default).
inline int rateWindow(double min_rate, double period)
{
  if (!(min_rate > 0.0) || !(period > 0.0)) return 5;
  return std::max(5, static_cast<int>(std::ceil(2.0 / (min_rate * period))));
}

/// A diagnostic_updater::Updater whose tasks added later (one per map, as maps appear) do not
/// each publish a placeholder OK "Node starting up" before their first real status.
class QuietUpdater : public diagnostic_updater::Updater
{
 public:
  using Updater::Updater;

 private:
  void addedTaskCallback(DiagnosticTaskInternal&) override {}
};

/// diagnostic_updater::FrequencyStatus says ERROR "No events recorded." for a window without
/// events. A publication that follows its input (the merger publishes when something arrived)
/// is idle, not broken, when no input came either: OK then; still ERROR when input came in the
/// window and nothing went out.
inline void explainNoEvents(diagnostic_updater::DiagnosticStatusWrapper& status,
                            std::uint64_t inputs_in_window)
{
  status.add("Inputs in window", inputs_in_window);
  if (status.level != diagnostic_msgs::DiagnosticStatus::ERROR) return;
  if (inputs_in_window == 0)
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "idle: no input in the window");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "No events recorded although " +
                                                                 std::to_string(inputs_in_window) +
                                                                 " inputs arrived in the window");
}

/// The rate of a publication that follows its input: FrequencyStatus over `window` reports,
/// made idle-aware by explainNoEvents. `inputs` is a running count of the inputs (read once
/// per report). tick() may be called from any thread.
class PublicationRate : public diagnostic_updater::DiagnosticTask
{
 public:
  PublicationRate(const std::string& name, std::function<std::uint64_t()> inputs, int window)
      : DiagnosticTask(name),
        min_rate_(0.0),
        max_rate_(std::numeric_limits<double>::infinity()),
        frequency_(diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.0, window),
                   name),
        inputs_(std::move(inputs)),
        history_(static_cast<std::size_t>(std::max(window, 1)), 0)
  {
  }

  void tick() { frequency_.tick(); }

  void run(diagnostic_updater::DiagnosticStatusWrapper& status) override
  {
    frequency_.run(status);
    std::lock_guard<std::mutex> lock(mutex_);
    const std::uint64_t now = inputs_();
    const std::uint64_t in_window = now - std::min(now, history_[next_]);
    history_[next_] = now;
    next_ = (next_ + 1) % history_.size();
    explainNoEvents(status, in_window);
  }

 private:
  double min_rate_;
  double max_rate_;
  diagnostic_updater::FrequencyStatus frequency_;
  std::function<std::uint64_t()> inputs_;
  std::mutex mutex_;
  std::vector<std::uint64_t> history_;  ///< the input count at each of the last reports
  std::size_t next_ = 0;
};

/// The rate of an input (laser or WiFi scans): FrequencyStatus, at least `min_rate` Hz over
/// `window` reports (ERROR when none came), then `more` adds the input's counters (and may
/// raise the level through mergeSummary). tick() may be called from any thread.
class InputRate : public diagnostic_updater::DiagnosticTask
{
 public:
  using More = std::function<void(diagnostic_updater::DiagnosticStatusWrapper&)>;
  InputRate(const std::string& name, double min_rate, int window, More more)
      : DiagnosticTask(name),
        min_rate_(min_rate),
        max_rate_(std::numeric_limits<double>::infinity()),
        frequency_(diagnostic_updater::FrequencyStatusParam(&min_rate_, &max_rate_, 0.1, window),
                   name),
        more_(std::move(more))
  {
  }

  void tick() { frequency_.tick(); }

  void run(diagnostic_updater::DiagnosticStatusWrapper& status) override
  {
    frequency_.run(status);
    if (more_) more_(status);
  }

 private:
  double min_rate_;
  double max_rate_;
  diagnostic_updater::FrequencyStatus frequency_;
  More more_;
};

}  // namespace wifi_map_merge
