#include "wifi_map_merge/merger/journal_writer.h"

#include <exception>
#include <utility>

namespace wifi_map_merge::merger
{
JournalWriter::JournalWriter(VertexJournal& journal, CommitCallback on_commit)
    : journal_(journal), on_commit_(std::move(on_commit))
{
  thread_ = std::thread([this] { run(); });
}

JournalWriter::~JournalWriter()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void JournalWriter::enqueue(QueuedVertex vertex)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Item item;
    item.vertex = std::move(vertex);
    queue_.push_back(std::move(item));
    ++queued_;
  }
  wake_.notify_one();
}

void JournalWriter::flush()
{
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t target = queued_;
  done_.wait(lock, [&] { return handled_ >= target; });
}

std::future<void> JournalWriter::clear(const std::function<void()>& after)
{
  auto cleared = std::make_shared<std::promise<void>>();
  std::future<void> done = cleared->get_future();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Item item;
    item.clear = true;
    item.after_clear = after;
    item.cleared = cleared;
    queue_.push_back(std::move(item));
    ++queued_;
  }
  wake_.notify_one();
  return done;
}

JournalWriterStats JournalWriter::stats() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

void JournalWriter::run()
{
  std::unique_lock<std::mutex> lock(mutex_);
  while (true)
  {
    wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, and everything committed
    // Everything that queued up while the last sync ran is one batch.
    std::deque<Item> items;
    items.swap(queue_);
    lock.unlock();
    std::vector<QueuedVertex> batch;
    for (Item& item : items)
    {
      if (!item.clear)
      {
        batch.push_back(std::move(item.vertex));
        continue;
      }
      commit(batch);  // what came before the marker goes into the old journal
      try
      {
        journal_.clear();
        if (item.after_clear) item.after_clear();
        item.cleared->set_value();
      }
      catch (...)
      {
        item.cleared->set_exception(std::current_exception());
      }
    }
    commit(batch);
    lock.lock();
    handled_ += items.size();
    done_.notify_all();
  }
}

void JournalWriter::commit(std::vector<QueuedVertex>& batch)
{
  if (batch.empty()) return;
  std::vector<JournalRecord> records;
  records.reserve(batch.size());
  for (const QueuedVertex& v : batch) records.push_back(v.record);
  std::string error;
  try
  {
    journal_.append(records);
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.batches;
    stats_.vertices += batch.size();
    if (!error.empty()) ++stats_.errors;
  }
  on_commit_(batch, error);
  batch.clear();
}

}  // namespace wifi_map_merge::merger
