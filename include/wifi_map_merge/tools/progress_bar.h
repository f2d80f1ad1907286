// The engine's progress (core/progress.h) on a terminal, for the `wmm` commands that run
// long: a bar redrawn in place when stderr is a terminal, plain lines when it is piped or
// redirected, nothing under --quiet.
#pragma once

#include <functional>
#include <mutex>
#include <ostream>
#include <string>
#include <type_traits>

#include "wifi_map_merge/core/progress.h"
#include "wifi_map_merge/tools/command.h"

namespace wifi_map_merge
{
namespace tools
{
class ProgressReporter
{
 public:
  enum class Mode
  {
    kBar,    ///< one line per stage, redrawn with '\r' at most every kBarInterval seconds
    kLines,  ///< a line when a stage starts and ends, and every kLineInterval seconds between
    kQuiet,  ///< nothing
  };
  static constexpr double kBarInterval = 0.1;
  static constexpr double kLineInterval = 5.0;
  static constexpr int kBarWidth = 30;
  /// Seconds on any steady clock (tests inject a fake one).
  using Now = std::function<double()>;

  /// Writes to `out`, which must outlive this.
  ProgressReporter(std::ostream& out, Mode mode, Now now = steadyNow);
  /// interrupt()s.
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// kQuiet if `quiet`; else kBar when stderr is a terminal, kLines when it is not.
  static Mode modeForStderr(bool quiet);
  static double steadyNow();

  /// Ends a bar left open with a newline, so that what follows on the stream (a warning, an
  /// error that cut the stage short) starts a line of its own; a stage that goes on is
  /// redrawn on the line after. Piped, lines are always whole: nothing to do.
  void interrupt();
  /// One report, as a core ProgressSink makes them (thread-safe).
  void report(const std::string& stage, std::size_t done, std::size_t total);
  /// A sink that reports here, for Merger::setProgress and the like; empty under kQuiet, so
  /// that the engine does not even count.
  ProgressSink sink();
  /// A sink pointer for GridModel::train and the like: null under kQuiet.
  const ProgressSink* sinkPointer() const { return sink_ ? &sink_ : nullptr; }

 private:
  void drawBar(const std::string& stage, std::size_t done, std::size_t total, double now);
  void writeLine(const std::string& stage, std::size_t done, std::size_t total, double now,
                 bool starts);

  std::ostream& out_;
  Mode mode_;
  Now now_;
  ProgressSink sink_;
  std::mutex mutex_;
  std::string stage_;          ///< the stage under way; empty: none
  double stage_start_ = 0;     ///< when it started
  double last_output_ = 0;     ///< when it was last drawn or printed
  std::size_t bar_width_ = 0;  ///< characters of the bar line drawn last (0: no open line)
};

/// `--quiet` on a command's line, and the reporter it asks for (on std::cerr).
class ProgressArguments
{
 public:
  /// Declares --quiet on `cli`.
  explicit ProgressArguments(CommandLine& cli);
  bool quiet() const { return quiet_; }
  /// After cli.parse(): kQuiet under --quiet, else as stderr is (a terminal or not).
  ProgressReporter::Mode mode() const { return ProgressReporter::modeForStderr(quiet_); }

 private:
  bool quiet_ = false;
};

/// Runs `work` as a stage of one item on `reporter` ("read DIR", "write FILE"): for the
/// tools' own steps between the engine's. A stage that throws is not reported as ended (the
/// reporter is interrupted, so that the error's message starts a line).
template <typename Work>
auto asStage(ProgressReporter& reporter, const std::string& stage, Work&& work)
{
  ProgressStage counted(reporter.sinkPointer(), stage, 1);
  try
  {
    if constexpr (std::is_void_v<decltype(work())>)
    {
      work();
      counted.finish();
    }
    else
    {
      auto result = work();
      counted.finish();
      return result;
    }
  }
  catch (...)
  {
    reporter.interrupt();
    throw;
  }
}

}  // namespace tools
}  // namespace wifi_map_merge
