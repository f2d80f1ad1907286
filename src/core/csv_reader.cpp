#include "wifi_map_merge/core/csv_reader.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
/// Splits one CSV line on commas (the contract has no quoted fields).
std::vector<std::string> splitCsv(const std::string& line)
{
  std::vector<std::string_view> views;
  splitCsvInto(line, views);
  return {views.begin(), views.end()};
}

void splitCsvInto(std::string_view line, std::vector<std::string_view>& fields)
{
  fields.clear();
  std::size_t begin = 0;
  for (std::size_t comma; (comma = line.find(',', begin)) != std::string_view::npos;
       begin = comma + 1)
    fields.push_back(line.substr(begin, comma - begin));
  fields.push_back(line.substr(begin));
}

// Character checks by hand: libstdc++'s std::regex costs microseconds a match, which made
// reading a 70,000-line WiFi log take a quarter of a second.
namespace
{
bool isHexPair(std::string_view text, std::size_t at)
{
  auto hex = [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); };
  return hex(text[at]) && hex(text[at + 1]);
}

}  // namespace

bool isMacAddress(std::string_view text)
{
  if (text.size() != 17) return false;
  for (std::size_t i = 0; i < 17; i += 3)
    if (!isHexPair(text, i) || (i + 2 < 17 && text[i + 2] != ':')) return false;
  return true;
}

bool isPlainName(std::string_view text, bool lower_case_only)
{
  if (text.empty()) return false;
  for (const char c : text)
  {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
                    (!lower_case_only && ((c >= 'A' && c <= 'Z') || c == '.' || c == '-'));
    if (!ok) return false;
  }
  return true;
}

namespace
{
std::string_view stripCr(std::string_view line)
{
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

constexpr std::size_t kBlockBytes = 1 << 20;
}  // namespace

CsvReader::CsvReader(const std::string& path, const std::vector<std::string>& columns)
    : CsvReader(path, columns, CsvRange{})
{
}

CsvReader::CsvReader(const std::string& path, const std::vector<std::string>& columns,
                     const CsvRange& range)
    : path_(path),
      in_(path, std::ios::binary),
      columns_(columns),
      buffer_(kBlockBytes),
      unread_(range.end - range.begin)
{
  if (!in_) throw InputError(path_, 0, "cannot open file");
  if (range.begin > 0)
  {
    in_.seekg(static_cast<std::streamoff>(range.begin));
    line_number_ = range.lines_before;
    return;
  }
  std::string_view header;
  if (!readLine(header)) throw InputError(path_, 1, "empty file, expected a header");
  line_number_ = 1;
  const auto names = splitCsv(std::string(stripCr(header)));
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (i >= names.size() || names[i] != columns_[i])
      throw InputError(path_, 1,
                       "missing column '" + columns_[i] + "' at position " + std::to_string(i + 1) +
                           " of the header");
}

void CsvReader::refill()
{
  const std::size_t kept = end_ - begin_;
  if (begin_ > 0) std::memmove(buffer_.data(), buffer_.data() + begin_, kept);
  begin_ = 0;
  end_ = kept;
  if (end_ == buffer_.size()) buffer_.resize(2 * buffer_.size());  // a line longer than a block
  const std::uint64_t room = std::min<std::uint64_t>(buffer_.size() - end_, unread_);
  in_.read(buffer_.data() + end_, static_cast<std::streamsize>(room));
  const auto got = static_cast<std::size_t>(in_.gcount());
  end_ += got;
  unread_ -= got;
  at_end_ = !in_ || unread_ == 0;
}

bool CsvReader::readLine(std::string_view& line)
{
  for (;;)
  {
    const char* start = buffer_.data() + begin_;
    const auto* newline = static_cast<const char*>(std::memchr(start, '\n', end_ - begin_));
    if (newline || (at_end_ && begin_ < end_))
    {
      const std::size_t length =
          newline ? static_cast<std::size_t>(newline - start) : end_ - begin_;
      line = std::string_view(start, length);
      begin_ += newline ? length + 1 : length;
      return true;
    }
    if (at_end_) return false;
    refill();
  }
}

bool CsvReader::next(std::vector<std::string_view>& fields)
{
  std::string_view line;
  while (readLine(line))
  {
    ++line_number_;
    line = stripCr(line);
    if (line.find_first_not_of(" \t") == std::string_view::npos) continue;
    splitCsvInto(line, fields);
    if (fields.size() < columns_.size())
      fail("expected " + std::to_string(columns_.size()) + " columns, found " +
           std::to_string(fields.size()));
    return true;
  }
  return false;
}

bool CsvReader::next(std::vector<std::string>& fields)
{
  if (!next(views_)) return false;
  fields.assign(views_.begin(), views_.end());
  return true;
}

void CsvReader::fail(const std::string& reason) const
{
  throw InputError(path_, line_number_, reason);
}

double CsvReader::number(std::string_view text, const std::string& column) const
{
  // std::from_chars: no locale and no exception, several times faster than std::stod.
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [stop, error] = std::from_chars(begin, end, value);
  if (text.empty() || error != std::errc() || stop != end || !std::isfinite(value))
    fail("column '" + column + "' is not a finite number: '" + std::string(text) + "'");
  return value;
}

VertexId CsvReader::vertexId(std::string_view text, const std::string& column) const
{
  VertexId id = 0;
  const auto [stop, error] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos ||
      text.size() > 19 || error != std::errc() || stop != text.data() + text.size())
    fail("column '" + column + "' is not a non-negative integer id: '" + std::string(text) + "'");
  return id;
}

double CsvReader::rssi(std::string_view text) const
{
  const double value = number(text, "rssi");
  if (value < kMinRssi || value > kMaxRssi)
    fail("rssi " + std::string(text) + " is outside [-120, 0] dBm");
  return value;
}

void CsvReader::checkBssid(std::string_view text) const
{
  // The contract's BSSID; dataset AP names (e.g. "AP001" for the fingerprint databases) are
  // accepted too since those carry no MAC addresses.
  if (!isMacAddress(text) && !isPlainName(text, false))
    fail("bssid '" + std::string(text) + "' is not six lower-case hex pairs joined by ':'");
}

}  // namespace wifi_map_merge
