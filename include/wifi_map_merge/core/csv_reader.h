// The contract's CSV files (docs/formats.md: no quoting, a header row) read row
// by row with errors that name the file, the line and the reason. Shared by every reader of
// dataset files (the engine's, the appearance builder's).
#pragma once

#include <cstdint>
#include <fstream>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
/// Splits one CSV line on commas.
std::vector<std::string> splitCsv(const std::string& line);
/// The same as views into `line`, reusing the vector's storage.
void splitCsvInto(std::string_view line, std::vector<std::string_view>& fields);
/// Six lower-case hex pairs joined by ':'.
bool isMacAddress(std::string_view text);
/// [a-z0-9_]+, or with `lower_case_only` false also [A-Z.-].
bool isPlainName(std::string_view text, bool lower_case_only);

/// A part of a CSV file: bytes [begin, end), which start a line; `lines_before` lines precede
/// it (the header included), so errors name the file's own line numbers.
struct CsvRange
{
  std::uint64_t begin = 0;
  std::uint64_t end = std::numeric_limits<std::uint64_t>::max();
  std::size_t lines_before = 0;
};

class CsvReader
{
 public:
  /// Opens the file and checks that its header starts with `columns`; throws InputError.
  CsvReader(const std::string& path, const std::vector<std::string>& columns);
  /// Only the rows of `range`; the header is checked when the range starts the file.
  CsvReader(const std::string& path, const std::vector<std::string>& columns,
            const CsvRange& range);

  /// Next non-blank row, with at least the header's columns; false at the end.
  bool next(std::vector<std::string>& fields);
  /// The same as views into the reader's buffer, valid until the next call: the large files'
  /// readers take their fields without a copy.
  bool next(std::vector<std::string_view>& fields);
  [[noreturn]] void fail(const std::string& reason) const;

  /// Field checks: each throws InputError naming the column and the value.
  double number(std::string_view text, const std::string& column) const;
  VertexId vertexId(std::string_view text, const std::string& column) const;
  double rssi(std::string_view text) const;
  void checkBssid(std::string_view text) const;

  const std::string& path() const { return path_; }
  std::size_t lineNumber() const { return line_number_; }

 private:
  /// The next line without its end, as a view into buffer_; false at the end of the file.
  bool readLine(std::string_view& line);
  /// Keeps the unfinished line at the front of buffer_ and reads more behind it.
  void refill();

  std::string path_;
  std::ifstream in_;
  std::vector<std::string> columns_;
  std::size_t line_number_ = 0;
  // Read in large blocks rather than by std::getline: a line copied out and split into
  // strings cost more than parsing it (a 100,000-scan WiFi log is 8.6 million lines).
  std::vector<char> buffer_;
  std::size_t begin_ = 0, end_ = 0;  ///< buffer_[begin_, end_): read, not yet returned
  bool at_end_ = false;
  std::uint64_t unread_ = 0;             ///< bytes of the range not yet read into buffer_
  std::vector<std::string_view> views_;  ///< next(strings)'s fields before they are copied
};

}  // namespace wifi_map_merge
