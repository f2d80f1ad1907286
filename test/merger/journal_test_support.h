// Shared by the journal writer and camera stream tests: records, received vertices, a sync
// function that counts its calls, a fixture with a temporary journal.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "wifi_map_merge/lcm/vertex_receiver.h"
#include "wifi_map_merge/merger/journal.h"
#include "wifi_map_merge/merger/live_merger.h"

namespace wifi_map_merge::merger::test
{
namespace fs = std::filesystem;

inline JournalRecord record(VertexId id, const std::string& robot = "cam", double stamp = 0.0)
{
  JournalRecord r;
  r.robot_id = robot;
  r.session_id = 42;
  r.vertex.id = id;
  r.vertex.stamp = stamp > 0.0 ? stamp : 100.0 + static_cast<double>(id);
  r.vertex.readings = {{"a4:2b:8c:01:02:03", -60.0}};
  return r;
}

inline lcm_link::ReceivedVertex received(VertexId id, std::vector<AppearanceEdge> edges = {})
{
  lcm_link::ReceivedVertex v;
  v.stream = lcm_link::StreamKey{"cam", 42};
  v.vertex = record(id).vertex;
  v.edges = std::move(edges);
  return v;
}

/// A sync function that counts its calls and their threads, and can hold the first call
/// until released (so that vertices queue up behind it).
class CountingSync
{
 public:
  explicit CountingSync(bool hold_first = false) : held_(hold_first) {}
  VertexJournal::SyncFunction function()
  {
    return [this](int fd)
    {
      std::unique_lock<std::mutex> lock(mutex_);
      threads_.push_back(std::this_thread::get_id());
      changed_.notify_all();
      changed_.wait(lock, [&] { return !held_; });
      return ::fdatasync(fd);
    };
  }
  void waitForCalls(std::size_t n)
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return threads_.size() >= n; });
  }
  void release()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    held_ = false;
    changed_.notify_all();
  }
  std::vector<std::thread::id> threads()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return threads_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  bool held_;
  std::vector<std::thread::id> threads_;
};

class JournalTestBase : public ::testing::Test
{
 protected:
  void SetUp() override
  {
    dir_ = fs::temp_directory_path() / ("wmm_journal_writer_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    path_ = (dir_ / "merger.journal").string();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t lines() const { return VertexJournal(path_).load().size(); }
  fs::path dir_;
  std::string path_;
};

inline LiveMergerOptions quietEngine()
{
  LiveMergerOptions options;
  options.idle_full_merge_delay = 0.0;
  return options;
}

}  // namespace wifi_map_merge::merger::test
