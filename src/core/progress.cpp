#include "wifi_map_merge/core/progress.h"

#include <algorithm>
#include <utility>

namespace wifi_map_merge
{
ProgressStage::ProgressStage(const ProgressSink* sink, std::string stage, std::size_t total)
    : sink_(sink && *sink ? sink : nullptr),
      stage_(std::move(stage)),
      total_(std::max<std::size_t>(total, 1)),
      step_((total_ + kReportsPerStage - 1) / kReportsPerStage)
{
  if (sink_) (*sink_)(stage_, 0, total_);
}

void ProgressStage::counted(std::size_t items)
{
  const std::size_t before = done_.fetch_add(items);
  const std::size_t after = before + items;
  // Only when a step boundary is crossed; the last item is left to finish().
  if (after / step_ == before / step_ || after >= total_) return;
  std::lock_guard<std::mutex> lock(report_);
  // Another thread may have counted past `after` and reported already: report the latest.
  const std::size_t done = std::min(done_.load(), total_ - 1);
  if (finished_ || done <= reported_) return;
  reported_ = done;
  (*sink_)(stage_, done, total_);
}

void ProgressStage::finish()
{
  if (!sink_) return;
  std::lock_guard<std::mutex> lock(report_);
  if (finished_) return;
  finished_ = true;
  reported_ = total_;
  (*sink_)(stage_, total_, total_);
}

}  // namespace wifi_map_merge
