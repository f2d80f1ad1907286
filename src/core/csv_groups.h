// Checks over groups of CSV rows (the rows of one scan or one vertex), shared by the dataset
// readers (dataset_io.cpp, grid_wifi_csv.cpp).
#pragma once

#include <algorithm>
#include <numeric>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "wifi_map_merge/core/csv_reader.h"
#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge::csv_detail
{
/// Finds a bssid heard twice in one scan or vertex once its group of rows is complete: sorting
/// the group once costs less than comparing each reading with all before it (with 90 access
/// points a scan, those comparisons were a fifth of reading a WiFi log).
class RepeatedBssidCheck
{
 public:
  /// A new group (its rows' readings are checked by the next check()).
  void open(std::string name)
  {
    name_ = std::move(name);
    lines_.clear();
  }
  void add(std::size_t line) { lines_.push_back(line); }
  /// Throws InputError at the first row whose bssid an earlier row of the group has. The
  /// group's readings are also trimmed to their size: grown a reading at a time, they kept up
  /// to twice the room they need (0.15 GB over a building's WiFi log).
  void check(std::vector<WifiReading>& readings, const std::string& path)
  {
    readings.shrink_to_fit();
    order_.resize(readings.size());
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    std::sort(order_.begin(), order_.end(),
              [&](std::size_t a, std::size_t b)
              { return std::tie(readings[a].bssid, a) < std::tie(readings[b].bssid, b); });
    std::size_t first = readings.size();
    for (std::size_t k = 1; k < order_.size(); ++k)
      if (readings[order_[k]].bssid == readings[order_[k - 1]].bssid)
        first = std::min(first, order_[k]);
    if (first < readings.size())
      throw InputError(path, lines_[first],
                       "bssid " + readings[first].bssid + " appears twice in " + name_);
  }

 private:
  std::string name_;
  std::vector<std::size_t> lines_, order_;
};

/// A column's last text and its value: the rows of a scan (or vertex) repeat its stamp and
/// position, so each is parsed once a scan rather than once a reading.
class RepeatedNumber
{
 public:
  explicit RepeatedNumber(std::string column) : column_(std::move(column)) {}
  double operator()(const CsvReader& csv, std::string_view text)
  {
    if (!known_ || text != text_)
    {
      value_ = csv.number(text, column_);  // throws before anything is remembered
      text_.assign(text);
      known_ = true;
    }
    return value_;
  }

 private:
  std::string column_, text_;
  double value_ = 0.0;
  bool known_ = false;
};

}  // namespace wifi_map_merge::csv_detail
