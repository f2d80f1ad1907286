// LiveMerger's prepare thread: a retrained grid model is evaluated against a snapshot of the
// merger here, not on the merge thread, which meanwhile merges the vertices that arrive with
// the old model and then swaps the new one in with its column evaluated (core/merger.h:
// PreparedGridModel). A retraining then no longer holds up every vertex behind it.
#include <optional>

#include "wifi_map_merge/merger/live_merger.h"

namespace wifi_map_merge::merger
{
bool LiveMerger::quiet() const
{
  return !merging_ && pending_.empty() && to_train_.empty() && training_ == 0 &&
         new_models_.empty() && to_prepare_.empty() && preparing_ == 0 && prepared_.empty();
}

void LiveMerger::prepareLoop()
{
  std::unique_lock<std::mutex> lock(mutex_);
  while (true)
  {
    prepare_wake_.wait(lock, [&] { return stopping_ || !to_prepare_.empty(); });
    if (stopping_) return;
    PrepareJob job = std::move(to_prepare_.front());
    to_prepare_.erase(to_prepare_.begin());
    ++preparing_;
    lock.unlock();
    std::optional<PreparedGridModel> model;
    try
    {
      model = Merger::prepareGridModel(job.model, *job.maps, job.engine);
    }
    catch (const std::exception& e)
    {
      on_error_(std::string("grid map '") + job.model->name() +
                "': evaluating its new model failed: " + e.what() + "; the next merge does it");
    }
    lock.lock();
    --preparing_;
    if (model)
      prepared_[job.model->name()] = Prepared{std::move(*model), job.generation};
    else
      full_requested_ = true;
    merge_wake_.notify_one();
    idle_.notify_all();
  }
}

}  // namespace wifi_map_merge::merger
