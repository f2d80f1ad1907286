// A grid robot's wifi.csv (docs/formats.md) read into a PackedWifiMap, on two cores when it is
// large: the file is cut where one scan ends and the next begins, each part is parsed alone and
// the parts are joined.
// Errors are the same as when it is read from front to back: the first part's first, with the
// file's own line numbers.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <unordered_map>

#include "csv_groups.h"
#include "wifi_map_merge/core/csv_reader.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/packed_wifi_map.h"
#include "wifi_map_merge/core/parallel.h"

namespace wifi_map_merge
{
namespace
{
using csv_detail::RepeatedNumber;

const std::vector<std::string> kWifiColumns = {"stamp", "x", "y", "bssid", "rssi"};

/// Below this size one core reads the file (a paper-sized map's log is 3 MB; its two halves
/// read in 13-16 ms against 25-27 ms for the whole on one core).
constexpr std::uintmax_t kTwoPartsFromBytes = 1u << 20;
/// How far past the middle a scan boundary is looked for.
constexpr std::size_t kBoundaryWindow = 1 << 20;

/// Each BSSID's column in the map a part is read into, found from the row's text without
/// building a string: C++17's unordered_map has no lookup by string_view, and a string a
/// reading (17 characters, past the inline buffer) was a heap block made and freed per row.
class AccessPointColumns
{
 public:
  explicit AccessPointColumns(PackedWifiMap& map) : map_(map) {}
  std::uint32_t operator()(std::string_view bssid)
  {
    const auto found = columns_.find(bssid);
    if (found != columns_.end()) return found->second;
    const std::string& kept = names_.emplace_back(bssid);  // a deque: the views stay valid
    return columns_.emplace(kept, map_.insertAccessPoint(kept)).first->second;
  }

 private:
  PackedWifiMap& map_;
  std::deque<std::string> names_;
  std::unordered_map<std::string_view, std::uint32_t> columns_;
};

/// The scans of one part of the file (all of them when `range` is the whole file).
PackedWifiMap readScans(const std::string& path, const CsvRange& range, const std::string& name)
{
  CsvReader csv(path, kWifiColumns, range);
  PackedWifiMap map(name);
  AccessPointColumns column_of(map);
  // Of each access point: 1 + the last scan that heard it, so a BSSID heard twice in one scan
  // is found at its second row, without sorting the scan's readings.
  std::vector<std::size_t> heard_in;
  RepeatedNumber stamp_of("stamp"), x_of("x"), y_of("y");
  std::string scan;  ///< the scan's stamp as its first row writes it
  std::vector<std::string_view> f;
  while (csv.next(f))
  {
    const double stamp = stamp_of(csv, f[0]);
    const bool same_scan = !map.empty() && map.stamp(map.size() - 1) == stamp;
    const Eigen::Vector2d position(x_of(csv, f[1]), y_of(csv, f[2]));
    csv.checkBssid(f[3]);
    const double rssi = csv.rssi(f[4]);
    if (same_scan && map.position(map.size() - 1) != position)
      csv.fail("rows of scan " + std::string(f[0]) + " disagree on x,y");
    if (!same_scan)
    {
      map.beginScan(stamp, position);
      scan.assign(f[0]);
    }
    const std::uint32_t column = column_of(f[3]);
    if (column >= heard_in.size()) heard_in.resize(column + 1, 0);
    if (heard_in[column] == map.size())
      csv.fail("bssid " + std::string(f[3]) + " appears twice in scan " + scan);
    heard_in[column] = map.size();
    map.appendReading(column, rssi);
  }
  return map;
}

/// The offset of the first line after `from` whose stamp differs from the line's before it: a
/// scan starts there, so the parts share no scan. 0 when none is found in the window or a line
/// there does not parse (the whole file is then read in one part, which reports it).
std::uint64_t scanBoundaryAfter(const std::string& path, std::uint64_t from)
{
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(from));
  std::string window(kBoundaryWindow, '\0');
  in.read(window.data(), static_cast<std::streamsize>(window.size()));
  window.resize(static_cast<std::size_t>(in.gcount()));
  std::size_t line = window.find('\n');  // the line `from` falls in is skipped
  bool have_previous = false;
  double previous = 0.0;
  while (line != std::string::npos && line + 1 < window.size())
  {
    const std::size_t start = line + 1;
    line = window.find('\n', start);
    if (line == std::string::npos) return 0;  // the window ends inside this line
    const std::string_view text(window.data() + start, line - start);
    if (text.find_first_not_of(" \t\r") == std::string_view::npos) continue;  // blank
    const std::size_t comma = text.find(',');
    if (comma == std::string_view::npos) return 0;
    double stamp = 0.0;
    const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
    const auto [stop, error] = std::from_chars(begin, text.data() + comma, stamp);
    if (error != std::errc() || stop != text.data() + comma || !std::isfinite(stamp)) return 0;
    if (have_previous && stamp != previous) return from + start;
    previous = stamp;
    have_previous = true;
  }
  return 0;
}

/// Lines that end before byte `offset`.
std::size_t linesBefore(const std::string& path, std::uint64_t offset)
{
  std::ifstream in(path, std::ios::binary);
  std::vector<char> block(1 << 20);
  std::size_t lines = 0;
  while (offset > 0 && in)
  {
    in.read(block.data(),
            static_cast<std::streamsize>(std::min<std::uint64_t>(block.size(), offset)));
    const auto got = static_cast<std::size_t>(in.gcount());
    lines += static_cast<std::size_t>(std::count(block.data(), block.data() + got, '\n'));
    offset -= got;
    if (got == 0) break;
  }
  return lines;
}
}  // namespace

PackedWifiMap readPackedGridWifiCsv(const std::string& path, const std::string& name)
{
  PackedWifiMap map;
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  const std::uint64_t boundary =
      !error && size >= kTwoPartsFromBytes ? scanBoundaryAfter(path, size / 2) : 0;
  if (boundary == 0)
    map = readScans(path, CsvRange{}, name);
  else
  {
    // The second part is read with its lines counted from its own start: the file's line
    // numbers are counted (a read of the first half again) only when it has an error to name.
    std::vector<PackedWifiMap> parts(2);
    std::vector<std::exception_ptr> failures(2);
    parallelFor(2,
                [&](std::size_t part)
                {
                  try
                  {
                    parts[part] = readScans(
                        path, part == 0 ? CsvRange{0, boundary, 0} : CsvRange{boundary, size, 0},
                        name);
                  }
                  catch (...)
                  {
                    failures[part] = std::current_exception();
                  }
                });
    if (failures[0]) std::rethrow_exception(failures[0]);
    if (failures[1])
    {
      readScans(path, CsvRange{boundary, size, linesBefore(path, boundary)}, name);  // throws
      std::rethrow_exception(failures[1]);
    }
    map = std::move(parts[0]);
    map.append(parts[1]);
  }
  if (map.empty()) throw InputError(path, 0, "no WiFi scans");
  return map;
}

GridWifiMap readGridWifiCsv(const std::string& path, const std::string& name)
{
  return readPackedGridWifiCsv(path, name).unpack();
}

}  // namespace wifi_map_merge
