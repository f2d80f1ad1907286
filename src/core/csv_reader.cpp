#include "wifi_map_merge/core/csv_reader.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
/// Splits one CSV line on commas (the contract has no quoted fields).
std::vector<std::string> splitCsv(const std::string& line)
{
  std::vector<std::string> fields;
  splitCsvInto(line, fields);
  return fields;
}

void splitCsvInto(const std::string& line, std::vector<std::string>& fields)
{
  // Assigned in place: the fields keep their capacity from line to line, so a long file is
  // read without a string allocation per field (they were most of reading a WiFi log).
  std::size_t count = 0;
  auto put = [&](std::size_t begin, std::size_t length)
  {
    if (count == fields.size()) fields.emplace_back();
    fields[count++].assign(line, begin, length);
  };
  std::size_t begin = 0;
  for (std::size_t comma; (comma = line.find(',', begin)) != std::string::npos; begin = comma + 1)
    put(begin, comma - begin);
  put(begin, std::string::npos);
  fields.resize(count);
}

// Character checks by hand: libstdc++'s std::regex costs microseconds a match, which made
// reading a 70,000-line WiFi log take a quarter of a second.
namespace
{
bool isHexPair(const std::string& text, std::size_t at)
{
  auto hex = [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); };
  return hex(text[at]) && hex(text[at + 1]);
}

}  // namespace

bool isMacAddress(const std::string& text)
{
  if (text.size() != 17) return false;
  for (std::size_t i = 0; i < 17; i += 3)
    if (!isHexPair(text, i) || (i + 2 < 17 && text[i + 2] != ':')) return false;
  return true;
}

bool isPlainName(const std::string& text, bool lower_case_only)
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
std::string stripCr(std::string line)
{
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}
}  // namespace

CsvReader::CsvReader(const std::string& path, const std::vector<std::string>& columns)
    : path_(path), in_(path), columns_(columns)
{
  if (!in_) throw InputError(path_, 0, "cannot open file");
  std::string header;
  if (!std::getline(in_, header)) throw InputError(path_, 1, "empty file, expected a header");
  line_number_ = 1;
  const auto names = splitCsv(stripCr(header));
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (i >= names.size() || names[i] != columns_[i])
      throw InputError(path_, 1,
                       "missing column '" + columns_[i] + "' at position " + std::to_string(i + 1) +
                           " of the header");
}

bool CsvReader::next(std::vector<std::string>& fields)
{
  std::string& line = line_;
  while (std::getline(in_, line))
  {
    ++line_number_;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    splitCsvInto(line, fields);
    if (fields.size() < columns_.size())
      fail("expected " + std::to_string(columns_.size()) + " columns, found " +
           std::to_string(fields.size()));
    return true;
  }
  return false;
}

void CsvReader::fail(const std::string& reason) const
{
  throw InputError(path_, line_number_, reason);
}

double CsvReader::number(const std::string& text, const std::string& column) const
{
  // std::from_chars: no locale and no exception, several times faster than std::stod.
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (begin != end && *begin == '+') ++begin;
  const auto [stop, error] = std::from_chars(begin, end, value);
  if (text.empty() || error != std::errc() || stop != end || !std::isfinite(value))
    fail("column '" + column + "' is not a finite number: '" + text + "'");
  return value;
}

VertexId CsvReader::vertexId(const std::string& text, const std::string& column) const
{
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos || text.size() > 19)
    fail("column '" + column + "' is not a non-negative integer id: '" + text + "'");
  return std::stoull(text);
}

double CsvReader::rssi(const std::string& text) const
{
  const double value = number(text, "rssi");
  if (value < kMinRssi || value > kMaxRssi) fail("rssi " + text + " is outside [-120, 0] dBm");
  return value;
}

void CsvReader::checkBssid(const std::string& text) const
{
  // The contract's BSSID; dataset AP names (e.g. "AP001" for the fingerprint databases) are
  // accepted too since those carry no MAC addresses.
  if (!isMacAddress(text) && !isPlainName(text, false))
    fail("bssid '" + text + "' is not six lower-case hex pairs joined by ':'");
}

}  // namespace wifi_map_merge
