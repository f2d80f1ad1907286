#include "wifi_map_merge/appearance/offline_input.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
namespace appearance
{
namespace fs = std::filesystem;

namespace
{
/// Rows of a small CSV file without quoting (the contract has none), header checked.
class SimpleCsv
{
 public:
  SimpleCsv(const std::string& path, const std::vector<std::string>& columns)
      : path_(path), in_(path), columns_(columns.size())
  {
    if (!in_) throw InputError(path_, 0, "cannot open file");
    std::vector<std::string> header;
    if (!next(header)) throw InputError(path_, 1, "empty file, expected a header");
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (header[i] != columns[i])
        fail("missing column '" + columns[i] + "' at position " + std::to_string(i + 1) +
             " of the header");
  }

  bool next(std::vector<std::string>& fields)
  {
    std::string line;
    while (std::getline(in_, line))
    {
      ++line_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.find_first_not_of(" \t") == std::string::npos) continue;
      fields.clear();
      std::string field;
      std::istringstream split(line);
      while (std::getline(split, field, ',')) fields.push_back(field);
      if (line.back() == ',') fields.emplace_back();
      if (fields.size() < columns_)
        fail("expected " + std::to_string(columns_) + " columns, found " +
             std::to_string(fields.size()));
      return true;
    }
    return false;
  }

  double number(const std::string& text, const std::string& column) const
  {
    std::size_t used = 0;
    double value = 0.0;
    try
    {
      value = std::stod(text, &used);
    }
    catch (const std::exception&)
    {
      used = 0;
    }
    if (text.empty() || used != text.size() || !std::isfinite(value))
      fail("column '" + column + "' is not a finite number: '" + text + "'");
    return value;
  }

  [[noreturn]] void fail(const std::string& reason) const
  {
    throw InputError(path_, line_, reason);
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::size_t columns_;
  std::size_t line_ = 0;
};

bool isImageName(const fs::path& path)
{
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  return extension == ".png" || extension == ".jpg" || extension == ".jpeg";
}

std::vector<StampedImageFile> readStampsCsv(const fs::path& directory)
{
  const std::string path = (directory / "stamps.csv").string();
  SimpleCsv csv(path, {"file", "stamp"});
  std::vector<StampedImageFile> images;
  std::vector<std::string> f;
  while (csv.next(f))
  {
    const fs::path image = directory / f[0];
    if (f[0].empty() || !fs::is_regular_file(image))
      csv.fail("image file '" + f[0] + "' does not exist in " + directory.string());
    images.push_back(StampedImageFile{csv.number(f[1], "stamp"), image.string()});
  }
  return images;
}

std::vector<StampedImageFile> stampsFromNames(const fs::path& directory)
{
  std::vector<StampedImageFile> images;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory))
  {
    if (!entry.is_regular_file() || !isImageName(entry.path())) continue;
    const std::string stem = entry.path().stem().string();
    std::size_t used = 0;
    double stamp = 0.0;
    try
    {
      stamp = std::stod(stem, &used);
    }
    catch (const std::exception&)
    {
      used = 0;
    }
    if (used != stem.size() || !std::isfinite(stamp))
      throw InputError(entry.path().string(), 0,
                       "image name is not <stamp>.png|jpg and there is no stamps.csv");
    images.push_back(StampedImageFile{stamp, entry.path().string()});
  }
  return images;
}
}  // namespace

std::vector<StampedImageFile> listStampedImages(const std::string& directory)
{
  const fs::path folder(directory);
  if (!fs::is_directory(folder)) throw InputError(directory, 0, "not a directory");
  std::vector<StampedImageFile> images =
      fs::exists(folder / "stamps.csv") ? readStampsCsv(folder) : stampsFromNames(folder);
  if (images.empty()) throw InputError(directory, 0, "no image (<stamp>.png|jpg or stamps.csv)");
  std::stable_sort(images.begin(), images.end(),
                   [](const auto& a, const auto& b) { return a.stamp < b.stamp; });
  for (std::size_t i = 1; i < images.size(); ++i)
    if (images[i].stamp == images[i - 1].stamp)
      throw InputError(images[i].path, 0,
                       "same stamp as " + images[i - 1].path + ": one image per instant");
  return images;
}

std::vector<WifiScanSample> readWifiScanCsv(const std::string& path)
{
  SimpleCsv csv(path, {"stamp", "bssid", "rssi"});
  std::vector<WifiScanSample> scans;
  std::vector<std::string> f;
  while (csv.next(f))
  {
    const double stamp = csv.number(f[0], "stamp");
    if (!scans.empty() && stamp < scans.back().stamp)
      csv.fail("stamp " + f[0] + " is before the previous row's: rows must be in time order");
    if (scans.empty() || stamp != scans.back().stamp) scans.push_back(WifiScanSample{stamp, {}});
    if (f[1].empty() && f[2].empty()) continue;  // a scan that heard no access point
    scans.back().readings.push_back(WifiReading{f[1], csv.number(f[2], "rssi")});
    try
    {
      validateScan(scans.back());
    }
    catch (const std::invalid_argument& error)
    {
      csv.fail(error.what());
    }
  }
  if (scans.empty()) throw InputError(path, 0, "no WiFi scan");
  return scans;
}

void buildFromFiles(const std::vector<StampedImageFile>& images,
                    const std::vector<WifiScanSample>& scans, AppearanceGraphBuilder& builder)
{
  std::size_t next_scan = 0;
  for (const StampedImageFile& image : images)
  {
    while (next_scan < scans.size() && scans[next_scan].stamp <= image.stamp)
      builder.addWifiScan(scans[next_scan++]);
    const cv::Mat pixels = cv::imread(image.path, cv::IMREAD_COLOR);
    if (pixels.empty()) throw InputError(image.path, 0, "cannot read the image");
    try
    {
      builder.addImage(image.stamp, pixels);
    }
    catch (const AppearanceInputError& error)
    {
      throw InputError(image.path, 0, error.what());
    }
  }
  while (next_scan < scans.size()) builder.addWifiScan(scans[next_scan++]);
  builder.finish();
}

}  // namespace appearance
}  // namespace wifi_map_merge
