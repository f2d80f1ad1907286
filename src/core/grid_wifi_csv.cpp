// A grid robot's wifi.csv (docs/formats.md) read on two cores when it is large: the file is cut
// where one scan ends and the next begins, each part is parsed alone and the scans are joined.
// Errors are the same as when it is read from front to back: the first part's first, with the
// file's own line numbers.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>

#include "csv_groups.h"
#include "wifi_map_merge/core/csv_reader.h"
#include "wifi_map_merge/core/dataset_io.h"
#include "wifi_map_merge/core/parallel.h"

namespace wifi_map_merge
{
namespace
{
using csv_detail::RepeatedBssidCheck;
using csv_detail::RepeatedNumber;

const std::vector<std::string> kWifiColumns = {"stamp", "x", "y", "bssid", "rssi"};

/// Below this size one core reads the file (a paper-sized map's log is 3 MB; its two halves
/// read in 13-16 ms against 25-27 ms for the whole on one core).
constexpr std::uintmax_t kTwoPartsFromBytes = 1u << 20;
/// How far past the middle a scan boundary is looked for.
constexpr std::size_t kBoundaryWindow = 1 << 20;

/// The scans of one part of the file (all of them when `range` is the whole file).
std::vector<GridScan> readScans(const std::string& path, const CsvRange& range)
{
  CsvReader csv(path, kWifiColumns, range);
  std::vector<GridScan> scans;
  RepeatedBssidCheck repeated;
  RepeatedNumber stamp_of("stamp"), x_of("x"), y_of("y");
  std::vector<std::string_view> f;
  while (csv.next(f))
  {
    const double stamp = stamp_of(csv, f[0]);
    const bool same_scan = !scans.empty() && scans.back().stamp == stamp;
    if (!scans.empty() && !same_scan) repeated.check(scans.back().readings, path);
    const Eigen::Vector2d position(x_of(csv, f[1]), y_of(csv, f[2]));
    csv.checkBssid(f[3]);
    const double rssi = csv.rssi(f[4]);
    if (same_scan && scans.back().position != position)
      csv.fail("rows of scan " + std::string(f[0]) + " disagree on x,y");
    if (!same_scan)
    {
      const std::size_t previous = scans.empty() ? 0 : scans.back().readings.size();
      scans.push_back(GridScan{stamp, position, {}});
      // Scans of one log hear about as many access points each: room for the last one's count
      // spares most of the growth (and check()'s trim) a reading at a time.
      scans.back().readings.reserve(previous);
      repeated.open("scan " + std::string(f[0]));
    }
    scans.back().readings.push_back(WifiReading{std::string(f[3]), rssi});
    repeated.add(csv.lineNumber());
  }
  if (!scans.empty()) repeated.check(scans.back().readings, path);
  return scans;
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

GridWifiMap readGridWifiCsv(const std::string& path, const std::string& name)
{
  GridWifiMap map;
  map.name = name;
  std::error_code error;
  const std::uintmax_t size = std::filesystem::file_size(path, error);
  const std::uint64_t boundary =
      !error && size >= kTwoPartsFromBytes ? scanBoundaryAfter(path, size / 2) : 0;
  if (boundary == 0)
    map.scans = readScans(path, CsvRange{});
  else
  {
    // The second part is read with its lines counted from its own start: the file's line
    // numbers are counted (a read of the first half again) only when it has an error to name.
    std::vector<std::vector<GridScan>> parts(2);
    std::vector<std::exception_ptr> failures(2);
    parallelFor(2,
                [&](std::size_t part)
                {
                  try
                  {
                    parts[part] = readScans(
                        path, part == 0 ? CsvRange{0, boundary, 0} : CsvRange{boundary, size, 0});
                  }
                  catch (...)
                  {
                    failures[part] = std::current_exception();
                  }
                });
    if (failures[0]) std::rethrow_exception(failures[0]);
    if (failures[1])
    {
      readScans(path, CsvRange{boundary, size, linesBefore(path, boundary)});  // throws again
      std::rethrow_exception(failures[1]);
    }
    map.scans = std::move(parts[0]);
    map.scans.insert(map.scans.end(), std::make_move_iterator(parts[1].begin()),
                     std::make_move_iterator(parts[1].end()));
  }
  if (map.scans.empty()) throw InputError(path, 0, "no WiFi scans");
  return map;
}

}  // namespace wifi_map_merge
