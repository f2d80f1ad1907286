// The contract's CSV files (docs/formats.md: no quoting, a header row) read row
// by row with errors that name the file, the line and the reason. Shared by every reader of
// dataset files (the engine's, the appearance builder's).
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "wifi_map_merge/core/wifi_types.h"

namespace wifi_map_merge
{
/// Splits one CSV line on commas.
std::vector<std::string> splitCsv(const std::string& line);
/// The same into `fields`, reusing its strings' storage.
void splitCsvInto(const std::string& line, std::vector<std::string>& fields);
/// Six lower-case hex pairs joined by ':'.
bool isMacAddress(const std::string& text);
/// [a-z0-9_]+, or with `lower_case_only` false also [A-Z.-].
bool isPlainName(const std::string& text, bool lower_case_only);

class CsvReader
{
 public:
  /// Opens the file and checks that its header starts with `columns`; throws InputError.
  CsvReader(const std::string& path, const std::vector<std::string>& columns);

  /// Next non-blank row, with at least the header's columns; false at the end.
  bool next(std::vector<std::string>& fields);
  [[noreturn]] void fail(const std::string& reason) const;

  /// Field checks: each throws InputError naming the column and the value.
  double number(const std::string& text, const std::string& column) const;
  VertexId vertexId(const std::string& text, const std::string& column) const;
  double rssi(const std::string& text) const;
  void checkBssid(const std::string& text) const;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::ifstream in_;
  std::vector<std::string> columns_;
  std::size_t line_number_ = 0;
  std::string line_;  ///< the line being read, its storage kept from line to line
};

}  // namespace wifi_map_merge
