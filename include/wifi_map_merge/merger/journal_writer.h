// Group commit of the merger's journal on a thread of its own. The LCM thread only queues a
// received vertex and returns; the writer appends everything that queued up while it was busy
// with one write and one fdatasync, and only then hands that batch on (it counts as received:
// merged, placed, sent back in results). So a burst of 256 resent vertices costs a few syncs,
// not 256, and nothing is acknowledged that a SIGKILL could lose. ROS-free.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "wifi_map_merge/merger/journal.h"
#include "wifi_map_merge/merger/live_merger.h"

namespace wifi_map_merge::merger
{
/// One received vertex on its way to the journal, with what the merger needs once it is there.
struct QueuedVertex
{
  std::string appearance_map;
  JournalRecord record;
  SteadyTime receipt;
};

struct JournalWriterStats
{
  std::uint64_t batches = 0;  ///< appends, one sync each
  std::uint64_t vertices = 0;
  std::uint64_t errors = 0;  ///< batches that could not be written (kept in memory only)
};

class JournalWriter
{
 public:
  /// Runs on the writer thread once per batch, after its sync. `error` is empty, or why the
  /// batch is not on disk (it is handed on anyway: the vertices stay in memory only).
  using CommitCallback =
      std::function<void(const std::vector<QueuedVertex>& batch, const std::string& error)>;

  /// `journal` must outlive the writer. Starts the writer thread.
  JournalWriter(VertexJournal& journal, CommitCallback on_commit);
  /// Commits what is queued, then stops the thread.
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  /// Queues one vertex; never waits for the disk.
  void enqueue(QueuedVertex vertex);
  /// Returns once everything queued before the call is committed.
  void flush();
  /// Queues a clear: the writer commits what was queued before, empties the journal, then
  /// runs `after`, before any vertex queued later. The future is ready when done; get()
  /// rethrows what VertexJournal::clear throws.
  std::future<void> clear(const std::function<void()>& after);
  JournalWriterStats stats() const;

 private:
  struct Item
  {
    bool clear = false;  ///< a clear() marker, not a vertex
    QueuedVertex vertex;
    std::function<void()> after_clear;
    std::shared_ptr<std::promise<void>> cleared;  ///< set (or failed) once the marker is done
  };

  void run();
  /// Appends and hands on one run of vertices (writer thread, lock not held).
  void commit(std::vector<QueuedVertex>& batch);

  VertexJournal& journal_;
  CommitCallback on_commit_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::deque<Item> queue_;
  std::uint64_t queued_ = 0;  ///< items ever queued
  std::uint64_t handled_ = 0;
  bool stopping_ = false;
  JournalWriterStats stats_;
  std::thread thread_;
};

}  // namespace wifi_map_merge::merger
