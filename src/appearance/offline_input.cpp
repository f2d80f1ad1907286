#include "wifi_map_merge/appearance/offline_input.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "wifi_map_merge/core/csv_reader.h"
#include "wifi_map_merge/core/dataset_io.h"

namespace wifi_map_merge
{
namespace appearance
{
namespace fs = std::filesystem;

namespace
{
bool isImageName(const fs::path& path)
{
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  return extension == ".png" || extension == ".jpg" || extension == ".jpeg";
}

std::vector<StampedImageFile> readStampsCsv(const fs::path& directory)
{
  const std::string path = (directory / "stamps.csv").string();
  CsvReader csv(path, {"file", "stamp"});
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
  CsvReader csv(path, {"stamp", "bssid", "rssi"});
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
