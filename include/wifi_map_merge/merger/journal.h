// The merger's write-ahead journal of received appearance vertices: a vertex counts as
// received only once its line is on disk (fdatasync), so a merger killed at any instant and
// started again replays exactly what it had acknowledged. ROS-free.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge::merger
{
/// One received vertex with the stream it came in (robot, session) and its edges.
struct JournalRecord
{
  std::string robot_id;
  std::int64_t session_id = 0;
  AppearanceVertex vertex;
  std::vector<AppearanceEdge> edges;
};

/// A journal line that cannot be read: names the file, the line and the reason.
class JournalError : public std::runtime_error
{
 public:
  JournalError(const std::string& file, std::size_t line, const std::string& reason);
};

class VertexJournal
{
 public:
  /// Makes an appended batch durable: fdatasync(fd) by default; tests count the calls.
  /// Returns 0 or -1 with errno set, as fdatasync does.
  using SyncFunction = std::function<int(int fd)>;

  /// Opens (creates, with its directories) `path` for appending. `sync` = one `sync_function`
  /// call (fdatasync) after every append; turn it off only where losing the tail on power
  /// loss is acceptable. Throws std::runtime_error naming the path.
  explicit VertexJournal(const std::string& path, bool sync = true,
                         SyncFunction sync_function = {});
  ~VertexJournal();
  VertexJournal(const VertexJournal&) = delete;
  VertexJournal& operator=(const VertexJournal&) = delete;

  /// Every complete record already in the file, in order. A last line without its newline
  /// (the process died while writing it) was never acknowledged: it is cut off the file.
  /// Any other unreadable line throws JournalError (nothing is silently dropped).
  std::vector<JournalRecord> load();
  /// Appends the records with one write and one sync (a group commit); when it returns, they
  /// survive a SIGKILL. Throws std::runtime_error naming the path when the write fails.
  void append(const std::vector<JournalRecord>& records);
  /// Empties the file (synced): the next start replays nothing. Throws like append.
  void clear();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool sync_;
  SyncFunction sync_function_;
  int fd_ = -1;
};

/// One record as its journal line (no newline), and back; parse throws std::invalid_argument.
std::string formatRecord(const JournalRecord& record);
JournalRecord parseRecord(const std::string& line);

}  // namespace wifi_map_merge::merger
