#include "wifi_map_merge/tools/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iomanip>
#include <sstream>

namespace wifi_map_merge
{
namespace tools
{
namespace
{
std::string seconds(double elapsed)
{
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << elapsed << " s";
  return text.str();
}

int percent(std::size_t done, std::size_t total)
{
  return total ? static_cast<int>(100.0 * static_cast<double>(done) / static_cast<double>(total))
               : 0;
}
}  // namespace

ProgressReporter::ProgressReporter(std::ostream& out, Mode mode, Now now)
    : out_(out), mode_(mode), now_(std::move(now))
{
  if (mode_ != Mode::kQuiet)
    sink_ = [this](const std::string& stage, std::size_t done, std::size_t total)
    { report(stage, done, total); };
}

ProgressReporter::~ProgressReporter()
{
  interrupt();
}

void ProgressReporter::interrupt()
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (bar_width_ > 0) out_ << "\n" << std::flush;
  bar_width_ = 0;
}

ProgressReporter::Mode ProgressReporter::modeForStderr(bool quiet)
{
  if (quiet) return Mode::kQuiet;
  return isatty(fileno(stderr)) ? Mode::kBar : Mode::kLines;
}

double ProgressReporter::steadyNow()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ProgressSink ProgressReporter::sink()
{
  return sink_;
}

void ProgressReporter::report(const std::string& stage, std::size_t done, std::size_t total)
{
  if (mode_ == Mode::kQuiet) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = now_();
  const bool starts = stage_.empty() || stage != stage_ || done == 0;
  if (starts)
  {
    if (bar_width_ > 0) out_ << "\n";  // the previous stage never said it ended
    bar_width_ = 0;
    stage_ = stage;
    stage_start_ = now;
  }
  const bool ends = done >= total;
  const double interval = mode_ == Mode::kBar ? kBarInterval : kLineInterval;
  if (starts || ends || now - last_output_ >= interval)
  {
    if (mode_ == Mode::kBar)
      drawBar(stage, done, total, now);
    else
      writeLine(stage, done, total, now, starts);
    last_output_ = now;
  }
  if (ends)
  {
    if (bar_width_ > 0) out_ << "\n";
    bar_width_ = 0;
    stage_.clear();
  }
  out_ << std::flush;
}

void ProgressReporter::drawBar(const std::string& stage, std::size_t done, std::size_t total,
                               double now)
{
  const int filled = percent(done, total) * kBarWidth / 100;
  std::ostringstream line;
  line << stage << " [" << std::string(static_cast<std::size_t>(filled), '#')
       << std::string(static_cast<std::size_t>(kBarWidth - filled), '.') << "] " << std::setw(3)
       << percent(done, total) << "%";
  if (total > 1) line << " " << done << "/" << total;
  line << " " << seconds(now - stage_start_);
  const std::string text = line.str();
  // Spaces over what a longer line drawn before would leave on the screen.
  out_ << "\r" << text << std::string(bar_width_ > text.size() ? bar_width_ - text.size() : 0, ' ');
  bar_width_ = std::max<std::size_t>(text.size(), 1);
}

void ProgressReporter::writeLine(const std::string& stage, std::size_t done, std::size_t total,
                                 double now, bool starts)
{
  if (done >= total)
    out_ << stage << ": done in " << seconds(now - stage_start_) << "\n";
  else if (starts)
    out_ << stage << ": started" << (total > 1 ? " (" + std::to_string(total) + ")" : "") << "\n";
  else
    out_ << stage << ": " << percent(done, total) << "% (" << done << "/" << total << ")\n";
}

ProgressArguments::ProgressArguments(CommandLine& cli)
{
  cli.flag("--quiet", quiet_,
           "no progress on stderr (by default a bar on a terminal, else "
           "a line per stage start and end and every few seconds)");
}

}  // namespace tools
}  // namespace wifi_map_merge
