#include "wifi_map_merge/merger/journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

namespace wifi_map_merge::merger
{
namespace
{
constexpr const char* kTag = "v1";

std::string exact(double value)
{
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

std::string systemError(const std::string& what, const std::string& path)
{
  return what + " " + path + ": " + std::strerror(errno);
}

template <class T>
T field(std::istringstream& in, const char* name)
{
  T value{};
  if (!(in >> value))
    throw std::invalid_argument(std::string("missing or bad field '") + name + "'");
  return value;
}
}  // namespace

JournalError::JournalError(const std::string& file, std::size_t line, const std::string& reason)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + reason)
{
}

std::string formatRecord(const JournalRecord& r)
{
  std::ostringstream out;
  out << kTag << ' ' << r.robot_id << ' ' << r.session_id << ' ' << r.vertex.id << ' '
      << exact(r.vertex.stamp) << ' ' << r.vertex.readings.size();
  for (const WifiReading& reading : r.vertex.readings)
    out << ' ' << reading.bssid << ' ' << exact(reading.rssi);
  out << ' ' << r.edges.size();
  for (const AppearanceEdge& edge : r.edges) out << ' ' << edge.target << ' ' << exact(edge.weight);
  out << " end";
  return out.str();
}

JournalRecord parseRecord(const std::string& line)
{
  std::istringstream in(line);
  if (field<std::string>(in, "tag") != kTag) throw std::invalid_argument("not a v1 journal record");
  JournalRecord r;
  r.robot_id = field<std::string>(in, "robot");
  r.session_id = field<std::int64_t>(in, "session");
  r.vertex.id = field<VertexId>(in, "id");
  r.vertex.stamp = field<double>(in, "stamp");
  const auto readings = field<std::size_t>(in, "readings");
  for (std::size_t i = 0; i < readings; ++i)
  {
    WifiReading reading;
    reading.bssid = field<std::string>(in, "bssid");
    reading.rssi = field<double>(in, "rssi");
    if (!std::isfinite(reading.rssi)) throw std::invalid_argument("rssi is not finite");
    // The range every reader of readings applies (CsvReader::rssi, the LCM decoder).
    if (reading.rssi < kMinRssi || reading.rssi > kMaxRssi)
      throw std::invalid_argument("rssi " + exact(reading.rssi) + " of " + reading.bssid +
                                  " is outside [-120, 0] dBm");
    r.vertex.readings.push_back(reading);
  }
  const auto edges = field<std::size_t>(in, "edges");
  for (std::size_t i = 0; i < edges; ++i)
  {
    AppearanceEdge edge;
    edge.source = r.vertex.id;
    edge.target = field<VertexId>(in, "edge target");
    edge.weight = field<double>(in, "edge weight");
    r.edges.push_back(edge);
  }
  std::string end;
  if (!(in >> end) || end != "end" || (in >> end))
    throw std::invalid_argument("record does not end with 'end'");
  return r;
}

VertexJournal::VertexJournal(const std::string& path, bool sync, SyncFunction sync_function)
    : path_(path), sync_(sync), sync_function_(std::move(sync_function))
{
  if (!sync_function_) sync_function_ = [](int fd) { return ::fdatasync(fd); };
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!parent.empty()) std::filesystem::create_directories(parent, error);
  if (error)
    throw std::runtime_error("cannot create the journal directory " + parent.string() + ": " +
                             error.message());
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(systemError("cannot open the journal", path));
}

VertexJournal::~VertexJournal()
{
  if (fd_ >= 0) ::close(fd_);
}

std::vector<JournalRecord> VertexJournal::load()
{
  std::ifstream in(path_, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<JournalRecord> records;
  std::size_t start = 0;
  std::size_t line_number = 0;
  while (start < text.size())
  {
    const std::size_t end = text.find('\n', start);
    ++line_number;
    if (end == std::string::npos)
    {
      // A torn tail: its append never returned, so the vertex was never acknowledged.
      if (::ftruncate(fd_, static_cast<off_t>(start)) != 0)
        throw std::runtime_error(systemError("cannot cut the torn tail of the journal", path_));
      break;
    }
    try
    {
      records.push_back(parseRecord(text.substr(start, end - start)));
    }
    catch (const std::invalid_argument& error)
    {
      throw JournalError(path_, line_number, error.what());
    }
    start = end + 1;
  }
  return records;
}

void VertexJournal::append(const std::vector<JournalRecord>& records)
{
  if (records.empty()) return;
  std::string text;
  for (const JournalRecord& record : records) text += formatRecord(record) + "\n";
  std::size_t written = 0;
  while (written < text.size())
  {
    const ssize_t n = ::write(fd_, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(systemError("cannot write the journal", path_));
    written += static_cast<std::size_t>(n);
  }
  if (sync_ && sync_function_(fd_) != 0)
    throw std::runtime_error(systemError("cannot sync the journal", path_));
}

void VertexJournal::clear()
{
  if (::ftruncate(fd_, 0) != 0)
    throw std::runtime_error(systemError("cannot empty the journal", path_));
  if (sync_ && sync_function_(fd_) != 0)
    throw std::runtime_error(systemError("cannot sync the journal", path_));
}

}  // namespace wifi_map_merge::merger
